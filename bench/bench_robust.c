/* bench_robust.c: cost of designing for service. The robust optimisation of
 * problems/robust_speed_seed.ini (r_l and E_l I_l over 5 speeds x 5
 * irregularity seeds = 25 scenarios; one-way search + two-way confirmation;
 * no slices, no nominal comparison) against the nominal optimisation of the
 * same problem without its scenarios (300 km/h, seed 1), in the same run.
 *
 * Prints, as medians of R runs (default 3):
 *  - robust: wall time, CPU time (of the process, bench/timing.h: on a loaded
 *    machine wall / CPU shows the share of the cores it got), designs
 *    evaluated, companion runs (must be 25 + 25: each scenario's no-EEH and
 *    PAF-reference runs once per study), the one-way search and the
 *    confirmation separately; goal: under 30 s wall on 2 cores;
 *  - nominal: the same figures, and the ratio robust / nominal;
 *  - the one-way search cost per design per scenario with every companion
 *    run already in the store (a second search on the first's store), and
 *    with a store of 2 runs (what one private evaluator per thread keeps:
 *    every scenario's no-EEH run redone for each design), over a few designs.
 * Usage (from the repository root): build/bench/bench_robust [runs] [problem]. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "eeh/evaluate.h"
#include "eeh/study.h"
#include "timing.h"

typedef struct timing {
    double wall, cpu, search, confirm, designs, companions, f, x0, x1;
} timing;

static int run(const eeh_study *st, eeh_companions *cc, timing *t)
{
    eeh_study_options o = {0};
    o.quiet = 1;
    o.companions = cc;
    eeh_study_result r;
    eeh_error err = {0};
    double w0 = bt_now(), c0 = bt_cpu();
    eeh_status s = eeh_study_optimize(st, &o, &r, &err);
    t->wall = bt_now() - w0;
    t->cpu = bt_cpu() - c0;
    if (s || !r.found) {
        fprintf(stderr, "bench_robust: %s\n", s ? err.msg : "no successful evaluation");
        return 1;
    }
    t->confirm = r.confirm_time;
    t->search = r.wall_time - r.confirm_time;
    t->designs = (double)r.counts.simulated;
    t->companions = (double)r.counts.companion_runs;
    t->f = r.best.f, t->x0 = r.best.x[0], t->x1 = st->n_var > 1 ? r.best.x[1] : NAN;
    eeh_study_result_destroy(&r);
    return 0;
}

static void report(const char *name, timing *t, int n)
{
    double v[5][99];
    for (int k = 0; k < n; k++)
        v[0][k] = t[k].wall, v[1][k] = t[k].cpu, v[2][k] = t[k].search, v[3][k] = t[k].confirm, v[4][k] = t[k].designs;
    printf("%-8s wall %7.2f s  cpu %7.2f s  search %7.2f s  confirmation %7.2f s  designs %4.0f  companion runs %3.0f"
           "  optimum f = %.6g at (%.6g, %.6g)\n",
           name, bt_median(v[0], n), bt_median(v[1], n), bt_median(v[2], n), bt_median(v[3], n), bt_median(v[4], n), t[0].companions,
           t[0].f, t[0].x0, t[0].x1);
}

/* one-way search only, on the store cc: seconds per design per scenario */
static double per_design(const eeh_study *st, eeh_companions *cc, int designs)
{
    eeh_evaluator *ev;
    eeh_error err = {0};
    if (eeh_evaluator_create_shared(&ev, cc, &err)) return NAN;
    double t0 = bt_now();
    int n = 0;
    for (int d = 0; d < designs; d++) {
        for (size_t j = 0; j < st->n_scen; j++) {
            eeh_problem pb;
            eeh_problem_create(&pb);
            pb.params = st->base;
            char set[EEH_STUDY_SCENARIO_SET_LEN + 8];
            /* the scenario's overrides, one by one */
            snprintf(set, sizeof set, "%s", st->scen[j].set);
            for (char *tok = set, *next; tok && *tok; tok = next) {
                next = strchr(tok, ',');
                if (next) *next++ = '\0';
                while (*tok == ' ') tok++;
                if (eeh_problem_set(&pb, tok, &err)) return NAN;
            }
            eeh_params p = pb.params;
            const eeh_study_var *v = &st->var[st->n_var - 1];
            if (eeh_params_set_number(&p, v->key, v->lower + (v->upper - v->lower) * (0.3 + 0.01 * d), &err))
                return NAN;
            eeh_summary s;
            if (eeh_evaluate(ev, &p, NULL, &s, &err)) return NAN;
            n++;
            eeh_problem_destroy(&pb);
        }
    }
    double dt = (bt_now() - t0) / n;
    eeh_evaluator_destroy(ev);
    return dt;
}

int main(int argc, char **argv)
{
    int runs = argc > 1 ? atoi(argv[1]) : 3;
    const char *path = argc > 2 ? argv[2] : "problems/robust_speed_seed.ini";
    if (runs < 1 || runs > 99) runs = 3;
    eeh_study st;
    eeh_error err = {0};
    if (eeh_study_load(&st, path, &err)) {
        fprintf(stderr, "bench_robust: %s\n", err.msg);
        return 1;
    }
    st.slice_points = 0;
    st.nominal = 0;
    eeh_study nom = st;
    nom.n_scen = 0;
    nom.n_vary = 0;
    timing tr[99], tn[99];
    for (int k = 0; k < runs; k++) {
        /* alternate, so both see the same load */
        if (run(&nom, NULL, &tn[k]) || run(&st, NULL, &tr[k])) return 1;
        fprintf(stderr, "run %d: robust %.1f s, nominal %.1f s\n", k + 1, tr[k].wall, tn[k].wall);
    }
    printf("bench_robust: %s, %zu scenarios, %d threads, medians of %d runs\n", path, st.n_scen, st.threads, runs);
    report("robust", tr, runs);
    report("nominal", tn, runs);
    double rw[99], rc[99];
    for (int k = 0; k < runs; k++) rw[k] = tr[k].wall / tn[k].wall, rc[k] = tr[k].cpu / tn[k].cpu;
    printf("ratio robust / nominal: wall %.2f, cpu %.2f (%zu scenarios)\n", bt_median(rw, runs), bt_median(rc, runs),
           st.n_scen);

    /* per design per scenario, one-way, one thread */
    eeh_companions *warm, *two;
    if (eeh_companions_create(&warm, 0, &err) || eeh_companions_create(&two, 2, &err)) return 1;
    double dt_warm0 = per_design(&st, warm, 1); /* fills the store: the companion runs */
    double dt_warm = per_design(&st, warm, 3);
    double dt_two = per_design(&st, two, 1);
    printf("one-way design evaluation, per scenario, one thread: %.2f ms with the shared store (companions cached), "
           "%.1f ms with a 2-run store (no-EEH run redone: %.0fx), first pass filling the store %.1f ms\n",
           1e3 * dt_warm, 1e3 * dt_two, dt_two / dt_warm, 1e3 * dt_warm0);
    eeh_companions_destroy(warm);
    eeh_companions_destroy(two);
    return 0;
}
