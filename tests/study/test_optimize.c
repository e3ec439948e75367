/* test_optimize.c: every listed global algorithm + polish finds the
 * analytic optimum through the front end (problem file -> study -> report).
 *
 * Reference: the analytic test objective (run.kind = analytic) is a
 * shifted Rastrigin f = dx^2 + dy^2 + 10 (2 - cos 2 pi dx - cos 2 pi dy),
 * dx = x - 0.3, dy = y + 0.7, whose unique global minimum is f = 0 at
 * (0.3, -0.7) (src/sim/evaluate.c); the local minima nearest to it are
 * f ~ 1 at unit offsets, so f < 1e-6 can only be the global basin.
 * Tolerance: |x - x*| <= 1e-4 on each variable and f <= 1e-6, well above
 * the polish's xtol_rel 1e-8 and below any other basin. */
#include <math.h>

#include "study_test.h"

typedef struct cfg {
    const char *name, *algorithm, *local;
    int maxeval, local_maxeval, starts;
} cfg;

static const cfg cfgs[] = {
    {"direct_l", "GN_DIRECT_L", "LN_BOBYQA", 600, 200, 1},
    {"crs2", "GN_CRS2_LM", "LN_BOBYQA", 2000, 200, 2},
    {"mlsl", "GN_MLSL_LDS", "LN_BOBYQA", 3000, 200, 1},
    {"isres", "GN_ISRES", "LN_SBPLX", 6000, 400, 2},
    {"esch", "GN_ESCH", "LN_NELDERMEAD", 6000, 400, 2},
    {"direct_cobyla", "GN_DIRECT_L", "LN_COBYLA", 600, 200, 1},
};

START_TEST(algorithm_finds_optimum)
{
    const cfg *c = &cfgs[_i];
    char text[2048], name[128], dir[512];
    snprintf(text, sizeof text,
             "[run]\nkind = analytic\n"
             "[variable analytic.x]\nlower = -3\nupper = 3\n"
             "[variable analytic.y]\nlower = -3\nupper = 3\ninitial = 2.5\n"
             "[objective]\nminimize = analytic_f\n"
             "[study]\nalgorithm = %s\nlocal = %s\nmaxeval = %d\nlocal_maxeval = %d\nstarts = %d\n"
             "xtol_rel = 1e-8\nftol_rel = 1e-14\nseed = 7\nslice_points = 5\n",
             c->algorithm, c->local, c->maxeval, c->local_maxeval, c->starts);
    snprintf(name, sizeof name, "opt_%s.ini", c->name);
    eeh_study st;
    load_text(&st, name, text);
    snprintf(name, sizeof name, "opt_%s", c->name);
    eeh_study_result r;
    run_study(eeh_study_optimize, &st, name, NULL, &r, dir);
    ck_assert(r.found);
    ck_assert_msg(fabs(r.best.x[0] - 0.3) <= 1e-4 && fabs(r.best.x[1] + 0.7) <= 1e-4 && r.best.f <= 1e-6,
                  "%s: x = (%.9g, %.9g), f = %.3g after %ld evaluations", c->name, r.best.x[0], r.best.x[1],
                  r.best.f, r.counts.simulated);
    /* the report says the same */
    json_t *j = load_json(dir, "report.json");
    json_t *opt = json_object_get(j, "optimum");
    ck_assert_double_eq_tol(json_real_value(json_object_get(json_object_get(opt, "x"), "analytic.x")), 0.3, 1e-4);
    ck_assert_double_eq_tol(json_real_value(json_object_get(json_object_get(opt, "x"), "analytic.y")), -0.7, 1e-4);
    ck_assert_str_eq(json_string_value(json_object_get(j, "algorithm")), c->algorithm);
    ck_assert_int_eq(json_integer_value(json_object_get(json_object_get(j, "evaluations"), "simulated")),
                     r.counts.simulated);
    /* the history is the search's; the slices (whole range, after the
     * search) are evaluations of their own, left out of it */
    ck_assert_int_gt(r.search_evals, 0);
    ck_assert_int_lt(r.search_evals, (long)r.n_all);
    ck_assert_int_eq((long)json_array_size(json_object_get(j, "history")), r.search_evals);
    /* machine-readable status and every figure at the optimum */
    json_t *stj = json_object_get(j, "status");
    ck_assert(json_is_true(json_object_get(stj, "success")));
    ck_assert_int_gt(json_integer_value(json_object_get(stj, "code")), 0);
    ck_assert_int_eq(json_integer_value(json_object_get(stj, "nfev")), r.counts.simulated);
    ck_assert_ptr_nonnull(json_string_value(json_object_get(stj, "message")));
    ck_assert_double_eq(json_real_value(json_object_get(json_object_get(opt, "summary"), "analytic_f")), r.best.f);
    ck_assert_str_eq(json_string_value(json_object_get(json_object_get(opt, "units"), "force_max")), "N");
    ck_assert_int_eq((int)json_array_size(json_object_get(opt, "on_bound")), 0);
    json_decref(j);
    char p[600];
    struct stat sb;
    snprintf(p, sizeof p, "%s/report.md", dir);
    ck_assert_int_eq(stat(p, &sb), 0);
    snprintf(p, sizeof p, "%s/history.csv", dir);
    ck_assert_int_eq(stat(p, &sb), 0);
    /* the cache: the same design is never simulated twice */
    for (size_t a = 1; a < r.n_all; a++) ck_assert_int_gt(r.all[a].seq, r.all[a - 1].seq);
    ck_assert_int_eq((long)r.n_all, r.counts.simulated);
    eeh_study_result_destroy(&r);
}
END_TEST

