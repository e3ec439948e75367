/* test_paper_train.c: CI keeps the train reading of the paper's peak (issue 19;
 * docs/paper-reproduction.md, "Train reading"). A reduced check, because re-running
 * `eeh check results/paper_train/fig10b_ei_peak/report.json` (one-way search + 10 two-way
 * 8-car evaluations, 6-8 min on the shared 2 cores) would exceed the suite's budget: the
 * committed report's optimum is re-evaluated once, two-way (one 8-car evaluation: three
 * runs, 5-15 s), and
 *  - its PAF must be the committed one to 1e-9 relative (the runs are deterministic: a model
 *    change that moves the train reading fails here; reference: the committed report);
 *  - the committed optimum must be interior (not on a bound of [1.2e4, 1.31e4]) and meet the
 *    issue's goals: EI within 2 % of 1.29e4, PAF within 10 % of 430.2 (paper Fig. 10b);
 *  - the lever is the lightly damped one the reading rests on: lever_zeta < 0.07 and the
 *    wheels stay on the rail (valid). */
#include <check.h>
#include <jansson.h>
#include <math.h>
#include <stdio.h>
#include <string.h>
#include <unistd.h>

#include "eeh/evaluate.h"
#include "eeh/problem.h"
#include "eeh/sim.h"
#include "testutil.h"

START_TEST(train_peak_holds)
{
    ck_assert_int_eq(chdir(EEH_SOURCE_DIR), 0);
    json_error_t je;
    json_t *rep = json_load_file("results/paper_train/fig10b_ei_peak/report.json", 0, &je);
    ck_assert_msg(rep, "results/paper_train/fig10b_ei_peak/report.json: %s", je.text);
    json_t *opt = json_object_get(rep, "optimum");
    double ei = json_real_value(json_object_get(json_object_get(opt, "x"), "lever.EI"));
    double paf = json_real_value(json_object_get(json_object_get(opt, "objective"), "value"));
    ck_assert_int_eq((int)json_array_size(json_object_get(opt, "on_bound")), 0);
    ck_assert_msg(ei > 1.2e4 * (1 + 1e-6) && ei < 1.31e4 * (1 - 1e-6), "EI %g on a bound", ei);
    ck_assert_msg(fabs(ei / 1.29e4 - 1) <= 0.02, "EI %g not within 2 %% of 1.29e4", ei);
    ck_assert_msg(fabs(paf / 430.2 - 1) <= 0.10, "PAF %g not within 10 %% of 430.2", paf);

    eeh_problem pb;
    eeh_error err = {0};
    eeh_problem_create(&pb);
    ck_assert_msg(eeh_problem_read(&pb, "problems/paper_train/fig10b_ei_peak.ini", &err) == EEH_OK, "%s", err.msg);
    eeh_params p = pb.params;
    eeh_problem_destroy(&pb);
    ck_assert(eeh_params_set_number(&p, "lever.EI", ei, &err) == EEH_OK);
    SET(&p, "eeh.coupling", "two_way");
    eeh_evaluator *ev;
    ck_assert(eeh_evaluator_create(&ev, &err) == EEH_OK);
    eeh_summary s;
    ck_assert_msg(eeh_evaluate(ev, &p, NULL, &s, &err) == EEH_OK, "%s", err.msg);
    eeh_evaluator_destroy(ev);
    printf("paper_train Fig. 10b optimum EI %.6g: PAF %.10g (committed %.10g), lever_zeta %.4g, band_share %.4g, "
           "cars %d\n",
           ei, s.paf, paf, s.lever_zeta, s.band_share, p.cars);
    ck_assert_double_eq_tol(s.paf, paf, 1e-9 * paf);
    ck_assert_int_eq(p.cars, 8);
    ck_assert(eeh_summary_valid(&s));
    ck_assert_double_lt(s.lever_zeta, 0.07);
    json_decref(rep);
}
END_TEST

int main(void)
{
    Suite *s = suite_create("paper_train");
    TCase *tc = tcase_create("check");
    tcase_set_timeout(tc, 600);
    tcase_add_test(tc, train_peak_holds);
    suite_add_tcase(s, tc);
    return eeht_run_suite(s);
}
