/* test_scenarios.c: designing for service: scenarios, aggregates, the
 * shared companion-run store and bad scenario input.
 *
 * References:
 *  - the robust analytic objective q(x; s) = (x - s)^2 (run.kind =
 *    analytic, figure analytic_q) over the scenarios s in {0, 1, 3, 6, 10}
 *    has closed-form robust optima (derivations next to each case);
 *  - the aggregate of a track study is recomputed here from separate
 *    `eeh simulate --set` runs of each scenario at the reported design;
 *  - study_aggregate against hand-computed weighted statistics. */
#include <math.h>
#include <pthread.h>

#include "cli/cli_testutil.h"
#include "eeh/evaluate.h"
#include "study/core/scenario.h"
#include "study_test.h"
#include "testutil.h"

#define SCEN "[scenarios]\nvary = analytic.s: 0 1 3 6 10\n"

/* ---- study_aggregate ---- */

START_TEST(aggregate_values)
{
    /* v = {3, 1, 2}, w = {0.5, 0.25, 0.25}; sorted: 1 (0.25), 2 (0.25), 3 (0.5) */
    const double v[3] = {3, 1, 2}, w[3] = {0.5, 0.25, 0.25};
    const double tol = 1e-15;
    ck_assert_double_eq_tol(study_aggregate(EEH_AGG_MEAN, 0, 0, v, w, 3), 2.25, tol); /* 1.5 + 0.25 + 0.5 */
    ck_assert_double_eq(study_aggregate(EEH_AGG_MIN, 0, 0, v, w, 3), 1);
    ck_assert_double_eq(study_aggregate(EEH_AGG_MAX, 0, 0, v, w, 3), 3);
    ck_assert_double_eq(study_aggregate(EEH_AGG_QUANTILE, 0.25, 0, v, w, 3), 1); /* cum 0.25 >= 0.25 */
    ck_assert_double_eq(study_aggregate(EEH_AGG_QUANTILE, 0.3, 0, v, w, 3), 2);  /* cum 0.5 >= 0.3 */
    ck_assert_double_eq(study_aggregate(EEH_AGG_QUANTILE, 0.9, 0, v, w, 3), 3);
    ck_assert_double_eq(study_aggregate(EEH_AGG_QUANTILE, 0, 0, v, w, 3), 1);
    ck_assert_double_eq(study_aggregate(EEH_AGG_QUANTILE, 1, 0, v, w, 3), 3);
    /* CVaR, high values bad: worst 0.5 = all of 3; worst 0.6 = 3 x 0.5 + 2 x 0.1 */
    ck_assert_double_eq_tol(study_aggregate(EEH_AGG_CVAR, 0.5, 1, v, w, 3), 3, tol);
    ck_assert_double_eq_tol(study_aggregate(EEH_AGG_CVAR, 0.6, 1, v, w, 3), 1.7 / 0.6, 1e-14);
    /* low values bad: 1 x 0.25 + 2 x 0.25 + 3 x 0.1 over 0.6 */
    ck_assert_double_eq_tol(study_aggregate(EEH_AGG_CVAR, 0.6, 0, v, w, 3), 1.05 / 0.6, 1e-14);
    /* cvar:1 is the mean */
    ck_assert_double_eq_tol(study_aggregate(EEH_AGG_CVAR, 1, 1, v, w, 3), 2.25, 1e-14);
    /* a missing value in one scenario: no aggregate */
    const double vn[3] = {3, NAN, 2};
    ck_assert(isnan(study_aggregate(EEH_AGG_MEAN, 0, 0, vn, w, 3)));
}
END_TEST

/* ---- closed-form robust optima ---- */

typedef struct robust_case {
    const char *name, *sense, *aggregate, *weights;
    double lower, upper;
    double x, f;   /* robust optimum and its aggregate */
    double x_nom, f_nom; /* the nominal optimum (base analytic.s = 0 alone) and its aggregate */
} robust_case;

static const robust_case cases[] = {
    /* minimax: max_j (x - s_j)^2 is least midway between the extremes 0 and 10 */
    {"max", "minimize", "max", NULL, -2, 12, 5, 25, 0, 100},
    /* maximin on [0, 10]: the widest gap between scenarios is 6..10, midpoint 8 */
    {"min", "maximize", "min", NULL, 0, 10, 8, 4, 10, 0}, /* nominal: farthest from 0 is 10 */
    /* 0.6 quantile = 3rd smallest of 5 equal weights: least at the centre of the
     * tightest three consecutive s, {0, 1, 3}: x = 1.5, (1.5)^2 */
    {"quantile", "minimize", "quantile:0.6", NULL, -2, 12, 1.5, 2.25, 0, 9},
    /* mean: x = mean(s) = 4, f = mean((4 - s)^2) = (16 + 9 + 1 + 4 + 36) / 5 */
    {"mean", "minimize", "mean", NULL, -2, 12, 4, 13.2, 0, 29.2},
    /* weighted mean, w = (1 1 1 1 4)/8: x = 50/8, f = 133.5/8 */
    {"weighted", "minimize", "mean", "analytic.s: 1 1 1 1 4", -2, 12, 6.25, 16.6875, 0, 55.75},
    /* CVaR of the worst 40 %: the two farthest scenarios, 0 and 10: x = 5;
     * at x = 0 the worst two are 100 and 36 */
    {"cvar", "minimize", "cvar:0.4", NULL, -2, 12, 5, 25, 0, 68},
};