START_TEST(same_seed_repeats)
{
    /* With the same seed a stochastic study repeats bit for bit (NLopt's
     * generator is seeded per start), also with two threads. */
    const char *text = "[run]\nkind = analytic\n"
                       "[variable analytic.x]\nlower = -3\nupper = 3\n"
                       "[variable analytic.y]\nlower = -3\nupper = 3\n"
                       "[objective]\nminimize = analytic_f\n"
                       "[study]\nalgorithm = GN_CRS2_LM\nlocal = LN_BOBYQA\nmaxeval = 500\nstarts = 4\nthreads = 2\n"
                       "seed = 3\nslice_points = 0\n";
    eeh_study st;
    load_text(&st, "seed.ini", text);
    eeh_study_result a, b;
    run_study(eeh_study_optimize, &st, NULL, NULL, &a, NULL);
    run_study(eeh_study_optimize, &st, NULL, NULL, &b, NULL);
    ck_assert(a.best.x[0] == b.best.x[0] && a.best.x[1] == b.best.x[1] && a.best.f == b.best.f);
    ck_assert_int_eq(a.counts.simulated, b.counts.simulated);
    eeh_study_result_destroy(&a);
    eeh_study_result_destroy(&b);
}
END_TEST

START_TEST(constraint_is_respected)
{
    /* Minimise analytic_f with analytic.x as an integer variable (step 1):
     * the optimum on the lattice x in {..., 0, 1, ...} is x = 0, y = -0.7
     * with f = 0.09 + 10 (1 - cos 0.6 pi) = 13.18 (closed form). */
    const char *text = "[run]\nkind = analytic\n"
                       "[variable analytic.x]\nlower = -3\nupper = 3\nstep = 1\n"
                       "[variable analytic.y]\nlower = -3\nupper = 3\n"
                       "[objective]\nminimize = analytic_f\n"
                       "[study]\nalgorithm = GN_DIRECT_L\nlocal = LN_SBPLX\nmaxeval = 400\nxtol_rel = 1e-8\n";
    eeh_study st;
    load_text(&st, "step.ini", text);
    eeh_study_result r;
    run_study(eeh_study_optimize, &st, NULL, NULL, &r, NULL);
    double f = 0.09 + 10 * (1 - cos(0.6 * 3.14159265358979323846));
    ck_assert_double_eq(r.best.x[0], 0.0);
    ck_assert_double_eq_tol(r.best.x[1], -0.7, 1e-4);
    ck_assert_double_eq_tol(r.best.f, f, 1e-6);
    for (size_t i = 0; i < r.n_all; i++) ck_assert_double_eq(r.all[i].x[0], nearbyint(r.all[i].x[0]));
    eeh_study_result_destroy(&r);
}
END_TEST

