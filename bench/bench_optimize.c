/* bench_optimize.c: the default problem (problems/fig10b_ei_peak.ini, built
 * in: maximise PAF over lever.EI in [1.2e4, 1.31e4] N m^2, r_l = 10,
 * C_l = 100 N s/m; one-way search + two-way confirmation).
 *
 * Prints, as medians of R runs (default 5):
 *  - the one-way search alone (global + polish, no slices): evaluations,
 *    wall time, EI located, and its error against a reference peak from a
 *    dense one-way scan (refined by a parabola through the best three
 *    points). Targets: <= 0.1 % in EI, <= 60 evaluations, <= 2 s.
 *  - the two-way confirmation: its evaluations and time, how far it moves
 *    the optimum from the one-way one, and its error against a two-way
 *    reference peak (a 21-point two-way scan over +-1 % around it + parabola).
 * The whole `eeh optimize` with no arguments (slices and plots included) is
 * timed from the shell: docs/paper-reproduction.md.
 * Usage: bench_optimize [runs, default 5] [one-way scan points, default 221]. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "eeh/study.h"
#include "timing.h"

static int run(const eeh_study *st, int scan, eeh_study_result *r)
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

/* peak of a 1-D scan: best point, refined by a parabola through its neighbours */
static double scan_peak(const eeh_study_result *r)
{
    size_t k = 0;
    for (size_t i = 0; i < r->n_points; i++)
        if (r->points[i].ok && r->points[i].f > r->points[k].f) k = i;
    double ref = r->points[k].x[0];
    if (k > 0 && k + 1 < r->n_points) {
        double x0 = r->points[k - 1].x[0], x1 = r->points[k].x[0], x2 = r->points[k + 1].x[0];
        double f0 = r->points[k - 1].f, f1 = r->points[k].f, f2 = r->points[k + 1].f;
        double den = (x0 - x1) * (x0 - x2) * (x1 - x2);
        double a = (x2 * (f1 - f0) + x1 * (f0 - f2) + x0 * (f2 - f1)) / den;
        double b = (x2 * x2 * (f0 - f1) + x1 * x1 * (f2 - f0) + x0 * x0 * (f1 - f2)) / den;
        if (a < 0) ref = -b / (2 * a);
    }
    return ref;
}

int main(int argc, char **argv)
{
    int runs = argc > 1 ? atoi(argv[1]) : 5;
    int points = argc > 2 ? atoi(argv[2]) : 221;
    if (runs < 1 || runs > 99) runs = 5;
    eeh_study st;
    eeh_error err = {0};
    if (eeh_study_load(&st, NULL, &err)) {
        fprintf(stderr, "bench_optimize: %s\n", err.msg);
        return 1;
    }
    st.slice_points = 0;
    eeh_study one = st;
    one.confirm = 0;
    eeh_study_result r;
    double t1[99], n1[99], t2[99], n2[99], ei1 = 0, paf1 = 0, ei2 = 0, paf2 = 0, paf12 = 0;
    for (int k = 0; k < runs; k++) {
        if (run(&one, 0, &r)) return 1;
        t1[k] = r.wall_time, n1[k] = (double)r.counts.simulated, ei1 = r.best.x[0], paf1 = r.best.f;
        eeh_study_result_destroy(&r);
        if (run(&st, 0, &r)) return 1;
        t2[k] = r.confirm_time, n2[k] = (double)r.confirm_counts.simulated, ei2 = r.best.x[0], paf2 = r.best.f;
        paf12 = r.confirm_start.f;
        eeh_study_result_destroy(&r);
    }

    eeh_study sc = one;
    sc.scan_method = EEH_SCAN_GRID;
    sc.scan_points = points;
    if (run(&sc, 1, &r)) return 1;
    double ref1 = scan_peak(&r);
    eeh_study_result_destroy(&r);

    eeh_study sc2 = sc;
    eeh_params_set(&sc2.base, "eeh.coupling", "two_way", NULL);
    sc2.scan_points = 21;
    sc2.var[0].lower = 0.99 * ei2, sc2.var[0].upper = 1.01 * ei2;
    if (run(&sc2, 1, &r)) return 1;
    double ref2 = scan_peak(&r);
    eeh_study_result_destroy(&r);

    printf("default problem, median of %d runs\n", runs);
    printf("one-way search: %.0f evaluations, %.3f s, EI = %.7g N m^2, PAF = %.6g (one-way)\n", bt_median(n1, runs),
           bt_median(t1, runs), ei1, paf1);
    printf("  reference one-way peak (scan of %d + parabola): EI = %.7g N m^2; error %.4f %%  (target <= 0.1 %%, "
           "<= 60 evaluations, <= 2 s)\n", points, ref1, 100 * fabs(ei1 - ref1) / ref1);
    printf("two-way confirmation: %.0f evaluations, %.3f s; two-way PAF at the one-way optimum %.6g\n", bt_median(n2, runs),
           bt_median(t2, runs), paf12);
    printf("  two-way optimum EI = %.7g N m^2 (moved %+.3f %% from one-way), PAF = %.6g (%+.3f %% vs one-way value)\n",
           ei2, 100 * (ei2 - ei1) / ei1, paf2, 100 * (paf2 - paf1) / paf1);
    printf("  reference two-way peak (21-point scan over +-1 %% + parabola): EI = %.7g N m^2; error %.4f %%\n", ref2,
           100 * fabs(ei2 - ref2) / ref2);
    return 0;
}