static void robust_text(char *text, size_t n, const robust_case *c, int threads)
{
    snprintf(text, n,
             "[run]\nkind = analytic\n[variable analytic.x]\nlower = %g\nupper = %g\n"
             "[objective]\n%s = analytic_q\naggregate = %s\n" SCEN "%s%s\n"
             "[study]\nalgorithm = GN_DIRECT_L\nlocal = LN_BOBYQA\nmaxeval = 300\nlocal_maxeval = 100\n"
             "xtol_rel = 1e-10\nthreads = %d\nslice_points = 0\n",
             c->lower, c->upper, c->sense, c->aggregate, c->weights ? "weights = " : "", c->weights ? c->weights : "",
             threads);
}

START_TEST(robust_optimum)
{
    const robust_case *c = &cases[_i];
    char text[2048], name[96], dir[512];
    robust_text(text, sizeof text, c, 2);
    snprintf(name, sizeof name, "robust_%s.ini", c->name);
    eeh_study st;
    load_text(&st, name, text);
    ck_assert_uint_eq(st.n_scen, 5);
    snprintf(name, sizeof name, "robust_%s", c->name);
    eeh_study_result r;
    run_study(eeh_study_optimize, &st, name, NULL, &r, dir);
    /* DIRECT-L in 1-D with 300 evaluations resolves x to ~1e-5 of the range;
     * the kinks of min/max/quantile stop BOBYQA from doing better, so 1e-3
     * on x and 1e-2 on f (slope <= 10 near the optima) */
    ck_assert_msg(fabs(r.best.x[0] - c->x) <= 1e-3 && fabs(r.best.f - c->f) <= 1e-2, "%s: x = %.9g, f = %.9g",
                  c->name, r.best.x[0], r.best.f);
    /* the nominal optimum: analytic.s = 0 alone */
    ck_assert(r.has_nominal);
    ck_assert_double_eq_tol(r.nominal.x[0], c->x_nom, 1e-3);
    ck_assert_double_eq_tol(r.nominal_agg.f, c->f_nom, 0.05);
    /* the report lists every scenario with its figures at the optimum */
    json_t *j = load_json(dir, "report.json");
    json_t *sc = json_object_get(j, "scenarios");
    ck_assert_ptr_nonnull(sc);
    json_t *list = json_object_get(sc, "list");
    ck_assert_uint_eq(json_array_size(list), 5);
    const double s[5] = {0, 1, 3, 6, 10};
    double w[5] = {1, 1, 1, 1, 1}, vals[5];
    if (c->weights) w[4] = 4;
    for (size_t k = 0; k < 5; k++) {
        json_t *e = json_array_get(list, k);
        char want[64];
        snprintf(want, sizeof want, "analytic.s=%g", s[k]);
        ck_assert_str_eq(json_string_value(json_object_get(e, "set")), want);
        ck_assert_double_eq(json_real_value(json_object_get(e, "weight")), w[k]);
        vals[k] = json_real_value(json_object_get(e, "objective"));
        /* closed form at the reported design */
        ck_assert_double_eq_tol(vals[k], (r.best.x[0] - s[k]) * (r.best.x[0] - s[k]), 1e-12);
    }
    json_decref(j);
    eeh_study_result_destroy(&r);
}
END_TEST

/* Same numbers whatever the thread count (the scenarios of a design run on
 * the spare threads and are reduced in scenario order). */
START_TEST(threads_do_not_change_numbers)
{
    char text[2048];
    eeh_study_result r[2];
    for (int t = 0; t < 2; t++) {
        robust_text(text, sizeof text, &cases[5], t + 1);
        eeh_study st;
        load_text(&st, t ? "thr2.ini" : "thr1.ini", text);
        run_study(eeh_study_optimize, &st, NULL, NULL, &r[t], NULL);
    }
    ck_assert(r[0].best.x[0] == r[1].best.x[0] && r[0].best.f == r[1].best.f);
    ck_assert_int_eq(r[0].counts.simulated, r[1].counts.simulated);
    eeh_study_result_destroy(&r[0]);
    eeh_study_result_destroy(&r[1]);
}
END_TEST

/* --resume: the journal keeps each design's reduced summary, so a resumed
 * robust study replays from it without a new simulation and lands on the
 * same optimum, bit for bit. */
