/* bench_ttb2d.c: TTB-2D's case (bench/ttb2d_case.ini: ballasted track, 8
 * elements per bay, 4766 DOFs, 10 584 Newmark steps, track only). Goal
 * (issue 10): <= 1.0 s, i.e. >= 160x faster than TTB-2D's 163 s.
 *
 * Times the run on the full rail (track.rail = full, the baseline: the DOF
 * count is the full rail's) and on the sliding rail (track.rail = sliding,
 * which the default auto picks for this case: 68 m of train range against
 * 158 m of rail), alternately, medians of R rounds, with the ratio measured
 * in the same run; prints the DOF and step counts (checked against the
 * case's), the rail auto chooses, and how far the sliding rail's window
 * figures are from the full rail's.
 * Usage: bench_ttb2d [rounds, default 5] [problem, default bench/ttb2d_case.ini]. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "eeh/problem.h"
#include "eeh/sim.h"
#include "model/model.h"
#include "solve/window.h"
#include "timing.h"

typedef struct job {
    eeh_params p;
    eeh_summary s;
} job;

static int run(void *ctx)
{
    job *j = ctx;
    eeh_error err = {0};
    if (eeh_run(&j->p, NULL, &j->s, &err) == EEH_OK) return 0;
    fprintf(stderr, "bench_ttb2d: %s\n", err.msg);
    return 1;
}

int main(int argc, char **argv)
{
    int rounds = argc > 1 ? atoi(argv[1]) : 5;
    char def[4096];
    snprintf(def, sizeof def, "%s", __FILE__);
    char *slash = strrchr(def, '/');
    if (slash) snprintf(slash, sizeof def - (size_t)(slash - def), "/ttb2d_case.ini");
    const char *path = argc > 2 ? argv[2] : def;
    eeh_problem pb;
    eeh_problem_create(&pb);
    eeh_error err = {0};
    if (eeh_problem_read(&pb, path, &err) != EEH_OK) return fprintf(stderr, "bench_ttb2d: %s\n", err.msg), 1;
    job full = {.p = pb.params}, sl = {.p = pb.params};
    eeh_params pb_params = pb.params; /* as written: track.rail = auto */
    eeh_problem_destroy(&pb);
    if (eeh_params_set(&sl.p, "track.rail", "sliding", &err) != EEH_OK) return 1;
    if (eeh_params_set(&full.p, "track.rail", "full", &err) != EEH_OK) return 1;
    eeh_model *m;
    if (eeh_model_create(&full.p, &m, &err) != EEH_OK) return fprintf(stderr, "bench_ttb2d: %s\n", err.msg), 1;
    size_t dofs = m->n;
    eeh_model_destroy(m);
    int auto_slides = 0;
    if (eeh_model_create(&pb_params, &m, &err) == EEH_OK) {
        auto_slides = eeh_window_applies(m);
        eeh_model_destroy(m);
    }

    bt_banner("bench_ttb2d");
    bt_cmp c;
    if (bt_compare(run, &full, run, &sl, rounds, &c)) return 1;
    double P0 = full.s.static_wheel_load;
    printf("case %s: %zu DOFs (TTB-2D's: 4766), %.0f steps (10584)%s\n", path, dofs, full.s.steps,
           dofs == 4766 && full.s.steps == 10584 ? "" : "  MISMATCH");
    printf("full rail    %.3f s wall (%.3f s cpu, range %.3f-%.3f), median of %d; %.0fx TTB-2D's 163 s  (goal <= 1.0 s) %s\n",
           c.base.wall, c.base.cpu, c.base.wall_min, c.base.wall_max, rounds, 163.0 / c.base.wall,
           c.base.wall <= 1.0 ? "ok" : "MISSED");
    printf("track.rail = %s here picks the %s rail\n", pb_params.rail == EEH_RAIL_AUTO ? "auto" : "(set)",
           auto_slides ? "sliding" : "full");
    printf("sliding rail %.3f s wall (%.3f s cpu, range %.3f-%.3f); %.0fx TTB-2D; sliding / full %.3f (wall), %.3f (cpu)\n",
           c.cand.wall, c.cand.cpu, c.cand.wall_min, c.cand.wall_max, 163.0 / c.cand.wall, c.ratio_wall, c.ratio_cpu);
    printf("sliding vs full, window figures: force max %.2e, min %.2e of P0; rail v rms %.2e, a rms %.2e (relative)\n",
           fabs(sl.s.force_max - full.s.force_max) / P0, fabs(sl.s.force_min - full.s.force_min) / P0,
           fabs(sl.s.rail_vel_rms / full.s.rail_vel_rms - 1), fabs(sl.s.rail_acc_rms / full.s.rail_acc_rms - 1));
    return 0;
}
