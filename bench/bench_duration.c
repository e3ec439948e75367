/* bench_duration.c: cost against simulated duration, track only (issue 10:
 * a run 8x longer should cost <= 9x). The default run (0.3888 s) and one 8x
 * as long (the train running on past the observation point), with the
 * default track.rail = auto (the headline: the 1x run on the full rail, the
 * 8x one on the sliding rail), and with the full and the sliding rail
 * forced, all at the default track.end_margin (6 m; the sliding window's
 * wake and front come from the track's wave decay, solve/window.h;
 * tests/solve/test_sliding.c checks its window figures against the full
 * rail's). Median process CPU time and wall time of each,
 * the 8x / 1x ratio of each rail (median of the per-round ratios, 1x and 8x
 * run alternately), and the run's fixed costs (model assembly with the
 * irregularity, static start), measured in the same process.
 * Usage: bench_duration [runs]  (default 3). */
#include <stdio.h>
#include <stdlib.h>

#include "eeh/sim.h"
#include "model/model.h"
#include "timing.h"

static void set(eeh_params *p, const char *k, const char *v)
{
    eeh_error err = {0};
    if (eeh_params_set(p, k, v, &err) != EEH_OK) {
        fprintf(stderr, "bench_duration: %s\n", err.msg);
        exit(1);
    }
}

static int run(void *ctx)
{
    eeh_summary s;
    eeh_error err = {0};
    if (eeh_run((const eeh_params *)ctx, NULL, &s, &err) == EEH_OK) return 0;
    fprintf(stderr, "bench_duration: %s\n", err.msg);
    return 1;
}

/* the fixed part of a run: the model (with its irregularity) and the start state */
static int fixed(void *ctx)
{
    eeh_model *m;
    eeh_error err = {0};
    if (eeh_model_create((const eeh_params *)ctx, &m, &err) != EEH_OK) return 1;
    double *q = malloc(m->n * sizeof *q), *v = malloc(m->n * sizeof *v), P[4];
    int rc = !q || !v || eeh_model_start(m, q, v, P, &err) != EEH_OK;
    free(q);
    free(v);
    eeh_model_destroy(m);
    return rc;
}

static void params(eeh_params *p, const char *rail, const char *duration)
{
    eeh_params_default(p);
    set(p, "eeh.mount", "none");
    set(p, "irregularity.components", "2048");
    set(p, "track.rail", rail);
    set(p, "solver.duration", duration);
}

int main(int argc, char **argv)
{
    int runs = argc > 1 ? atoi(argv[1]) : 3;
    if (runs < 1) runs = 1;
    bt_banner("bench_duration");
    const char *rails[3] = {"auto", "full", "sliding"};
    for (int r = 0; r < 3; r++) {
        eeh_params p1, p8;
        params(&p1, rails[r], "0.3888");
        params(&p8, rails[r], "3.1104");
        bt_cmp c;
        bt_stats f1, f8;
        if (bt_compare(run, &p1, run, &p8, runs, &c) || bt_time(fixed, &p1, runs, &f1) || bt_time(fixed, &p8, runs, &f8))
            return 1;
        printf("%-7s rail: 1x %.3f s cpu (%.3f s wall), 8x %.3f s cpu (%.3f s wall): 8x costs %.2fx (cpu), %.2fx (wall)"
               "  [fixed: model + start 1x %.4f s, 8x %.4f s cpu]\n",
               rails[r], c.base.cpu, c.base.wall, c.cand.cpu, c.cand.wall, c.ratio_cpu, c.ratio_wall, f1.cpu, f8.cpu);
    }
    return 0;
}