START_TEST(resume_replays_aggregates)
{
    char text[2048], dir[512];
    robust_text(text, sizeof text, &cases[2], 2);
    eeh_study st;
    load_text(&st, "resume_scen.ini", text);
    st.nominal = 0;
    eeh_study_result a, b;
    run_study(eeh_study_optimize, &st, "resume_scen", NULL, &a, dir);
    run_study(eeh_study_optimize, &st, "resume_scen", &(eeh_study_options){.resume = 1}, &b, NULL);
    ck_assert_int_eq(b.counts.simulated, 0);
    ck_assert_int_eq(b.counts.resumed, a.counts.simulated);
    ck_assert(a.best.x[0] == b.best.x[0] && a.best.f == b.best.f);
    /* the scenario figures at the resumed optimum are recomputed, the same */
    ck_assert_ptr_nonnull(b.scen_best);
    for (size_t j = 0; j < st.n_scen; j++) ck_assert(a.scen_best[j].analytic_q == b.scen_best[j].analytic_q);
    eeh_study_result_destroy(&a);
    eeh_study_result_destroy(&b);
}
END_TEST

/* A scan over scenarios: each point is the aggregate; the report lists the
 * scenarios at the best point. */
START_TEST(scan_aggregates)
{
    char dir[512];
    eeh_study st;
    load_text(&st, "scan_scen.ini",
              "[run]\nkind = analytic\n[variable analytic.x]\nlower = 0\nupper = 10\n"
              "[objective]\nminimize = analytic_q\naggregate = max\n" SCEN "[scan]\npoints = 11\n");
    eeh_study_result r;
    run_study(eeh_study_scan, &st, "scan_scen", NULL, &r, dir);
    for (size_t i = 0; i < r.n_points; i++) {
        double x = r.points[i].x[0];
        ck_assert_double_eq_tol(r.points[i].f, fmax(x * x, (10 - x) * (10 - x)), 1e-12);
    }
    ck_assert_double_eq(r.best.x[0], 5);
    json_t *j = load_json(dir, "scan.json");
    json_t *list = json_object_get(json_object_get(j, "scenarios"), "list");
    ck_assert_uint_eq(json_array_size(list), 5);
    ck_assert_double_eq_tol(json_real_value(json_object_get(json_array_get(list, 4), "objective")), 25, 1e-12);
    json_decref(j);
    eeh_study_result_destroy(&r);
}
END_TEST

/* ---- track studies: the shared companion store, and the aggregate
 * recomputed from separate `eeh simulate` runs ---- */

/* a short coupled run: the window is the train passing the harvester */
#define TRACK_BASE                                                                                                   \
    "[vehicle]\nspeed = 83.3333\n[eeh]\ncoupling = one_way\n[lever]\nratio = 10\nEI = 1.28e4\n[harvester]\nCl = "  \
    "100\n[observe]\nrun_in = 1\nwindow_margin = 0.5\n[track]\nend_margin = 2\n"

static const char *track_study =
    TRACK_BASE "[variable lever.EI]\nlower = 1e4\nupper = 1.6e4\n"
               "[objective]\nmaximize = power_mean\naggregate = mean\n"
               "[constraint stroke]\nmax = 0.05\n"
               "[scenarios]\nvary = vehicle.speed: 69.4444 83.3333 97.2222\n"
               "[traffic]\ntrains_per_day = 90\n"
               "[study]\nalgorithm = GN_DIRECT_L\nlocal = none\nmaxeval = 6\nstarts = 2\nthreads = 2\n"
               "slice_points = 3\nconfirm = two_way\nconfirm_maxeval = 3\n";

static json_t *simulate_json(const char *cwd, const char *problem, const char *ei, const char *speed)
{
    char s1[128], s2[128];
    snprintf(s1, sizeof s1, "lever.EI=%s", ei);
    snprintf(s2, sizeof s2, "vehicle.speed=%s", speed);
    run_result rr = run_eeh(cwd, NULL, "simulate", problem, "--set", s1, "--set", s2, "--set", "eeh.coupling=two_way",
                            "--json", "-", "--quiet", "--out", "sim", (const char *)NULL);
    ck_assert_msg(rr.code == 0, "simulate: %s", rr.err);
    json_error_t je;
    json_t *j = json_loads(rr.out, 0, &je);
    ck_assert_msg(j != NULL, "%s", je.text);
    run_free(&rr);
    return j;
}

