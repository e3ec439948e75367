/* bench_train.c: cost of a whole train (issues 10 and 11). The default
 * problem (irregularity components 2048, seed 2, as
 * problems/train8_passage.ini) with an 8-car train (vehicle.cars = 8,
 * vehicle.car_length = 25 m) against the same problem with one car (the
 * baseline), measured in the same process, rounds alternating (bench/
 * timing.h), on the full rail and on the sliding rail (track.rail =
 * sliding, default end_margin: the window keeps 18 m of wake behind the
 * last wheel).
 *
 * The figure of issue 10's "cost linear in the train length" (case
 * `steps`): one run (eeh_run: the lever two-way on the rail, the default
 * design) of a fixed duration, solver.duration = 0.3888 s = the one-car
 * default's 3888 steps, so both trains take the same steps and the ratio
 * is the cost of a step: linear in the train means 8 cars / 1 car <= 8x
 * (the goal allows 10 % over: <= 8.8x), i.e. a cost per step per car of
 * <= 1.1x the one-car train's. Printed: median process CPU of each, the
 * median of the per-round ratios 8 / 1 (CPU and wall), the CPU per step
 * per car (us) of each, and the fixed part of a run (model with its
 * irregularity table + static start, eeh_model_create + eeh_model_start).
 *
 * The design evaluations of a study (case `eval`), at the run length each
 * train needs (32.4 m -> 207.4 m of travel: 6.4x the steps):
 *   two-way   cold: a fresh evaluator, so its three runs (lever, PAF
 *             reference, no-EEH; run concurrently) are all paid;
 *   one-way   cold: the no-EEH run (the drive) + the lever run;
 *   one-way   warm: the lever run alone (a design evaluation of a study,
 *             companion runs cached), each sample a different lever EI.
 * Median wall and process CPU time (all threads) of each, and the median
 * of the per-round ratios 8 cars / 1 car.
 *
 * CVODE (case `cvode`, also in `all`, once): the track alone (eeh.mount =
 * none), solver.integrator = cvode, solver.duration = 0.1 s, full rail,
 * the train against one car: median CPU of each, the median per-round
 * ratio, and the CPU per CVODE step per car (its steps are adaptive, so
 * the two runs' step counts differ; both are printed). The contact
 * Woodbury update of a train is banded (solve/flex.h); linear in the
 * train: a cost per step per car <= 1.1x the one car's.
 *
 * Usage: bench_train [rounds [full|sliding|both [steps|eval|cvode|all [cars]]]]
 *        (defaults 3, both, all, 8: the train against one car; the ratios
 *        and "train" in the output is that many cars). */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "eeh/evaluate.h"
#include "eeh/sim.h"
#include "model/model.h"
#include "timing.h"

static void die(const eeh_error *err)
{
    fprintf(stderr, "bench_train: %s\n", err->msg);
    exit(1);
}

static void set(eeh_params *p, const char *k, const char *v)
{
    eeh_error err = {0};
    if (eeh_params_set(p, k, v, &err) != EEH_OK) die(&err);
}

/* ---- steps: one fixed-duration run ---- */

typedef struct run_ctx {
    eeh_params p;
    eeh_summary s;
} run_ctx;

static int run(void *ctx)
{
    run_ctx *c = ctx;
    eeh_error err = {0};
    if (eeh_run(&c->p, NULL, &c->s, &err) != EEH_OK) die(&err);
    return 0;
}

/* the fixed part of a run: the model (with its irregularity) and the start state */
static int fixed(void *ctx)
{
    const eeh_params *p = &((run_ctx *)ctx)->p;
    eeh_model *m;
    eeh_error err = {0};
    if (eeh_model_create(p, &m, &err) != EEH_OK) die(&err);
    double *q = malloc(m->n * sizeof *q), *v = malloc(m->n * sizeof *v), *P = malloc((size_t)m->n_wheels * sizeof *P);
    int rc = !q || !v || !P || eeh_model_start(m, q, v, P, &err) != EEH_OK;
    free(q);
    free(v);
    free(P);
    eeh_model_destroy(m);
    return rc;
}

