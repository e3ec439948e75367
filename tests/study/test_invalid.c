/* test_invalid.c: the [study] invalid rule for designs whose run lost
 * wheel-rail contact (issue 7, item 9).
 *
 * Injected evaluator (the rule is about bookkeeping, not physics):
 * analytic_f = x on x in [0, 10], maximised, and the run "loses contact"
 * (contact_lost = 1) for x > 6. Closed form per rule:
 * - infeasible (the default): those designs are kept but infeasible, the
 *   optimum is the best valid design, x = 6 (scan) / x <= 6 (optimizer,
 *   steered away as from a failed evaluation);
 * - accept: invalid designs count like any other, optimum x = 10;
 * - fail: they are failed evaluations (ok = 0, with the reason), optimum 6.
 * Also: a bad rule is refused with FILE:LINE, and the default problem's
 * figures make a valid design (eeh_summary_valid on a real summary is in
 * tests/sim/test_resolution.c). */
#include "study_test.h"

static eeh_status lossy(void *user, const eeh_params *p, eeh_summary *s, eeh_error *err)
{
    (void)user, (void)err;
    eeh_summary_clear(s);
    s->analytic_f = p->analytic_x;
    s->contact_lost = p->analytic_x > 6 + 1e-9 ? 1 : 0;
    s->loss_samples = s->contact_lost * 10;
    return EEH_OK;
}

static void problem(eeh_study *st, const char *rule, const char *study)
{
    char text[1024];
    snprintf(text, sizeof text,
             "[run]\nkind = analytic\n[variable analytic.x]\nlower = 0\nupper = 10\n"
             "[objective]\nmaximize = analytic_f\n[scan]\npoints = 11\n[study]\n%s%s%s", rule ? "invalid = " : "",
             rule ? rule : "", study);
    load_text(st, "invalid.ini", text);
}

static void scan(const char *rule, double best_x, int n_failed, int n_infeasible)
{
    eeh_study st;
    problem(&st, rule, rule ? "\n" : "");
    eeh_study_options o = {.eval = lossy};
    eeh_study_result r;
    run_study(eeh_study_scan, &st, NULL, &o, &r, NULL);
    ck_assert_uint_eq(r.n_all, 11);
    int failed = 0, infeasible = 0;
    for (size_t i = 0; i < r.n_all; i++) {
        const eeh_study_point *p = &r.all[i];
        int lost = p->x[0] > 6 + 1e-9;
        ck_assert_int_eq(p->valid, !lost && p->ok);
        if (!p->ok) {
            failed++;
            ck_assert_msg(strstr(p->reason, "contact lost"), "%s", p->reason);
        } else if (!p->feasible) {
            infeasible++;
        }
    }
    ck_assert_int_eq(failed, n_failed);
    ck_assert_int_eq(infeasible, n_infeasible);
    ck_assert_double_eq_tol(r.best.x[0], best_x, 1e-12);
    ck_assert(r.best.feasible);
    eeh_study_result_destroy(&r);
}

START_TEST(scan_rules)
{
    scan(NULL, 6, 0, 4);          /* default = infeasible: x = 7..10 */
    scan("infeasible", 6, 0, 4);
    scan("accept", 10, 0, 0);
    scan("fail", 6, 4, 0);
}
END_TEST

START_TEST(optimizer_avoids_invalid_designs)
{
    const char *rules[2] = {NULL, "accept"};
    for (int k = 0; k < 2; k++) {
        eeh_study st;
        problem(&st, rules[k], "\nalgorithm = GN_DIRECT_L\nmaxeval = 40\nlocal = none\n");
        eeh_study_options o = {.eval = lossy};
        eeh_study_result r;
        run_study(eeh_study_optimize, &st, NULL, &o, &r, NULL);
        printf("invalid = %s: optimum x = %.6g\n", rules[k] ? rules[k] : "(default)", r.best.x[0]);
        if (k == 0) {
            ck_assert(r.best.valid && r.best.feasible);
            ck_assert_double_le(r.best.x[0], 6 + 1e-9);
            ck_assert_double_ge(r.best.x[0], 5.5); /* DIRECT closes in on the edge */
        } else {
            ck_assert_double_ge(r.best.x[0], 9.5);
        }
        eeh_study_result_destroy(&r);
    }
}
END_TEST

START_TEST(bad_rule_refused)
{
    eeh_error err = {0};
    const char *msg = load_error("invalid_bad.ini",
                                 "[run]\nkind = analytic\n[variable analytic.x]\nlower = 0\nupper = 1\n"
                                 "[objective]\nmaximize = analytic_f\n[study]\ninvalid = ignore\n",
                                 &err);
    ck_assert_msg(strstr(msg, "invalid_bad.ini:9:") && strstr(msg, "allowed infeasible, accept or fail"), "%s", msg);
}
END_TEST

int main(void)
{
    Suite *s = suite_create("invalid");
    TCase *tc = tcase_create("core");
    tcase_add_test(tc, scan_rules);
    tcase_add_test(tc, optimizer_avoids_invalid_designs);
    tcase_add_test(tc, bad_rule_refused);
    suite_add_tcase(s, tc);
    SRunner *sr = srunner_create(s);
    srunner_run_all(sr, CK_NORMAL);
    int nf = srunner_ntests_failed(sr);
    srunner_free(sr);
    return nf ? 1 : 0;
}