START_TEST(companions_once_and_aggregate_equals_simulate)
{
    char path[512], dir[512];
    tmp_file(path, sizeof path, "track_scen.ini", track_study);
    eeh_study st;
    eeh_error err = {0};
    ck_assert_msg(eeh_study_load(&st, path, &err) == EEH_OK, "%s", err.msg);
    eeh_study_result r;
    run_study(eeh_study_optimize, &st, "track_scen", NULL, &r, dir);
    ck_assert(r.found && r.confirmed && r.has_nominal);
    /* Companion runs: once per scenario per study, whatever the threads,
     * starts, slice, confirmation and nominal comparison: 3 no-EEH runs
     * (one-way drive and two-way with/without) + 3 PAF-reference runs
     * (two-way only); the base problem (83.3333 m/s) is scenario 2, so
     * the nominal optimisation adds none. Designs: 2 starts x 6 + slice +
     * confirmation, each 3 lever runs. */
    ck_assert_int_eq(r.counts.companion_runs, 6);
    ck_assert_msg(r.counts.simulated >= 15, "%ld designs", r.counts.simulated);

    /* the aggregate against separate simulate runs at the reported design */
    json_t *j = load_json(dir, "report.json");
    json_t *opt = json_object_get(j, "optimum");
    double ei = json_real_value(json_object_get(json_object_get(opt, "x"), "lever.EI"));
    double f = json_real_value(json_object_get(json_object_get(opt, "objective"), "value"));
    double stroke = json_real_value(json_object_get(json_array_get(json_object_get(opt, "constraints"), 0), "value"));
    ck_assert_int_eq(json_integer_value(json_object_get(json_object_get(j, "evaluations"), "companion_runs")), 6);
    json_t *list = json_object_get(json_object_get(j, "scenarios"), "list");
    ck_assert_uint_eq(json_array_size(list), 3);
    char eis[64];
    snprintf(eis, sizeof eis, "%.17g", ei);
    const char *speeds[3] = {"69.4444", "83.3333", "97.2222"};
    double mean = 0, smax = -INFINITY;
    char cwd[512];
    tmp_dir(cwd, sizeof cwd, "track_scen_sim");
    for (int k = 0; k < 3; k++) {
        json_t *sj = simulate_json(cwd, path, eis, speeds[k]);
        json_t *sum = json_object_get(sj, "summary");
        double p = json_real_value(json_object_get(sum, "power_mean"));
        double sk = json_real_value(json_object_get(sum, "stroke"));
        double en = json_real_value(json_object_get(sum, "energy"));
        mean += p / 3;
        smax = fmax(smax, sk);
        /* the report's per-scenario figures are those runs' */
        json_t *fig = json_object_get(json_array_get(list, (size_t)k), "figures");
        ck_assert_double_eq_tol(json_real_value(json_object_get(fig, "power_mean")), p, 1e-12 * fabs(p));
        /* [traffic]: energy_per_day = 90 trains x the energy of one passage */
        ck_assert_double_eq_tol(json_real_value(json_object_get(fig, "energy_per_day")), 90 * en, 1e-12 * 90 * en);
        ck_assert_double_eq_tol(json_real_value(json_object_get(fig, "power_day_mean")), 90 * en / 86400,
                                1e-12 * 90 * en / 86400);
        json_decref(sj);
    }
    /* to rounding: the study sums the same three numbers with weights 1/3 */
    ck_assert_msg(fabs(f - mean) <= 1e-12 * fabs(mean), "study %.17g, simulate runs %.17g", f, mean);
    ck_assert_msg(stroke == smax, "study stroke %.17g, max over simulate runs %.17g", stroke, smax);
    json_decref(j);
    eeh_study_result_destroy(&r);
}
END_TEST

/* The store itself: four threads asking for the same companion runs get
 * one run each, and the same numbers. */
typedef struct thr {
    eeh_companions *cc;
    eeh_params p;
    eeh_summary s;
    eeh_status rs;
} thr;

static void *thr_main(void *arg)
{
    thr *t = arg;
    eeh_evaluator *ev;
    eeh_error err = {0};
    t->rs = eeh_evaluator_create_shared(&ev, t->cc, &err);
    if (t->rs == EEH_OK) t->rs = eeh_evaluate(ev, &t->p, NULL, &t->s, &err);
    eeh_evaluator_destroy(ev);
    return NULL;
}

START_TEST(store_shared_by_threads)
{
    eeh_problem pb;
    eeh_problem_create(&pb);
    eeh_error err = {0};
    ck_assert_msg(eeh_problem_parse(&pb, "store.ini", TRACK_BASE, strlen(TRACK_BASE), &err) == EEH_OK, "%s", err.msg);
    eeh_companions *cc;
    ck_assert(eeh_companions_create(&cc, 0, &err) == EEH_OK);
    thr t[4];
    pthread_t th[4];
    for (int i = 0; i < 4; i++) {
        t[i].cc = cc;
        t[i].p = pb.params;
        t[i].p.lever_EI = 1.2e4 + 500.0 * i; /* a lever key: the same companions */
        ck_assert_int_eq(pthread_create(&th[i], NULL, thr_main, &t[i]), 0);
    }
    for (int i = 0; i < 4; i++) pthread_join(th[i], NULL);
    long runs, hits;
    eeh_companions_counts(cc, &runs, &hits);
    ck_assert_int_eq(runs, 1); /* one-way: the no-EEH run only */
    ck_assert_int_eq(hits, 3);
    /* each equals a private evaluation */
    for (int i = 0; i < 4; i++) {
        ck_assert_int_eq(t[i].rs, EEH_OK);
        eeh_evaluator *ev;
        eeh_summary s;
        ck_assert(eeh_evaluator_create(&ev, &err) == EEH_OK);
        ck_assert(eeh_evaluate(ev, &t[i].p, NULL, &s, &err) == EEH_OK);
        ck_assert(s.power_mean == t[i].s.power_mean && s.stroke == t[i].s.stroke);
        eeh_evaluator_destroy(ev);
    }
    eeh_companions_destroy(cc);
    eeh_problem_destroy(&pb);
}
END_TEST

