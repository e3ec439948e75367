/* test_pareto.c: epsilon-constraint fronts.
 *
 * Two-objective test problem (injected evaluator, until a second analytic
 * figure exists): f1 = (x - 1)^2 + y^2 reported as analytic_f, f2 =
 * (x + 1)^2 + y^2 reported as power_mean, both minimised. Closed form: the
 * Pareto set is the segment y = 0, x in [-1, 1], on which sqrt f1 + sqrt f2
 * = 2; the ends are f1 = 0 (x = 1) and f2 = 0 (x = -1). Tolerances: 1e-3
 * on sqrt f1 + sqrt f2 and 1e-6 on the ends (COBYLA converges to ~1e-8 in x). */
#include <math.h>

#include "study_test.h"

static eeh_status two(void *user, const eeh_params *p, eeh_summary *s, eeh_error *err)
{
    (void)user, (void)err;
    double *d = (double *)s;
    for (size_t i = 0; i < sizeof *s / sizeof(double); i++) d[i] = NAN;
    double x = p->analytic_x, y = p->analytic_y;
    s->analytic_f = (x - 1) * (x - 1) + y * y;
    s->power_mean = (x + 1) * (x + 1) + y * y;
    return EEH_OK;
}

static const char *text = "[run]\nkind = analytic\n"
                          "[variable analytic.x]\nlower = -2\nupper = 2\n"
                          "[variable analytic.y]\nlower = -2\nupper = 2\ninitial = 1\n"
                          "[objective]\nminimize = analytic_f\n"
                          "[pareto]\nobjective2 = power_mean\nsense = minimize\npoints = 7\n"
                          "[study]\nalgorithm = none\nlocal = LN_COBYLA\nlocal_maxeval = 400\nxtol_rel = 1e-9\n"
                          "local_step = 0.1\n";

START_TEST(front_is_non_dominated_and_ends_match)
{
    eeh_study st;
    load_text(&st, "pareto.ini", text);
    char dir[512];
    eeh_study_options o = {.eval = two};
    eeh_study_result r;
    run_study(eeh_study_pareto, &st, "pareto", &o, &r, dir);
    ck_assert_int_ge(r.n_points, 5);
    size_t nc = st.n_con;
    for (size_t k = 0; k < r.n_points; k++) {
        const eeh_study_point *p = &r.points[k];
        /* non-dominated among every evaluated design */
        for (size_t i = 0; i < r.n_all; i++) {
            const eeh_study_point *q = &r.all[i];
            if (!q->feasible) continue;
            int dom = q->f <= p->f && q->g[nc] <= p->g[nc] && (q->f < p->f || q->g[nc] < p->g[nc]);
            ck_assert_msg(!dom, "front point %zu (%g, %g) dominated by evaluation %ld (%g, %g)", k, p->f, p->g[nc],
                          q->seq, q->f, q->g[nc]);
        }
        ck_assert_double_eq_tol(sqrt(p->f) + sqrt(p->g[nc]), 2.0, 1e-3);
    }
    /* ends = single-objective optima */
    ck_assert_double_le(r.end1.f, 1e-6);
    ck_assert_double_le(r.end2.g[nc], 1e-6);
    ck_assert_double_eq_tol(r.points[0].f, r.end1.f, 1e-6);
    ck_assert_double_eq_tol(r.points[r.n_points - 1].g[nc], r.end2.g[nc], 1e-6);
    json_t *j = load_json(dir, "pareto.json");
    ck_assert_int_eq(json_array_size(json_object_get(j, "front")), r.n_points);
    ck_assert_int_eq(json_integer_value(json_object_get(j, "dominated_removed")), r.pareto_dominated);
    json_decref(j);
    eeh_study_result_destroy(&r);
}
END_TEST

START_TEST(needs_constrained_algorithm)
{
    eeh_study st;
    load_text(&st, "pareto_bad.ini",
              "[run]\nkind = analytic\n[variable analytic.x]\nlower = -2\nupper = 2\n"
              "[objective]\nminimize = analytic_f\n[pareto]\nobjective2 = power_mean\n"
              "[study]\nalgorithm = GN_DIRECT_L\nlocal = LN_BOBYQA\n");
    eeh_study_options o = {0};
    o.quiet = 1;
    o.eval = two;
    eeh_study_result r;
    eeh_error err = {0};
    ck_assert_int_eq(eeh_study_pareto(&st, &o, &r, &err), EEH_E_INPUT);
    ck_assert_ptr_nonnull(strstr(err.msg, "GN_ISRES"));
    ck_assert_ptr_nonnull(strstr(err.msg, "LN_COBYLA"));
}
END_TEST

int main(void)
{
    Suite *s = suite_create("study_pareto");
    TCase *tc = tcase_create("core");
    tcase_add_test(tc, front_is_non_dominated_and_ends_match);
    tcase_add_test(tc, needs_constrained_algorithm);
    suite_add_tcase(s, tc);
    SRunner *sr = srunner_create(s);
    srunner_run_all(sr, CK_NORMAL);
    int failed = srunner_ntests_failed(sr);
    srunner_free(sr);
    return failed ? 1 : 0;
}