static int ncars = 8; /* the train (main's argument) */

static void bench_steps(const eeh_params *p1, const eeh_params *p8, const char *rail, int rounds)
{
    run_ctx c1, c8;
    c1.p = *p1;
    c8.p = *p8;
    set(&c1.p, "solver.duration", "0.3888");
    set(&c8.p, "solver.duration", "0.3888");
    bt_cmp c;
    bt_stats f1, f8;
    if (bt_compare(run, &c1, run, &c8, rounds, &c) || bt_time(fixed, &c1, rounds, &f1) || bt_time(fixed, &c8, rounds, &f8))
        exit(1);
    double n1 = c1.s.steps, n8 = c8.s.steps;
    printf("  steps (%s rail, solver.duration 0.3888 s: %.0f / %.0f steps): 1 car %.4f s cpu (%.4f wall), train %.4f "
           "s cpu (%.4f wall)\n"
           "    %d cars / 1 car %.2fx cpu (%.2fx wall; linear: <= %.1fx); per step per car %.2f us vs %.2f us: %.3fx\n"
           "    [fixed: model + start 1 car %.4f s, train %.4f s cpu]\n",
           rail, n1, n8, c.base.cpu, c.base.wall, c.cand.cpu, c.cand.wall, ncars, c.ratio_cpu, c.ratio_wall,
           1.1 * ncars, 1e6 * c.base.cpu / n1, 1e6 * c.cand.cpu / (ncars * n8), c.ratio_cpu * n1 / (ncars * n8), f1.cpu,
           f8.cpu);
}

/* ---- cvode: one fixed-duration CVODE run of the track alone ---- */

static void bench_cvode(const eeh_params *p1, const eeh_params *p8, int rounds)
{
    run_ctx c1, c8;
    c1.p = *p1;
    c8.p = *p8;
    const char *kv[3][2] = {{"eeh.mount", "none"}, {"solver.integrator", "cvode"}, {"solver.duration", "0.1"}};
    for (int i = 0; i < 3; i++) {
        set(&c1.p, kv[i][0], kv[i][1]);
        set(&c8.p, kv[i][0], kv[i][1]);
    }
    bt_cmp c;
    if (bt_compare(run, &c1, run, &c8, rounds, &c)) exit(1);
    double n1 = c1.s.steps, n8 = c8.s.steps;
    printf("  cvode (track only, solver.duration 0.1 s: %.0f / %.0f CVODE steps): 1 car %.4f s cpu (%.4f wall), train "
           "%.4f s cpu (%.4f wall)\n"
           "    %d cars / 1 car %.2fx cpu (%.2fx wall; linear: <= %.1fx at equal steps); per step per car %.2f us vs "
           "%.2f us: %.3fx\n",
           n1, n8, c.base.cpu, c.base.wall, c.cand.cpu, c.cand.wall, ncars, c.ratio_cpu, c.ratio_wall, 1.1 * ncars,
           1e6 * c.base.cpu / n1, 1e6 * c.cand.cpu / (ncars * n8), c.ratio_cpu * n1 / (ncars * n8));
}

/* ---- eval: design evaluations ---- */

enum { TWO_COLD, ONE_COLD, ONE_WARM, NCASE };
static const char *const case_name[NCASE] = {"two-way, cold", "one-way, cold", "one-way, warm"};

typedef struct eval_ctx {
    int k;          /* case */
    eeh_params p;
    int i;          /* sample: the warm case's lever EI */
    eeh_summary s;
} eval_ctx;