/* The store between processes (the MPI backend's sharing): the summaries
 * of a two-way design's companion runs, computed on one store and put into
 * another, give the second store's evaluations the numbers of computing
 * them (expected: a private evaluator's, bit for bit), without a run; an
 * evaluation that needs the no-EEH trace (eeh_evaluate_traces) computes
 * the run, as the summary alone has none. A one-way drive exported (as
 * bytes, its trace with it) and imported gives the one-way evaluation the
 * private numbers without a run; bytes cut short or of another kind are
 * refused. */
START_TEST(store_shared_between_processes)
{
    eeh_problem pb;
    eeh_problem_create(&pb);
    eeh_error err = {0};
    ck_assert_msg(eeh_problem_parse(&pb, "share.ini", TRACK_BASE, strlen(TRACK_BASE), &err) == EEH_OK, "%s", err.msg);
    eeh_params p = pb.params, q;
    int kinds[2];
    ck_assert_int_eq(eeh_companions_shareable(&p, kinds), 1); /* one-way: the drive (the no-EEH run's trace) */
    ck_assert_int_eq(kinds[0], EEH_COMPANION_DRIVE);
    q = p, q.mount = EEH_MOUNT_NONE;
    ck_assert_int_eq(eeh_companions_shareable(&q, kinds), 0);
    q = p, q.mount = EEH_MOUNT_RAIL;
    ck_assert_int_eq(eeh_companions_shareable(&q, kinds), 1);
    ck_assert_int_eq(kinds[0], EEH_COMPANION_NOEEH);
    p.coupling = EEH_COUPLING_TWO_WAY;
    ck_assert_int_eq(eeh_companions_shareable(&p, kinds), 2);
    ck_assert_int_eq(kinds[1], EEH_COMPANION_REFERENCE);

    /* the keys: lever keys change neither run, the harvester only the reference, the speed both */
    q = p, q.lever_EI = 1.5e4;
    ck_assert(eeh_companion_key(&q, EEH_COMPANION_NOEEH) == eeh_companion_key(&p, EEH_COMPANION_NOEEH));
    ck_assert(eeh_companion_key(&q, EEH_COMPANION_REFERENCE) == eeh_companion_key(&p, EEH_COMPANION_REFERENCE));
    ck_assert(eeh_companion_key(&p, EEH_COMPANION_NOEEH) != eeh_companion_key(&p, EEH_COMPANION_REFERENCE));
    q = p, q.Cl = 200;
    ck_assert(eeh_companion_key(&q, EEH_COMPANION_NOEEH) == eeh_companion_key(&p, EEH_COMPANION_NOEEH));
    ck_assert(eeh_companion_key(&q, EEH_COMPANION_REFERENCE) != eeh_companion_key(&p, EEH_COMPANION_REFERENCE));
    q = p, q.speed = 70;
    ck_assert(eeh_companion_key(&q, EEH_COMPANION_NOEEH) != eeh_companion_key(&p, EEH_COMPANION_NOEEH));

    /* "rank 1" computes both runs */
    eeh_companions *c1, *c2;
    eeh_evaluator *e1, *e2, *priv;
    ck_assert(eeh_companions_create(&c1, 0, &err) == EEH_OK && eeh_companions_create(&c2, 0, &err) == EEH_OK);
    ck_assert(eeh_evaluator_create_shared(&e1, c1, &err) == EEH_OK && eeh_evaluator_create_shared(&e2, c2, &err) == EEH_OK);
    eeh_summary s[2], got;
    for (int k = 0; k < 2; k++) ck_assert_msg(eeh_companion_run(e1, &p, kinds[k], &s[k], &err) == EEH_OK, "%s", err.msg);
    ck_assert_int_eq(eeh_evaluator_companion_runs(e1), 2);
    ck_assert(eeh_companion_run(e1, &p, kinds[0], &got, &err) == EEH_OK); /* from the store */
    ck_assert_int_eq(eeh_evaluator_companion_runs(e1), 2);
    eeht_same_summary(&got, &s[0], "no-EEH run from the store");

    /* "rank 0" puts them into its store, for a design of another lever */
    q = p, q.lever_EI = 1.5e4;
    ck_assert(!eeh_companions_find(c2, &q, EEH_COMPANION_NOEEH, NULL));
    for (int k = 0; k < 2; k++) ck_assert(eeh_companions_put(c2, &q, kinds[k], &s[k], &err) == EEH_OK);
    ck_assert(eeh_companions_put(c2, &q, kinds[0], &s[0], &err) == EEH_OK); /* a second put: nothing */
    for (int k = 0; k < 2; k++) {
        ck_assert(eeh_companions_find(c2, &q, kinds[k], &got));
        eeht_same_summary(&got, &s[k], "summary put");
    }
    long runs, hits;
    eeh_companions_counts(c2, &runs, &hits);
    ck_assert_int_eq(runs, 0);
    ck_assert_int_eq(hits, 0);
    eeh_summary a, b;
    ck_assert_msg(eeh_evaluate(e2, &q, NULL, &a, &err) == EEH_OK, "%s", err.msg);
    ck_assert_int_eq(eeh_evaluator_companion_runs(e2), 0); /* both from the summaries put */
    ck_assert(eeh_evaluator_create(&priv, &err) == EEH_OK);
    ck_assert(eeh_evaluate(priv, &q, NULL, &b, &err) == EEH_OK);
    ck_assert_int_eq(eeh_evaluator_companion_runs(priv), 2);
    eeht_same_summary(&a, &b, "two-way on the summaries put vs private");
    ck_assert(isfinite(a.paf) && isfinite(a.force_increase));

    /* the no-EEH trace: not in a summary, so that run is computed */
    eeh_trace tr = {0}, tn = {0};
    ck_assert(eeh_evaluate_traces(e2, &q, &tr, &tn, &a, &err) == EEH_OK);
    ck_assert_int_eq(eeh_evaluator_companion_runs(e2), 1);
    ck_assert(tn.n_samples > 0);
    eeht_same_summary(&a, &b, "eeh_evaluate_traces vs private");
    eeh_trace_destroy(&tr), eeh_trace_destroy(&tn);

    /* a summary travels as bytes too */
    void *blob = NULL;
    size_t len = 0;
    eeh_companions *c3;
    ck_assert(eeh_companions_create(&c3, 0, &err) == EEH_OK);
    ck_assert(eeh_companions_export(c1, &p, kinds[1], &blob, &len, &err) == EEH_OK);
    ck_assert(eeh_companions_import(c3, &q, kinds[1], blob, len, &err) == EEH_OK);
    ck_assert(eeh_companions_find(c3, &q, kinds[1], &got));
    eeht_same_summary(&got, &s[1], "reference imported");
    ck_assert(eeh_companions_import(c3, &q, kinds[0], blob, len, &err) == EEH_E_INPUT); /* not that kind */
    ck_assert(eeh_companions_import(c3, &q, kinds[1], blob, len - 1, &err) == EEH_E_INPUT); /* cut short */
    free(blob);

    /* one-way: the drive, trace and all; the evaluation on the other store runs the lever alone */
    eeh_params o = pb.params, o2 = o;
    o2.lever_EI = 1.5e4;
    eeh_summary sd;
    ck_assert(eeh_companion_run(e1, &o, EEH_COMPANION_DRIVE, &sd, &err) == EEH_OK);
    ck_assert(eeh_companions_export(c3, &o, EEH_COMPANION_DRIVE, &blob, &len, &err) == EEH_E_INPUT); /* c3 has none */
    ck_assert(eeh_companions_export(c1, &o, EEH_COMPANION_DRIVE, &blob, &len, &err) == EEH_OK);
    ck_assert(eeh_companions_import(c3, &o2, EEH_COMPANION_DRIVE, blob, len / 2, &err) == EEH_E_INPUT);
    ck_assert(!eeh_companions_find(c3, &o2, EEH_COMPANION_DRIVE, NULL));
    ck_assert_msg(eeh_companions_import(c3, &o2, EEH_COMPANION_DRIVE, blob, len, &err) == EEH_OK, "%s", err.msg);
    free(blob);
    ck_assert(eeh_companions_find(c3, &o2, EEH_COMPANION_DRIVE, &got));
    eeht_same_summary(&got, &sd, "drive imported");
    eeh_evaluator *e3;
    ck_assert(eeh_evaluator_create_shared(&e3, c3, &err) == EEH_OK);
    ck_assert_msg(eeh_evaluate(e3, &o2, NULL, &a, &err) == EEH_OK, "%s", err.msg);
    ck_assert_int_eq(eeh_evaluator_companion_runs(e3), 0);
    eeh_evaluator_destroy(priv);
    ck_assert(eeh_evaluator_create(&priv, &err) == EEH_OK);
    ck_assert(eeh_evaluate(priv, &o2, NULL, &b, &err) == EEH_OK);
    eeht_same_summary(&a, &b, "one-way on the drive imported vs private");
    ck_assert(isfinite(a.paf) && a.paf > 1);
    /* and the trace a caller asks for is the imported one, names and all */
    ck_assert(eeh_evaluate_traces(e3, &o2, &tr, &tn, &a, &err) == EEH_OK);
    ck_assert_int_eq(eeh_evaluator_companion_runs(e3), 0);
    ck_assert(tn.n_samples > 0 && eeh_trace_channel(&tn, "F_w1") >= 0 && eeh_trace_channel(&tn, "v_rail") >= 0);
    eeh_trace_destroy(&tr), eeh_trace_destroy(&tn);
    eeh_evaluator_destroy(e3);
    eeh_companions_destroy(c3);

    eeh_evaluator_destroy(e1), eeh_evaluator_destroy(e2), eeh_evaluator_destroy(priv);
    eeh_companions_destroy(c1), eeh_companions_destroy(c2);
    eeh_problem_destroy(&pb);
}
END_TEST