START_TEST(report_answers)
{
    /* The shifted Rastrigin restricted to x in [0.35, 0.6] increases with x
     * (df/dx = 2 dx + 20 pi sin(2 pi dx) > 0 for dx in (0, 0.3]), so the
     * optimum sits on the lower bound x = 0.35, at y = -0.7: f = 0.05^2 +
     * 10 (1 - cos 0.1 pi) = 0.4918 (closed form). The report must say that
     * x is on its lower bound, give the machine-readable status, every
     * summary figure at the optimum, and slices over the whole range. */
    const char *text = "[run]\nkind = analytic\n"
                       "[variable analytic.x]\nlower = 0.35\nupper = 0.6\n"
                       "[variable analytic.y]\nlower = -3\nupper = 3\n"
                       "[objective]\nminimize = analytic_f\n"
                       "[study]\nalgorithm = GN_DIRECT_L\nlocal = LN_BOBYQA\nmaxeval = 300\nxtol_rel = 1e-8\n"
                       "slice_points = 6\n";
    eeh_study st;
    load_text(&st, "bound.ini", text);
    char dir[512];
    eeh_study_result r;
    run_study(eeh_study_optimize, &st, "bound", NULL, &r, dir);
    double f = 0.0025 + 10 * (1 - cos(0.1 * M_PI));
    ck_assert_double_eq_tol(r.best.x[0], 0.35, 1e-6);
    ck_assert_double_eq_tol(r.best.f, f, 1e-6);
    json_t *j = load_json(dir, "report.json");
    json_t *opt = json_object_get(j, "optimum");
    json_t *ob = json_object_get(opt, "on_bound");
    ck_assert_int_eq((int)json_array_size(ob), 1);
    json_t *b0 = json_array_get(ob, 0);
    ck_assert_str_eq(json_string_value(json_object_get(b0, "key")), "analytic.x");
    ck_assert_str_eq(json_string_value(json_object_get(b0, "bound")), "lower");
    ck_assert(strstr(json_string_value(json_object_get(b0, "message")), "analytic.x = 0.35 = lower bound: widen it"));
    json_t *stj = json_object_get(j, "status");
    ck_assert_str_eq(json_string_value(json_object_get(stj, "name")), eeh_study_status_name(r.status_code));
    ck_assert(strstr(json_string_value(json_object_get(stj, "message")), "lower bound: widen it"));
    json_decref(j);
    char p[600];
    snprintf(p, sizeof p, "%s/report.md", dir);
    FILE *fp = fopen(p, "r");
    ck_assert_ptr_nonnull(fp);
    static char md[1 << 16];
    size_t n = fread(md, 1, sizeof md - 1, fp);
    md[n] = '\0';
    fclose(fp);
    ck_assert(strstr(md, "**analytic.x = 0.35 = lower bound: widen it"));
    ck_assert(strstr(md, "## Every figure at the optimum"));
    ck_assert(strstr(md, "| analytic_f | "));
    ck_assert(strstr(md, "**Status: success**"));
    /* slice of x over its whole range [0.35, 0.6]: history.csv has the
     * slice evaluations at both ends, marked as such */
    snprintf(p, sizeof p, "%s/history.csv", dir);
    fp = fopen(p, "r");
    ck_assert_ptr_nonnull(fp);
    n = fread(md, 1, sizeof md - 1, fp);
    md[n] = '\0';
    fclose(fp);
    ck_assert(strstr(md, ",reason,phase\n"));
    ck_assert(strstr(md, ",slice\n"));
    /* (the old slices covered only +-5 % of the range around the optimum:
     * x <= 0.3625 here) */
    int mid = 0, hi = 0;
    for (size_t a = 0; a < r.n_all; a++)
        if (r.all[a].x[1] == r.best.x[1]) {
            mid |= fabs(r.all[a].x[0] - 0.4) < 1e-12; /* u = 0.2 */
            hi |= fabs(r.all[a].x[0] - 0.6) < 1e-12;  /* u = 1 */
        }
    ck_assert_msg(mid && hi, "the slice of analytic.x does not span [0.35, 0.6]");
    eeh_study_result_destroy(&r);
}
END_TEST


