/* bench_calibrate.c: the paper calibration's one-way search
 * (problems/paper_calibration.ini: 5 variables, 6 targets of which 4 are
 * inner searches; DIRECT-L + BOBYQA + the finite-difference sensitivity;
 * the two-way confirmation is left out: the goal is for the one-way search).
 *
 * Prints, as medians of R runs (default 1: one run is ~60 s of CPU):
 * designs, model runs, wall time, process CPU time, and the wall time per
 * design against a baseline measured in the same run: one one-way
 * evaluation of the default problem (the Fig. 10b design, with its rail
 * run: the companion cache is cleared each time), median of 5.
 * Goal (issue #8): the search under 2 minutes on the 2 cores.
 * Usage: bench_calibrate [runs, default 1] [problem, default the repo's]. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "eeh/evaluate.h"
#include "eeh/study.h"
#include "timing.h"

int main(int argc, char **argv)
{
    int runs = argc > 1 ? atoi(argv[1]) : 1;
    if (runs < 1 || runs > 50) runs = 1;
    char def[4096];
    snprintf(def, sizeof def, "%s", __FILE__);
    char *slash = strrchr(def, '/');
    if (slash) snprintf(slash, sizeof def - (size_t)(slash - def), "/../problems/paper_calibration.ini");
    const char *src = argc > 2 ? argv[2] : def;

    /* the same problem without the two-way confirmation */
    FILE *f = fopen(src, "r");
    if (!f) return fprintf(stderr, "bench_calibrate: cannot open %s\n", src), 1;
    char tmp[] = "/tmp/bench_calibrate_XXXXXX";
    int fd = mkstemp(tmp);
    FILE *g = fd >= 0 ? fdopen(fd, "w") : NULL;
    if (!g) return fprintf(stderr, "bench_calibrate: cannot write a temporary file\n"), 1;
    char line[1024];
    while (fgets(line, sizeof line, f)) fputs(strncmp(line, "confirm = ", 10) ? line : "confirm = none\n", g);
    fclose(f);
    fclose(g);
    eeh_calibration *c;
    eeh_error err = {0};
    if (eeh_calibration_create(&c, tmp, &err)) return fprintf(stderr, "bench_calibrate: %s\n", err.msg), 1;

    /* baseline: one one-way evaluation of the default problem, rail run included */
    eeh_study st;
    if (eeh_study_load(&st, NULL, &err)) return fprintf(stderr, "bench_calibrate: %s\n", err.msg), 1;
    double tb[5];
    for (int i = 0; i < 5; i++) {
        eeh_evaluator *ev;
        eeh_summary s;
        eeh_evaluator_create(&ev, &err);
        double t0 = bt_now();
        if (eeh_evaluate(ev, &st.base, NULL, &s, &err)) return fprintf(stderr, "bench_calibrate: %s\n", err.msg), 1;
        tb[i] = bt_now() - t0;
        eeh_evaluator_destroy(ev);
    }
    double base = bt_median(tb, 5);

    double wall[50], cput[50];
    long designs = 0, nruns = 0;
    double cost = 0;
    eeh_calibration_result *r = malloc(sizeof *r);
    for (int k = 0; k < runs; k++) {
        eeh_study_options o = {0};
        o.quiet = 1;
        double t0 = bt_now(), c0 = bt_cpu();
        if (eeh_study_calibrate(c, &o, r, &err)) return fprintf(stderr, "bench_calibrate: %s\n", err.msg), 1;
        wall[k] = bt_now() - t0, cput[k] = bt_cpu() - c0;
        designs = r->counts.simulated, nruns = r->runs, cost = r->best.cost;
        eeh_calibration_result_destroy(r);
    }
    double w = bt_median(wall, runs), cp = bt_median(cput, runs);
    printf("paper calibration, one-way search (%s), %d run%s, medians:\n", src, runs, runs == 1 ? "" : "s");
    printf("  designs %ld, model runs %ld, cost %.6g\n", designs, nruns, cost);
    printf("  wall %.2f s (goal < 120 s), CPU %.2f s (%.2f cores busy)\n", w, cp, cp / w);
    printf("  baseline: one one-way evaluation of the default problem %.4f s; wall per design %.3f s = %.1f baselines\n",
           base, w / (double)designs, w / (double)designs / base);
    free(r);
    eeh_calibration_destroy(c);
    remove(tmp);
    return 0;
}
