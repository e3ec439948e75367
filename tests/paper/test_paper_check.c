/* test_paper_check.c: CI keeps the paper reproduced. Runs `eeh check` on
 * the committed reports of the fast optimisation problems (results/<p>/,
 * from problems/<p>.ini): each re-runs its study (one-way search + two-way
 * confirmation) and must land on the committed optimum within the
 * problem's [check] tolerances (x_tol_rel = 1e-3 on the variable,
 * f_tol_rel = 1e-3 on the objective; references: the committed reports,
 * whose agreement with the paper is tabulated in docs/paper-reproduction.md).
 * Also: the built-in default problem is problems/fig10b_ei_peak.ini
 * (same hash), so `eeh check` of a default report accepts the file's report.
 * Runtime: about 5 s per problem on 2 cores. */
#include <check.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "eeh/study.h"
#include "testutil.h"

static int check_report(const char *problem)
{
    char cmd[1024];
    snprintf(cmd, sizeof cmd, "cd '%s' && '%s' check results/%s/report.json", EEH_SOURCE_DIR, EEH_BIN, problem);
    int rc = system(cmd);
    return rc == -1 ? -1 : WEXITSTATUS(rc);
}

static const char *const fast[] = {"fig10b_ei_peak", "fig9a_ratio_opt_cl100", "fig10a_ratio_ei100", "fig9b_power_cl",
                                   "speed_250kmh_ei_peak", "speed_350kmh_ei_peak",
                                   /* calibrated twins (parameter_set = paper) */
                                   "paper/fig10b_ei_peak", "paper/fig9a_ratio_opt_cl100"};

START_TEST(paper_optimum_holds)
{
    ck_assert_msg(check_report(fast[_i]) == 0, "eeh check results/%s/report.json failed", fast[_i]);
}
END_TEST

START_TEST(default_is_fig10b_file)
{
    ck_assert_int_eq(chdir(EEH_SOURCE_DIR), 0);
    eeh_study a, b;
    eeh_error err = {0};
    ck_assert_msg(eeh_study_load(&a, NULL, &err) == EEH_OK, "%s", err.msg);
    ck_assert_msg(eeh_study_load(&b, "problems/fig10b_ei_peak.ini", &err) == EEH_OK, "%s", err.msg);
    ck_assert_uint_eq(a.problem_hash, b.problem_hash);
    ck_assert_int_eq((int)a.n_var, 1);
    ck_assert_str_eq(a.var[0].key, "lever.EI");
    ck_assert(a.var[0].lower == 1.2e4 && a.var[0].upper == 1.31e4);
    ck_assert_str_eq(a.objective, "paf");
    ck_assert_int_eq(a.confirm, 1);
    ck_assert_int_eq(a.maxeval, b.maxeval);
}
END_TEST

int main(void)
{
    Suite *s = suite_create("paper");
    TCase *tc = tcase_create("check");
    tcase_set_timeout(tc, 600);
    tcase_add_loop_test(tc, paper_optimum_holds, 0, (int)(sizeof fast / sizeof fast[0]));
    tcase_add_test(tc, default_is_fig10b_file);
    suite_add_tcase(s, tc);
    return eeht_run_suite(s);
}
