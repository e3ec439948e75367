/* test_resume.c: an interrupted study resumed from its journal ends with
 * the same optimum as an uninterrupted one, simulates no design twice,
 * and hits the cache for every journaled design it asks for again.
 * Exact comparisons: with the same seed the search replays bit for bit. */
#include <math.h>
#include <unistd.h>

#include "study_test.h"

static const char *text = "[run]\nkind = analytic\n"
                          "[variable analytic.x]\nlower = -3\nupper = 3\n"
                          "[variable analytic.y]\nlower = -3\nupper = 3\n"
                          "[objective]\nminimize = analytic_f\n"
                          "[constraint analytic_f]\nmax = 50\n"
                          "[study]\nalgorithm = GN_CRS2_LM\nlocal = LN_SBPLX\nmaxeval = 400\nlocal_maxeval = 100\n"
                          "starts = 2\nthreads = 2\nseed = 11\nslice_points = 5\n";

START_TEST(resume_replays_without_repeating)
{
    eeh_study st;
    load_text(&st, "resume.ini", text);
    char full[512], part[512];
    tmp_dir(full, sizeof full, "resume_full");
    tmp_dir(part, sizeof part, "resume_part");
    eeh_study_options o = {0};
    o.quiet = 1;
    o.out_dir = full;
    eeh_study_result rf, r1, r2;
    eeh_error err = {0};
    ck_assert_msg(eeh_study_optimize(&st, &o, &rf, &err) == EEH_OK, "%s", err.msg);
    ck_assert(!rf.interrupted);

    /* interrupted after 150 new simulations: the best-so-far report is written */
    o.out_dir = part;
    o.stop_after = 150;
    ck_assert_msg(eeh_study_optimize(&st, &o, &r1, &err) == EEH_OK, "%s", err.msg);
    ck_assert(r1.interrupted);
    ck_assert_int_eq(r1.counts.simulated, 150);
    json_t *j = load_json(part, "report.json");
    ck_assert(json_is_true(json_object_get(j, "interrupted")));
    json_decref(j);

    /* a line cut short by the interruption is ignored on resume */
    char jp[600];
    snprintf(jp, sizeof jp, "%s/journal-optimize.tsv", part);
    FILE *f = fopen(jp, "a");
    fputs("151\tok\t0.1", f);
    fclose(f);

    o.stop_after = 0;
    o.resume = 1;
    ck_assert_msg(eeh_study_optimize(&st, &o, &r2, &err) == EEH_OK, "%s", err.msg);
    ck_assert(!r2.interrupted);
    ck_assert_int_eq(r2.counts.resumed, 150);
    /* no design simulated twice: journaled + new = the uninterrupted count */
    ck_assert_int_eq(r2.counts.resumed + r2.counts.simulated, rf.counts.simulated);
    ck_assert_int_eq((long)r2.n_all, rf.counts.simulated);
    /* every journaled design is asked for again by the replay: cache hits */
    ck_assert_int_ge(r2.counts.cache_hits, 150 + rf.counts.cache_hits);
    ck_assert(r2.best.x[0] == rf.best.x[0] && r2.best.x[1] == rf.best.x[1] && r2.best.f == rf.best.f);
    ck_assert_double_eq_tol(rf.best.x[0], 0.3, 1e-4);

    /* a journal of another problem is refused */
    eeh_study other = st;
    other.problem_hash ^= 1;
    eeh_study_result r3;
    ck_assert_int_eq(eeh_study_optimize(&other, &o, &r3, &err), EEH_E_INPUT);
    ck_assert_ptr_nonnull(strstr(err.msg, "journal"));
    eeh_study_result_free(&rf);
    eeh_study_result_free(&r1);
    eeh_study_result_free(&r2);
}
END_TEST