/* ---- bad input: one line, FILE:LINE, section, key ---- */

#define VX "[run]\nkind = analytic\n[variable analytic.x]\nlower = 0\nupper = 1\n[objective]\nminimize = analytic_q\n"

typedef struct bad_case {
    const char *name, *text;
    const char *needles[3];
} bad_case;

static const bad_case bads[] = {
    {"set_unknown_key", VX "[scenario a]\nset = vehicle.speedy=3\n",
     {":9: [scenario a] set = 'vehicle.speedy=3'", "unknown key 'vehicle.speedy'", NULL}},
    {"set_bad_value", VX "[scenario a]\nset = vehicle.speed=500\n", {":9: [scenario a] set", "vehicle.speed", NULL}},
    {"set_variable", VX "[scenario a]\nset = analytic.x=0.5\n", {":9: [scenario a] set", "design variable", NULL}},
    {"vary_unknown_key", VX "[scenarios]\nvary = vehicle.sped: 60 70\n",
     {":9: [scenarios] vary", "unknown key 'vehicle.sped'", NULL}},
    {"vary_empty_list", VX "[scenarios]\nvary = vehicle.speed:\n", {":9: [scenarios] vary", "empty list", NULL}},
    {"vary_empty_second", VX "[scenarios]\nvary = vehicle.speed: 60 70; analytic.s:\n",
     {":9: [scenarios] vary", "empty list for 'analytic.s'", NULL}},
    {"vary_no_colon", VX "[scenarios]\nvary = vehicle.speed 60 70\n", {":9: [scenarios] vary", "KEY: v1 v2", NULL}},
    {"vary_twice", VX "[scenarios]\nvary = analytic.s: 1 2; analytic.s: 3\n", {":9: [scenarios] vary", "listed twice", NULL}},
    {"negative_weight", VX "[scenario a]\nset = analytic.s=1\nweight = -1\n",
     {":10: [scenario a] weight = '-1'", "allowed a number > 0", NULL}},
    {"weights_count", VX "[scenarios]\nvary = analytic.s: 1 2\nweights = analytic.s: 1 2 3\n",
     {":10: [scenarios] weights", "3 weights for 'analytic.s', which varies over 2 values", NULL}},
    {"weights_negative", VX "[scenarios]\nvary = analytic.s: 1 2\nweights = analytic.s: 1 -2\n",
     {":10: [scenarios] weights", "allowed a number > 0", NULL}},
    {"weights_key", VX "[scenarios]\nvary = analytic.s: 1 2\nweights = vehicle.speed: 1 2\n",
     {":10: [scenarios] weights", "not a key of vary", NULL}},
    {"weights_without_vary", VX "[scenarios]\nweights = analytic.s: 1 2\n", {":9: [scenarios] weights", "need a grid", NULL}},
    {"scenario_key", VX "[scenario a]\nspeed = 3\n", {":9: [scenario a] speed", "allowed set, weight, trains_per_day", NULL}},
    {"scenarios_key", VX "[scenarios]\ngrid = 3\n", {":9: [scenarios] grid", "allowed vary, weights, nominal", NULL}},
    {"traffic_key", VX "[traffic]\ntrains = 3\n", {":9: [traffic] trains", "allowed trains_per_day", NULL}},
    {"traffic_negative", VX "[traffic]\ntrains_per_day = -3\n", {":9: [traffic] trains_per_day", "> 0", NULL}},
    {"aggregate_unknown", VX "aggregate = median\n", {":8: [objective] aggregate = 'median'", "allowed mean, min", NULL}},
    {"aggregate_quantile", VX "aggregate = quantile:1.5\n", {":8: [objective] aggregate", "quantile:P (0 <= P <= 1)", NULL}},
    {"aggregate_cvar", VX "aggregate = cvar:0\n", {":8: [objective] aggregate", "cvar:A (0 < A <= 1)", NULL}},
    {"aggregate_worst_objective", VX "aggregate = worst\n", {":8: [objective] aggregate", "allowed mean", NULL}},
    {"constraint_aggregate", VX "[constraint analytic_f]\nmax = 1\naggregate = most\n",
     {":10: [constraint analytic_f] aggregate", "allowed worst, mean", NULL}},
    {"constraint_on_objective", VX "aggregate = mean\n[constraint analytic_q]\nmax = 1\n" SCEN,
     {":10: [constraint analytic_q]", "one aggregate", NULL}},
    {"trains_and_weight", VX "[scenario a]\nset = analytic.s=1\nweight = 2\ntrains_per_day = 3\n",
     {":10: [scenario a] weight", "not both", NULL}},
    {"trains_partial", VX "[scenario a]\ntrains_per_day = 3\n[scenario b]\nset = analytic.s=2\n",
     {":9: [scenario a] trains_per_day", "every scenario needs trains_per_day", NULL}},
};