/* one sample of case c->k: wall and CPU seconds, c->s the summary */
static int eval_once(eval_ctx *c, double *wall, double *cpu)
{
    eeh_error err = {0};
    eeh_params q = c->p;
    q.coupling = c->k == TWO_COLD ? EEH_COUPLING_TWO_WAY : EEH_COUPLING_ONE_WAY;
    eeh_evaluator *ev;
    if (eeh_evaluator_create(&ev, &err) != EEH_OK) die(&err);
    if (c->k == ONE_WARM) { /* the companion runs cached first, untimed */
        if (eeh_evaluate(ev, &q, NULL, &c->s, &err) != EEH_OK) die(&err);
        q.lever_EI *= 1.0 + 0.001 * (++c->i);
    }
    double w0 = bt_now(), c0 = bt_cpu();
    if (eeh_evaluate(ev, &q, NULL, &c->s, &err) != EEH_OK) die(&err);
    *wall = bt_now() - w0;
    *cpu = bt_cpu() - c0;
    eeh_evaluator_destroy(ev);
    return 0;
}

static void bench_eval(const eeh_params *p1, const eeh_params *p8, int rounds)
{
    enum { RMAX = 25 };
    for (int k = 0; k < NCASE; k++) {
        eval_ctx c[2];
        for (int j = 0; j < 2; j++) {
            c[j].k = k;
            c[j].p = j ? *p8 : *p1;
            c[j].i = 0;
        }
        double w[2][RMAX], t[2][RMAX], rw[RMAX], rc[RMAX];
        for (int r = 0; r < rounds; r++) {
            for (int j = 0; j < 2; j++) {
                int v = (r + j) % 2; /* alternate which goes first */
                eval_once(&c[v], &w[v][r], &t[v][r]);
            }
            rw[r] = w[1][r] / w[0][r];
            rc[r] = t[1][r] / t[0][r];
        }
        if (k == TWO_COLD)
            printf("  eval: 1 car %.0f steps, train %.0f steps; energy two-way %.5g J (1 car), %.5g J (train, %.4g J "
                   "per car)\n",
                   c[0].s.steps, c[1].s.steps, c[0].s.energy, c[1].s.energy, c[1].s.energy_per_car);
        double c1 = bt_median(t[0], rounds), c8 = bt_median(t[1], rounds);
        double w1 = bt_median(w[0], rounds), w8 = bt_median(w[1], rounds);
        printf("  %-14s 1 car %8.4f s (cpu %8.4f)   train %8.3f s (cpu %8.3f)   ratio %5.2fx (cpu %5.2fx)\n",
               case_name[k], w1, c1, w8, c8, bt_median(rw, rounds), bt_median(rc, rounds));
    }
}

int main(int argc, char **argv)
{
    int rounds = argc > 1 ? atoi(argv[1]) : 3;
    const char *which = argc > 2 ? argv[2] : "both", *what = argc > 3 ? argv[3] : "all";
    if (rounds < 1) rounds = 1;
    if (rounds > 25) rounds = 25;
    if (argc > 4) ncars = atoi(argv[4]);
    if (ncars < 1 || ncars > 16) ncars = 8;
    char cars[8];
    snprintf(cars, sizeof cars, "%d", ncars);
    bt_banner("bench_train");
    printf("default problem, 1 car vs %d cars (25 m), median of %d rounds\n", ncars, rounds);
    const char *rails[2] = {"full", "sliding"};
    for (int r = 0; r < 2; r++) {
        if (strcmp(which, "both") && strcmp(which, rails[r])) continue;
        eeh_params p1, p8;
        eeh_params_default(&p1);
        set(&p1, "track.rail", rails[r]);
        set(&p1, "irregularity.components", "2048"); /* the 8-car train's 416 m of rail; the same sample for 1 car */
        set(&p1, "irregularity.seed", "2");          /* every wheel of the 8-car train stays on the rail */
        p8 = p1;
        set(&p8, "vehicle.cars", cars);
        printf("track.rail = %s:\n", rails[r]);
        const int all = !strcmp(what, "all");
        if (all || !strcmp(what, "steps")) bench_steps(&p1, &p8, rails[r], rounds);
        if (all || !strcmp(what, "eval")) bench_eval(&p1, &p8, rounds);
        if (r == 0 && (all || !strcmp(what, "cvode"))) bench_cvode(&p1, &p8, rounds); /* CVODE: full rail */
    }
    return 0;
}
