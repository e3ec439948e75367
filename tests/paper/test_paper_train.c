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
 *    wheels stay on the rail (valid).
 * Every problem of problems/paper/ has its train twin (every_twin): problems/paper_train/ holds
 * the same file name with the paper_train set (8 cars, 10 kg far end), and results/paper_train/
 * its committed results, of the same kinds as the single-car twin's (report.json, scan.json,
 * summary.json), made from the file as it is now (the report's problem hash is the file's; a
 * simulation's summary names the file and kept contact). Two of them re-run (one evaluation
 * each, two-way, 8 cars, ~5-10 s): the T5 simulation (fig10a_ei1e4_paf: PAF at EI 1e4 must be
 * the committed one to 1e-9 relative, and within the 25 % of the paper's 159) and the
 * best point of the T2 scan (fig9a_ratio_scan_cl100: its PAF to 1e-9 of the committed one). */
#include <check.h>
#include <dirent.h>
#include <inttypes.h>
#include <jansson.h>
#include <math.h>
#include <stdio.h>
#include <string.h>
#include <unistd.h>

#include "eeh/evaluate.h"
#include "eeh/problem.h"
#include "eeh/sim.h"
#include "eeh/study.h"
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

static int exists(const char *path)
{
    return access(path, F_OK) == 0;
}

/* The paper_train twin of problems/paper/<name>.ini and its committed results. */
static void check_twin(const char *name)
{
    char twin[512], res[512], single[512], path[600];
    snprintf(twin, sizeof twin, "problems/paper_train/%s.ini", name);
    snprintf(res, sizeof res, "results/paper_train/%s", name);
    snprintf(single, sizeof single, "results/paper/%s", name);
    ck_assert_msg(exists(twin), "problems/paper/%s.ini has no train twin %s", name, twin);

    eeh_problem pb;
    eeh_error err = {0};
    eeh_problem_create(&pb);
    ck_assert_msg(eeh_problem_read(&pb, twin, &err) == EEH_OK, "%s", err.msg);
    /* the paper_train set is applied (src/params/sets/paper_train.ini): 8 cars, 10 kg far end */
    ck_assert_msg(pb.params.cars == 8, "%s: %d cars, not the paper_train set's 8", twin, pb.params.cars);
    eeh_problem_destroy(&pb);

    static const char *const kinds[] = {"report.json", "scan.json", "summary.json"};
    int any = 0;
    for (size_t k = 0; k < sizeof kinds / sizeof kinds[0]; k++) {
        snprintf(path, sizeof path, "%s/%s", single, kinds[k]);
        int want = exists(path);
        snprintf(path, sizeof path, "%s/%s", res, kinds[k]);
        int have = exists(path);
        ck_assert_msg(have || !want, "%s has no %s (results/paper/%s has)", res, kinds[k], name);
        if (!have) continue;
        any = 1;
        json_error_t je;
        json_t *j = json_load_file(path, 0, &je);
        ck_assert_msg(j, "%s: %s", path, je.text);
        if (k < 2) { /* a study's result: made from this file as it is now */
            eeh_study st;
            ck_assert_msg(eeh_study_load(&st, twin, &err) == EEH_OK, "%s", err.msg);
            char want_hash[64];
            snprintf(want_hash, sizeof want_hash, "fnv1a64:%016" PRIx64, st.problem_hash);
            const char *h = json_string_value(json_object_get(json_object_get(j, "problem"), "hash"));
            ck_assert_msg(h && strcmp(h, want_hash) == 0, "%s: problem hash %s, the file's is %s (regenerate it)", path,
                          h ? h : "(none)", want_hash);
        } else { /* a simulation's summary: of this file, and the wheels stayed on the rail */
            const char *pf = json_string_value(json_object_get(j, "problem_file"));
            ck_assert_msg(pf && strcmp(pf, twin) == 0, "%s: problem_file %s, not %s", path, pf ? pf : "(none)", twin);
            ck_assert_msg(json_is_true(json_object_get(j, "valid")), "%s: lost wheel-rail contact", path);
        }
        json_decref(j);
    }
    ck_assert_msg(any, "%s: no committed result", res);
}

START_TEST(every_twin)
{
    ck_assert_int_eq(chdir(EEH_SOURCE_DIR), 0);
    DIR *d = opendir("problems/paper");
    ck_assert(d);
    int n = 0;
    struct dirent *e;
    while ((e = readdir(d))) {
        size_t len = strlen(e->d_name);
        if (len < 5 || strcmp(e->d_name + len - 4, ".ini") != 0) continue;
        char name[256];
        snprintf(name, sizeof name, "%.*s", (int)(len - 4), e->d_name);
        check_twin(name);
        n++;
    }
    closedir(d);
    ck_assert_int_ge(n, 14); /* problems/paper/ holds the 14 paper problems */
}
END_TEST

/* One two-way evaluation of a twin with one variable set (key NULL: none). */
static double rerun(const char *twin, const char *key, double x, eeh_summary *s)
{
    eeh_problem pb;
    eeh_error err = {0};
    eeh_problem_create(&pb);
    ck_assert_msg(eeh_problem_read(&pb, twin, &err) == EEH_OK, "%s", err.msg);
    eeh_params p = pb.params;
    eeh_problem_destroy(&pb);
    if (key) ck_assert(eeh_params_set_number(&p, key, x, &err) == EEH_OK);
    SET(&p, "eeh.coupling", "two_way");
    eeh_evaluator *ev;
    ck_assert(eeh_evaluator_create(&ev, &err) == EEH_OK);
    ck_assert_msg(eeh_evaluate(ev, &p, NULL, s, &err) == EEH_OK, "%s", err.msg);
    eeh_evaluator_destroy(ev);
    ck_assert_int_eq(p.cars, 8);
    return s->paf;
}

START_TEST(t5_twin_rerun)
{
    ck_assert_int_eq(chdir(EEH_SOURCE_DIR), 0);
    json_error_t je;
    json_t *j = json_load_file("results/paper_train/fig10a_ei1e4_paf/summary.json", 0, &je);
    ck_assert_msg(j, "%s", je.text);
    double committed = json_real_value(json_object_get(json_object_get(j, "summary"), "paf"));
    json_decref(j);
    eeh_summary s;
    double paf = rerun("problems/paper_train/fig10a_ei1e4_paf.ini", NULL, 0, &s);
    printf("paper_train T5 (EI 1e4): PAF %.10g (committed %.10g; paper 159)\n", paf, committed);
    ck_assert_double_eq_tol(paf, committed, 1e-9 * committed); /* deterministic runs */
    ck_assert_msg(fabs(paf / 159 - 1) <= 0.25, "T5 PAF %g not within 25 %% of 159", paf); /* issue 19's goal */
    ck_assert(eeh_summary_valid(&s));
}
END_TEST

START_TEST(t2_scan_best_rerun)
{
    ck_assert_int_eq(chdir(EEH_SOURCE_DIR), 0);
    json_error_t je;
    json_t *j = json_load_file("results/paper_train/fig9a_ratio_scan_cl100/scan.json", 0, &je);
    ck_assert_msg(j, "%s", je.text);
    json_t *best = json_object_get(j, "best");
    double r = json_real_value(json_object_get(json_object_get(best, "x"), "lever.ratio"));
    double committed = json_real_value(json_object_get(json_object_get(best, "objective"), "value"));
    json_decref(j);
    ck_assert(r >= 1 && r <= 10);
    eeh_summary s;
    double paf = rerun("problems/paper_train/fig9a_ratio_scan_cl100.ini", "lever.ratio", r, &s);
    printf("paper_train T2 scan best r_l %.6g: PAF %.10g (committed %.10g)\n", r, paf, committed);
    ck_assert_double_eq_tol(paf, committed, 1e-9 * committed);
}
END_TEST

int main(void)
{
    Suite *s = suite_create("paper_train");
    TCase *tc = tcase_create("check");
    tcase_set_timeout(tc, 600);
    tcase_add_test(tc, train_peak_holds);
    tcase_add_test(tc, every_twin);
    tcase_add_test(tc, t5_twin_rerun);
    tcase_add_test(tc, t2_scan_best_rerun);
    suite_add_tcase(s, tc);
    return eeht_run_suite(s);
}