START_TEST(bad_scenario_input)
{
    const bad_case *c = &bads[_i];
    char name[96];
    snprintf(name, sizeof name, "bad_%s.ini", c->name);
    eeh_error err;
    const char *msg = load_error(name, c->text, &err);
    for (int k = 0; k < 3 && c->needles[k]; k++)
        ck_assert_msg(strstr(msg, c->needles[k]) != NULL, "%s: '%s' lacks '%s'", c->name, msg, c->needles[k]);
    ck_assert_msg(strstr(msg, name) != NULL, "%s: no file name in '%s'", c->name, msg);
}
END_TEST

/* the same through the command line: exit 2, one line, nothing written */
START_TEST(bad_scenario_cli)
{
    char path[512], cwd[512];
    tmp_file(path, sizeof path, "bad_cli.ini", VX "[scenarios]\nvary = vehicle.speed: 60 70\nweights = vehicle.speed: 1\n");
    tmp_dir(cwd, sizeof cwd, "bad_cli");
    const char *cmds[3] = {"optimize", "scan", "pareto"};
    for (int k = 0; k < 3; k++) {
        run_result rr = run_eeh(cwd, NULL, cmds[k], path, "--out", "out", "--quiet", (const char *)NULL);
        ck_assert_int_eq(rr.code, 2);
        one_line_error(&rr, "bad_cli.ini:10: [scenarios] weights = 'vehicle.speed: 1': 1 weights for 'vehicle.speed'");
        run_free(&rr);
        char out[600];
        snprintf(out, sizeof out, "%s/out/report.json", cwd);
        ck_assert(access(out, F_OK) != 0);
    }
}
END_TEST

