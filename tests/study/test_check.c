/* test_check.c: `eeh check` (library form) passes on a fresh report and
 * fails, naming the figure, on a doctored one; a changed problem is an error.
 * Tolerances are the problem's [check] section: x_tol_abs = 1e-5 and
 * f_tol_abs = 1e-8 around the analytic optimum (f* = 0, so relative
 * tolerances alone would demand an exact zero). */
#include "study_test.h"

static const char *text = "[run]\nkind = analytic\n"
                          "[variable analytic.x]\nlower = -3\nupper = 3\n"
                          "[variable analytic.y]\nlower = -3\nupper = 3\n"
                          "[objective]\nminimize = analytic_f\n"
                          "[study]\nalgorithm = GN_DIRECT_L\nlocal = LN_BOBYQA\nmaxeval = 600\nxtol_rel = 1e-9\n"
                          "slice_points = 0\n"
                          "[check]\nx_tol_rel = 1e-4\nx_tol_abs = 1e-5\nf_tol_abs = 1e-8\n";

static int run_check(const char *report, char **out, eeh_status *st)
{
    size_t n;
    FILE *f = open_memstream(out, &n);
    int pass = -1;
    eeh_error err = {0};
    *st = eeh_study_check(report, f, &pass, &err);
    if (*st) fprintf(f, "error: %s\n", err.msg);
    fclose(f);
    return pass;
}

static void doctor(const char *src, const char *dst, const char *key, double v)
{
    json_error_t je;
    json_t *j = json_load_file(src, 0, &je);
    ck_assert_ptr_nonnull(j);
    json_t *opt = json_object_get(j, "optimum");
    if (!strcmp(key, "objective"))
        json_object_set_new(json_object_get(opt, "objective"), "value", json_real(v));
    else
        json_object_set_new(json_object_get(opt, "x"), key, json_real(v));
    ck_assert_int_eq(json_dump_file(j, dst, JSON_INDENT(2) | JSON_REAL_PRECISION(17)), 0);
    json_decref(j);
}

START_TEST(check_fresh_and_doctored)
{
    char prob[512], dir[512], rep[600], bad[600];
    tmp_file(prob, sizeof prob, "checked.ini", text);
    eeh_study st;
    eeh_error err = {0};
    ck_assert_msg(eeh_study_load(&st, prob, &err) == EEH_OK, "%s", err.msg);
    tmp_dir(dir, sizeof dir, "checked");
    eeh_study_options o = {0};
    o.quiet = 1;
    o.out_dir = dir;
    eeh_study_result r;
    ck_assert_int_eq(eeh_study_optimize(&st, &o, &r, &err), EEH_OK);
    eeh_study_result_free(&r);
    snprintf(rep, sizeof rep, "%s/report.json", dir);

    char *out;
    eeh_status s;
    ck_assert_msg(run_check(rep, &out, &s) == 1 && s == EEH_OK, "%s", out);
    ck_assert_ptr_nonnull(strstr(out, "pass"));
    free(out);

    snprintf(bad, sizeof bad, "%s/doctored_f.json", dir);
    doctor(rep, bad, "objective", 0.25);
    ck_assert_int_eq(run_check(bad, &out, &s), 0);
    ck_assert_int_eq(s, EEH_OK);
    /* the failing row names the figure */
    char *row = strstr(out, "analytic_f");
    ck_assert_msg(row && strstr(row, "FAIL"), "%s", out);
    ck_assert_ptr_nonnull(strstr(out, "0.25"));
    free(out);

    snprintf(bad, sizeof bad, "%s/doctored_x.json", dir);
    doctor(rep, bad, "analytic.y", -0.69);
    ck_assert_int_eq(run_check(bad, &out, &s), 0);
    row = strstr(out, "analytic.y");
    ck_assert_msg(row && strncmp(strchr(row, '\n') - 4, "FAIL", 4) == 0, "%s", out);
    row = strstr(out, "analytic.x");
    ck_assert_msg(row && strncmp(strchr(row, '\n') - 2, "ok", 2) == 0, "%s", out);
    free(out);

    /* the problem changed since the report: an error, not a comparison */
    FILE *f = fopen(prob, "a");
    fputs("; edited\n", f);
    fclose(f);
    ck_assert_int_eq(run_check(rep, &out, &s), 0);
    ck_assert_int_eq(s, EEH_E_INPUT);
    ck_assert_ptr_nonnull(strstr(out, "changed since the report"));
    free(out);
}
END_TEST

int main(void)
{
    Suite *s = suite_create("study_check");
    TCase *tc = tcase_create("core");
    tcase_add_test(tc, check_fresh_and_doctored);
    suite_add_tcase(s, tc);
    SRunner *sr = srunner_create(s);
    srunner_run_all(sr, CK_NORMAL);
    int failed = srunner_ntests_failed(sr);
    srunner_free(sr);
    return failed ? 1 : 0;
}