static eeh_status flaky(void *user, const eeh_params *p, eeh_summary *s, eeh_error *err)
{
    /* analytic_f, but "diverges" for x > 1 (a failed evaluation) */
    (void)user;
    double *d = (double *)s;
    for (size_t i = 0; i < sizeof *s / sizeof(double); i++) d[i] = NAN;
    if (p->analytic_x > 1) return eeh_fail(err, EEH_E_DIVERGED, "test divergence at x = %g", p->analytic_x);
    double dx = p->analytic_x - 0.3, dy = p->analytic_y + 0.7;
    s->analytic_f = dx * dx + dy * dy + 10 * (2 - cos(2 * M_PI * dx) - cos(2 * M_PI * dy));
    return EEH_OK;
}

START_TEST(failures_are_counted_and_survived)
{
    /* DIRECT-L tolerates the finite penalty; BOBYQA polish is stopped only
     * if it meets a failure. Either way the optimum is found and the report
     * counts the failures with their reason. */
    eeh_study st;
    load_text(&st, "flaky.ini",
              "[run]\nkind = analytic\n"
              "[variable analytic.x]\nlower = -3\nupper = 3\n"
              "[variable analytic.y]\nlower = -3\nupper = 3\n"
              "[objective]\nminimize = analytic_f\n"
              "[study]\nalgorithm = GN_DIRECT_L\nlocal = LN_BOBYQA\nmaxeval = 600\nxtol_rel = 1e-8\n");
    char dir[512];
    tmp_dir(dir, sizeof dir, "flaky");
    eeh_study_options o = {0};
    o.quiet = 1;
    o.out_dir = dir;
    o.eval = flaky;
    eeh_study_result r;
    eeh_error err = {0};
    ck_assert_msg(eeh_study_optimize(&st, &o, &r, &err) == EEH_OK, "%s", err.msg);
    ck_assert_int_gt(r.counts.failed, 0);
    ck_assert_double_eq_tol(r.best.x[0], 0.3, 1e-4);
    ck_assert_double_eq_tol(r.best.x[1], -0.7, 1e-4);
    long nf = 0;
    for (size_t i = 0; i < r.n_all; i++)
        if (!r.all[i].ok) {
            nf++;
            ck_assert_ptr_nonnull(strstr(r.all[i].reason, "test divergence"));
        }
    ck_assert_int_eq(nf, r.counts.failed);
    json_t *j = load_json(dir, "report.json");
    ck_assert_int_eq(json_integer_value(json_object_get(json_object_get(j, "evaluations"), "failed")), nf);
    json_decref(j);
    eeh_study_result_free(&r);
}
END_TEST

START_TEST(stop_flag_before_anything_writes_no_report)
{
    /* the flag a SIGINT handler sets: the study stops before simulating
     * anything, so there is no best-so-far to report: no report is written
     * (a stop after some evaluations reports them: resume_replays_without_repeating) */
    eeh_study st;
    load_text(&st, "flag.ini", text);
    char dir[512];
    tmp_dir(dir, sizeof dir, "flag");
    char rep[600];
    snprintf(rep, sizeof rep, "%s/report.json", dir);
    remove(rep);
    volatile sig_atomic_t flag = 1;
    eeh_study_options o = {0};
    o.quiet = 1;
    o.out_dir = dir;
    o.stop = &flag;
    eeh_study_result r;
    eeh_error err = {0};
    ck_assert_msg(eeh_study_optimize(&st, &o, &r, &err) == EEH_OK, "%s", err.msg);
    ck_assert(r.interrupted);
    ck_assert(!r.found);
    ck_assert_int_eq(r.counts.simulated, 0);
    ck_assert_int_ne(access(rep, F_OK), 0);
    eeh_study_result_free(&r);
}
END_TEST

int main(void)
{
    Suite *s = suite_create("study_resume");
    TCase *tc = tcase_create("core");
    tcase_add_test(tc, resume_replays_without_repeating);
    tcase_add_test(tc, failures_are_counted_and_survived);
    tcase_add_test(tc, stop_flag_before_anything_writes_no_report);
    suite_add_tcase(s, tc);
    SRunner *sr = srunner_create(s);
    srunner_run_all(sr, CK_NORMAL);
    int failed = srunner_ntests_failed(sr);
    srunner_free(sr);
    return failed ? 1 : 0;
}