/* Issue 20, item 8: the report's confirmation.two_way_at_search_optimum is
 * the two-way value at exactly the search optimum. A one-way objective
 * f1 = -(x - 0.5)^2 (maximised) puts the search optimum at x = 0.5 in
 * [0, 10], within the confirmation polish's first step (confirm_step 0.1
 * of the range = 1) of the lower bound; BOBYQA then moves its x0 to
 * lower + step = 1 (NLopt bobyqa.c, the start-point shift) and its first
 * evaluation is there. The report took that evaluation as the value at the
 * search optimum. Two-way the evaluator returns f2 = 7 - (x - 2)^2, so the
 * expected value is f2(x*) for the reported search optimum x*, closed form
 * and exact (the evaluator is this formula). */
static eeh_status two_coupled(void *user, const eeh_params *p, eeh_summary *s, eeh_error *err)
{
    (void)user, (void)err;
    eeh_summary_clear(s);
    double x = p->analytic_x;
    s->analytic_f = p->coupling == EEH_COUPLING_TWO_WAY ? 7 - (x - 2) * (x - 2) : -(x - 0.5) * (x - 0.5);
    return EEH_OK;
}

START_TEST(confirm_reports_the_search_optimum)
{
    eeh_study st;
    load_text(&st, "confirm_bound.ini",
              "[run]\nkind = analytic\n[eeh]\ncoupling = one_way\n"
              "[variable analytic.x]\nlower = 0\nupper = 10\ninitial = 4\n"
              "[objective]\nmaximize = analytic_f\n"
              "[study]\nalgorithm = none\nlocal = LN_BOBYQA\nlocal_maxeval = 60\nslice_points = 0\n"
              "confirm = two_way\nconfirm_maxeval = 8\nconfirm_step = 0.1\n");
    char dir[512];
    eeh_study_options o = {.eval = two_coupled};
    eeh_study_result r;
    run_study(eeh_study_optimize, &st, "confirm_bound", &o, &r, dir);
    ck_assert(r.confirmed);
    double xs = r.search_best.x[0];
    ck_assert_msg(fabs(xs - 0.5) < 1e-3, "search optimum %g, want 0.5", xs); /* within BOBYQA's first step of 0 */
    printf("search optimum x = %.17g; two-way there %.17g (closed form %.17g); two-way optimum x = %.17g\n", xs,
           r.confirm_start.f, 7 - (xs - 2) * (xs - 2), r.best.x[0]);
    ck_assert(r.confirm_start.x[0] == xs);
    ck_assert(r.confirm_start.f == 7 - (xs - 2) * (xs - 2));
    json_t *j = load_json(dir, "report.json");
    json_t *c = json_object_get(j, "confirmation");
    json_t *at = json_object_get(c, "two_way_at_search_optimum");
    ck_assert(json_real_value(json_object_get(json_object_get(at, "x"), "analytic.x")) == xs);
    ck_assert(json_number_value(json_object_get(json_object_get(at, "objective"), "value")) ==
              7 - (xs - 2) * (xs - 2));
    ck_assert(json_real_value(json_object_get(json_object_get(json_object_get(c, "search_optimum"), "x"),
                                              "analytic.x")) == xs);
    json_decref(j);
    eeh_study_result_destroy(&r);
}
END_TEST

int main(void)
{
    Suite *s = suite_create("study_optimize");
    TCase *tc = tcase_create("core");
    tcase_set_timeout(tc, 600);
    tcase_add_loop_test(tc, algorithm_finds_optimum, 0, (int)(sizeof cfgs / sizeof cfgs[0]));
    tcase_add_test(tc, same_seed_repeats);
    tcase_add_test(tc, constraint_is_respected);
    tcase_add_test(tc, report_answers);
    tcase_add_test(tc, confirm_reports_the_search_optimum);
    suite_add_tcase(s, tc);
    SRunner *sr = srunner_create(s);
    srunner_run_all(sr, CK_NORMAL);
    int failed = srunner_ntests_failed(sr);
    srunner_free(sr);
    return failed ? 1 : 0;
}
