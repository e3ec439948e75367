/* bench_optimize.c: the default problem (paper Fig. 10b: maximise PAF over
 * lever.EI in [1.2e4, 1.31e4] N m^2, r_l = 10, C_l = 100 N s/m).
 *
 * Prints evaluations and wall time of `eeh optimize` with no arguments on
 * the one-way fast path, the EI located, the reference peak from a dense
 * scan (step 0.05 % of EI, refined by a parabola through the best three
 * points) and the relative EI error (target: <= 0.1 % in <= 60 evaluations
 * and <= 2 s), then the two-way value at the one-way optimum and how far a
 * two-way polish moves it. Usage: bench_optimize [scan points, default 181]. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "eeh/study.h"

static int run(eeh_study *st, int scan, eeh_study_result *r)
{
    eeh_study_options o = {0};
    o.quiet = 1;
    eeh_error err = {0};
    eeh_status s = scan ? eeh_study_scan(st, &o, r, &err) : eeh_study_optimize(st, &o, r, &err);
    if (s || !r->found) {
        fprintf(stderr, "bench_optimize: %s\n", s ? err.msg : "no successful evaluation");
        return 1;
    }
    return 0;
}

int main(int argc, char **argv)
{
    int points = argc > 1 ? atoi(argv[1]) : 181;
    eeh_study st;
    eeh_error err = {0};
    if (eeh_study_load(&st, NULL, &err)) {
        fprintf(stderr, "bench_optimize: %s\n", err.msg);
        return 1;
    }
    eeh_study one = st;
    eeh_params_set(&one.base, "eeh.coupling", "one_way", NULL);
    one.slice_points = 0;
    eeh_study_result r;
    if (run(&one, 0, &r)) return 1;
    double ei = r.best.x[0], paf = r.best.f, t = r.wall_time;
    long n = r.counts.simulated;
    eeh_study_result_free(&r);

    eeh_study sc = one;
    sc.scan_method = EEH_SCAN_GRID;
    sc.scan_points = points;
    if (run(&sc, 1, &r)) return 1;
    size_t k = 0;
    for (size_t i = 0; i < r.n_points; i++)
        if (r.points[i].ok && r.points[i].f > r.points[k].f) k = i;
    double ref = r.points[k].x[0];
    if (k > 0 && k + 1 < r.n_points) {
        double x0 = r.points[k - 1].x[0], x1 = r.points[k].x[0], x2 = r.points[k + 1].x[0];
        double f0 = r.points[k - 1].f, f1 = r.points[k].f, f2 = r.points[k + 1].f;
        double den = (x0 - x1) * (x0 - x2) * (x1 - x2);
        double a = (x2 * (f1 - f0) + x1 * (f0 - f2) + x0 * (f2 - f1)) / den;
        double b = (x2 * x2 * (f0 - f1) + x1 * x1 * (f2 - f0) + x0 * x0 * (f1 - f2)) / den;
        if (a < 0) ref = -b / (2 * a);
    }
    eeh_study_result_free(&r);
    printf("one-way search: %ld evaluations, %.3f s, EI = %.6g N m^2, PAF = %.6g\n", n, t, ei, paf);
    printf("reference peak (scan of %d + parabola): EI = %.6g N m^2; error %.3f %%\n", points, ref,
           100 * fabs(ei - ref) / ref);

    /* two-way confirmation: polish from the one-way optimum */
    eeh_study two = st;
    eeh_params_set(&two.base, "eeh.coupling", "two_way", NULL);
    two.algorithm = -1;
    two.var[0].initial = ei;
    two.slice_points = 0;
    if (run(&two, 0, &r)) return 1;
    printf("two-way polish: %ld evaluations, %.3f s, EI = %.6g N m^2 (moved %.3f %%), PAF = %.6g\n",
           r.counts.simulated, r.wall_time, r.best.x[0], 100 * fabs(r.best.x[0] - ei) / ei, r.best.f);
    eeh_study_result_free(&r);
    return 0;
}