/* named scenarios, per-scenario trains and the grid's product weights */
START_TEST(named_and_grid)
{
    eeh_study st;
    load_text(&st, "named.ini",
              VX "[scenario slow]\nset = analytic.s=1, vehicle.speed=55.56\ntrains_per_day = 30\n"
                 "[scenario fast]\nset = analytic.s=2\ntrains_per_day = 10\n");
    ck_assert_uint_eq(st.n_scen, 2);
    ck_assert_str_eq(st.scen[0].name, "slow");
    ck_assert_double_eq(st.scen[0].weight, 30);
    ck_assert_double_eq(st.trains_per_day, 40);
    load_text(&st, "grid.ini",
              VX "[scenarios]\nvary = vehicle.speed: 60 70 80; analytic.s: 1 2\n"
                 "weights = vehicle.speed: 1 2 1\n[traffic]\ntrains_per_day = 80\n");
    ck_assert_uint_eq(st.n_scen, 6);
    /* first key slowest: g3 = speed 70, s 1 */
    ck_assert_str_eq(st.scen[2].set, "vehicle.speed=70, analytic.s=1");
    ck_assert_double_eq(st.scen[2].weight, 2);
    ck_assert_double_eq(st.scen[2].vary_value[0], 70);
    ck_assert_double_eq(st.scen[2].vary_value[1], 1);
    /* trains: 80 x 2 / 8 */
    ck_assert_double_eq_tol(st.scen[2].trains_per_day, 20, 1e-12);
}
END_TEST

int main(void)
{
    Suite *s = suite_create("scenarios");
    TCase *tc = tcase_create("core");
    tcase_set_timeout(tc, 600);
    tcase_add_test(tc, aggregate_values);
    tcase_add_loop_test(tc, robust_optimum, 0, (int)(sizeof cases / sizeof cases[0]));
    tcase_add_test(tc, threads_do_not_change_numbers);
    tcase_add_test(tc, scan_aggregates);
    tcase_add_test(tc, resume_replays_aggregates);
    tcase_add_test(tc, named_and_grid);
    tcase_add_loop_test(tc, bad_scenario_input, 0, (int)(sizeof bads / sizeof bads[0]));
    tcase_add_test(tc, bad_scenario_cli);
    tcase_add_test(tc, store_shared_by_threads);
    tcase_add_test(tc, store_shared_between_processes);
    tcase_add_test(tc, companions_once_and_aggregate_equals_simulate);
    suite_add_tcase(s, tc);
    return eeht_run_suite(s);
}
