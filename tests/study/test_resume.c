/* test_resume.c: an interrupted study resumed from its journal ends with
 * the same optimum as an uninterrupted one, simulates no design twice,
 * and hits the cache for every journaled design it asks for again.
 * Exact comparisons: with the same seed the search replays bit for bit.
 * A stop in the middle of a batch (the SIGINT flag) counts only what ran,
 * and the journal resumed after it is the uninterrupted one byte for byte,
 * also when the backend finished the batch's jobs out of order (as MPI
 * ranks do). */
#include <math.h>
#include <pthread.h>
#include <unistd.h>

#include "study/core/backend.h"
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
    eeh_study_result rf, r1, r2;
    run_study(eeh_study_optimize, &st, "resume_full", NULL, &rf, full);
    ck_assert(!rf.interrupted);

    /* interrupted after 150 new simulations: the best-so-far report is written */
    run_study(eeh_study_optimize, &st, "resume_part", &(eeh_study_options){.stop_after = 150}, &r1, part);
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

    eeh_study_options o = {.resume = 1};
    run_study(eeh_study_optimize, &st, "resume_part", &o, &r2, NULL);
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
    eeh_error err = {0};
    o.out_dir = part;
    o.quiet = 1;
    ck_assert_int_eq(eeh_study_optimize(&other, &o, &r3, &err), EEH_E_INPUT);
    ck_assert_ptr_nonnull(strstr(err.msg, "journal"));
    eeh_study_result_destroy(&rf);
    eeh_study_result_destroy(&r1);
    eeh_study_result_destroy(&r2);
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
    eeh_study_options o = {.eval = flaky};
    eeh_study_result r;
    run_study(eeh_study_optimize, &st, "flaky", &o, &r, dir);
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
    eeh_study_result_destroy(&r);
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
    eeh_study_result_destroy(&r);
}
END_TEST


/* ---- a stop in the middle of a batch ---- */

static long records(const char *journal)
{
    long n = -2; /* the two header lines */
    for (const char *c = journal; *c; c++) n += *c == '\n';
    return n;
}

/* A backend that runs the jobs of a batch one at a time in the order 1, 0,
 * 3, 2, 5, 4, ... (a job finishing before one submitted earlier, as on MPI
 * ranks), raising *flag (the SIGINT flag) once its stop_at-th job has run. */
typedef struct swapped {
    study_backend base;
    study_runner *r;
    eeh_evaluator *ev;
    volatile sig_atomic_t *flag;
    long stop_at, ran;
    int gap; /* the stop cancelled a job after a later one had run */
} swapped;

static eeh_status swapped_run(study_backend *b, const study_job *jobs, size_t n, study_result *res, study_done_fn done,
                              void *user, eeh_error *err)
{
    (void)err;
    swapped *s = (swapped *)b;
    for (size_t i = 0; i < n; i++) res[i].ran = 0;
    for (size_t k = 0; k < n; k++) {
        size_t i = (k ^ 1) < n ? k ^ 1 : k;
        study_runner_run(s->r, s->ev, &jobs[i], &res[i]);
        if (++s->ran == s->stop_at) *s->flag = 1, s->gap = i > k;
        if (done && done(user, i, &res[i])) break;
    }
    return EEH_OK;
}

static int swapped_workers(const study_backend *b)
{
    (void)b;
    return 2;
}

static void swapped_destroy(study_backend *b)
{
    swapped *s = (swapped *)b;
    eeh_evaluator_destroy(s->ev);
    study_runner_destroy(s->r);
}

static const study_backend_ops swapped_ops = {"swapped", swapped_run, swapped_workers, swapped_destroy};

static void swapped_init(swapped *s, const eeh_study *st, volatile sig_atomic_t *flag, long stop_at)
{
    memset(s, 0, sizeof *s);
    s->base.ops = &swapped_ops;
    s->flag = flag, s->stop_at = stop_at;
    eeh_error err = {0};
    ck_assert_msg(study_runner_create(&s->r, st, NULL, NULL, NULL, NULL, &err) == EEH_OK, "%s", err.msg);
    ck_assert_msg(study_runner_evaluator(s->r, &s->ev, &err) == EEH_OK, "%s", err.msg);
}

/* The SIGINT flag raised by the evaluation itself, after `at` evaluations. */
typedef struct stopper {
    volatile sig_atomic_t *flag;
    long at, n;
    pthread_mutex_t mu;
} stopper;

static eeh_status stopping_eval(void *user, const eeh_params *p, eeh_summary *s, eeh_error *err)
{
    stopper *k = user;
    pthread_mutex_lock(&k->mu);
    if (++k->n == k->at) *k->flag = 1;
    pthread_mutex_unlock(&k->mu);
    return eeh_evaluate(NULL, p, NULL, s, err);
}

static eeh_status run_cmd(int scan, const eeh_study *st, const eeh_study_options *o, eeh_study_result *r, eeh_error *err)
{
    return scan ? eeh_study_scan(st, o, r, err) : eeh_study_optimize(st, o, r, err);
}

/* Stop the study (scan or optimize) of text in the middle of a batch,
 * resume it, and compare with the uninterrupted run: the interrupted run
 * counts only the designs that ran and journals them as the first records of
 * the uninterrupted journal; the resumed journal is the uninterrupted one. */
static void stop_and_resume(int scan, const char *name, const char *text, int swap, long stop_at)
{
    const char *cmd = scan ? "scan" : "optimize", *jname = scan ? "journal-scan.tsv" : "journal-optimize.tsv";
    eeh_study st;
    char ini[64], full[512], part[512];
    snprintf(ini, sizeof ini, "%s.ini", name);
    load_text(&st, ini, text);
    snprintf(ini, sizeof ini, "%s_full", name);
    tmp_dir(full, sizeof full, ini);
    snprintf(ini, sizeof ini, "%s_part", name);
    tmp_dir(part, sizeof part, ini);
    char rm[1200];
    snprintf(rm, sizeof rm, "rm -rf '%s' '%s'", full, part);
    ck_assert_int_eq(system(rm), 0);
    eeh_error err = {0};
    eeh_study_result rf, r1, r2;
    eeh_study_options o = {0};
    o.quiet = 1;
    o.out_dir = full;
    ck_assert_msg(run_cmd(scan, &st, &o, &rf, &err) == EEH_OK, "%s", err.msg);
    char *jf = dir_text(full, jname);

    volatile sig_atomic_t flag = 0;
    swapped sw;
    stopper k = {&flag, stop_at, 0, PTHREAD_MUTEX_INITIALIZER};
    o.out_dir = part;
    o.stop = &flag;
    if (swap) {
        swapped_init(&sw, &st, &flag, stop_at);
        o.backend = &sw.base;
    } else {
        o.eval = stopping_eval, o.eval_user = &k;
    }
    ck_assert_msg(run_cmd(scan, &st, &o, &r1, &err) == EEH_OK, "%s", err.msg);
    if (swap) {
        ck_assert_msg(sw.gap, "%s %s: stop_at %ld makes no gap", name, cmd, stop_at);
        study_backend_destroy(&sw.base);
    }
    ck_assert_msg(r1.interrupted, "%s %s: not interrupted", name, cmd);
    char *jp = dir_text(part, jname);
    long n1 = records(jp);
    /* what ran and was journaled is what is counted */
    ck_assert_int_eq(r1.counts.simulated, n1);
    ck_assert_int_gt(n1, 0);
    ck_assert_int_lt(n1, rf.counts.simulated);
    if (swap && scan) ck_assert_int_eq(n1, stop_at - 1); /* the last job ran after one that was cancelled: dropped */
    if (scan) {
        long done = 0;
        for (size_t i = 0; i < r1.n_points; i++) done += r1.points[i].seq > 0;
        ck_assert_int_eq(done, n1);
        json_t *j = load_json(part, "scan.json");
        ck_assert_int_eq(json_integer_value(json_object_get(json_object_get(j, "status"), "done")), n1);
        json_decref(j);
    }
    /* the interrupted journal is the start of the uninterrupted one */
    ck_assert_msg(!strncmp(jf, jp, strlen(jp)), "%s %s: interrupted journal is not a prefix:\n%s", name, cmd, jp);

    o.stop = NULL, o.backend = NULL, o.eval = NULL, o.eval_user = NULL;
    o.resume = 1;
    ck_assert_msg(run_cmd(scan, &st, &o, &r2, &err) == EEH_OK, "%s", err.msg);
    ck_assert(!r2.interrupted);
    ck_assert_int_eq(r2.counts.resumed, n1);
    ck_assert_int_eq(r2.counts.resumed + r2.counts.simulated, rf.counts.simulated);
    char *j2 = dir_text(part, jname);
    ck_assert_msg(!strcmp(jf, j2), "%s %s: resumed journal differs from the uninterrupted one", name, cmd);
    ck_assert(r2.best.f == rf.best.f && r2.best.seq == rf.best.seq);
    free(jf), free(jp), free(j2);
    eeh_study_result_destroy(&rf);
    eeh_study_result_destroy(&r1);
    eeh_study_result_destroy(&r2);
}

static const char *scan_text = "[run]\nkind = analytic\n"
                               "[variable analytic.x]\nlower = -3\nupper = 3\n"
                               "[objective]\nminimize = analytic_f\n"
                               "[scan]\npoints = 24\n[study]\nthreads = %d\n";
static const char *gang_text = "[run]\nkind = analytic\n"
                               "[variable analytic.x]\nlower = -3\nupper = 3\n"
                               "[variable analytic.y]\nlower = -3\nupper = 3\n"
                               "[objective]\nminimize = analytic_f\n"
                               "[study]\nalgorithm = GN_CRS2_LM\nlocal = LN_SBPLX\nmaxeval = 60\nlocal_maxeval = 30\n"
                               "starts = 3\nthreads = %d\nseed = 5\nslice_points = 5\n";

START_TEST(stop_mid_batch_counts_what_ran)
{
    /* A 24-design scan stopped by the flag after its 6th evaluation: every
     * design had its seq number when the batch began; the 18 cancelled
     * ones give theirs back ("6 of 24 designs evaluated", not "24 of 24"). */
    char t[1024];
    snprintf(t, sizeof t, scan_text, 1);
    stop_and_resume(1, "midscan1", t, 0, 6);
    snprintf(t, sizeof t, scan_text, 2); /* 2 threads: the job in flight finishes too */
    stop_and_resume(1, "midscan2", t, 0, 6);
    snprintf(t, sizeof t, gang_text, 2); /* three starts in lockstep rounds */
    stop_and_resume(0, "midgang2", t, 0, 40);
}
END_TEST

START_TEST(stop_with_jobs_finished_out_of_order)
{
    /* Jobs run 1, 0, 3, 2, ...; the stop comes with the 7th: jobs 0-5 and 7
     * ran, 6 was cancelled. Job 7's design is dropped with it (not journaled,
     * not counted), so the journal has no gap and the resumed one is the
     * uninterrupted one. */
    char t[1024];
    snprintf(t, sizeof t, scan_text, 2);
    stop_and_resume(1, "swapscan", t, 1, 7);
    snprintf(t, sizeof t, gang_text, 2);
    stop_and_resume(0, "swapgang", t, 1, 40);
}
END_TEST


/* ---- issue 20, item 9: a resumed report equals the uninterrupted one ----
 *
 * The report of a study stopped (stop_after = k new simulations) and then
 * resumed, repeatedly until it completes, must equal the uninterrupted
 * run's except the facts of the run: wall and job times, the backend's
 * busy share, and how the evaluations split into simulated / resumed /
 * cache hits / companion runs (their sum simulated + resumed, status.nfev,
 * is compared). Before the fix the resumed report's history took the
 * journaled slice points for search points (34 -> 39 entries in the
 * issue's case) with a best-so-far of theirs, and status.nfev lost the
 * nominal study's journaled evaluations. The problems: a plain optimize
 * with slices, and a robust one (five scenarios, the nominal comparison,
 * slices); the stops fall in the search, the slices and (robust) the
 * nominal study. history.csv must be byte-identical too. (The comparison:
 * study_report_facts, study_test.h.) */
static void resumed_equals_uninterrupted(const char *name, const char *text, const double *stops, size_t n_stops)
{
    eeh_study st;
    load_text(&st, name, text);
    char full[512], part[512], cmd[1200];
    tmp_dir(full, sizeof full, "resume_same_full");
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", full);
    ck_assert_int_eq(system(cmd), 0);
    eeh_study_options o = {0};
    o.quiet = 1;
    o.out_dir = full;
    eeh_study_result rf;
    eeh_error err = {0};
    ck_assert_msg(eeh_study_optimize(&st, &o, &rf, &err) == EEH_OK, "%s", err.msg);
    ck_assert(!rf.interrupted);
    char *want = study_report_facts(full), *want_h = dir_text(full, "history.csv");
    long total = rf.counts.simulated;
    for (size_t k = 0; k < n_stops; k++) {
        /* stop_after counts per engine: stops[k] < 0: two evaluations into
         * the slices (after the search's); else that share of the main
         * engine's designs (> 1: the main engine ends, the nominal study's
         * stops) */
        long every = stops[k] < 0 ? rf.search_evals + 2 : (long)(stops[k] * (double)rf.n_all) + 1;
        tmp_dir(part, sizeof part, "resume_same_part");
        snprintf(cmd, sizeof cmd, "rm -rf '%s'", part);
        ck_assert_int_eq(system(cmd), 0);
        o.out_dir = part;
        o.resume = 0;
        int runs = 0;
        for (;;) { /* stopped after stops[k] new simulations, again and again, until done */
            eeh_study_result r;
            o.stop_after = every;
            ck_assert_msg(eeh_study_optimize(&st, &o, &r, &err) == EEH_OK, "stop %ld: %s", every, err.msg);
            int done = !r.interrupted;
            eeh_study_result_destroy(&r);
            o.resume = 1;
            runs++;
            if (done) break;
            ck_assert_int_lt(runs, 20);
        }
        char *got = study_report_facts(part), *got_h = dir_text(part, "history.csv");
        printf("%s: stopped every %ld of %ld simulations, %d runs: report %s\n", name, every, total, runs,
               strcmp(want, got) || strcmp(want_h, got_h) ? "DIFFERS" : "the same");
        study_same_text("report.json", want, got);
        study_same_text("history.csv", want_h, got_h);
        free(got), free(got_h);
    }
    free(want), free(want_h);
    eeh_study_result_destroy(&rf);
}

START_TEST(resumed_report_equals_uninterrupted)
{
    static const double stops[] = {0.4, -1}; /* in the search (3 runs); in the slices */
    resumed_equals_uninterrupted("resume_same.ini", text, stops, sizeof stops / sizeof *stops);
}
END_TEST

START_TEST(resumed_robust_report_equals_uninterrupted)
{
    static const char *robust = "[run]\nkind = analytic\n"
                                "[variable analytic.x]\nlower = -2\nupper = 12\n"
                                "[objective]\nminimize = analytic_q\naggregate = mean\n"
                                "[scenarios]\nvary = analytic.s: 0 1 3 6 10\nnominal = yes\n"
                                "[study]\nalgorithm = GN_CRS2_LM\nlocal = LN_SBPLX\nmaxeval = 60\nlocal_maxeval = 40\n"
                                "starts = 2\nthreads = 2\nseed = 5\nslice_points = 5\n";
    static const double stops[] = {0.5, -1, 1.08}; /* in the search, the slices, the nominal study */
    resumed_equals_uninterrupted("resume_same_robust.ini", robust, stops, sizeof stops / sizeof *stops);
}
END_TEST

int main(void)
{
    Suite *s = suite_create("study_resume");
    TCase *tc = tcase_create("core");
    tcase_set_timeout(tc, 300); /* the resumed-report tests run each study 2-4 times, reports and plots each time */
    tcase_add_test(tc, resume_replays_without_repeating);
    tcase_add_test(tc, failures_are_counted_and_survived);
    tcase_add_test(tc, stop_flag_before_anything_writes_no_report);
    tcase_add_test(tc, stop_mid_batch_counts_what_ran);
    tcase_add_test(tc, stop_with_jobs_finished_out_of_order);
    tcase_add_test(tc, resumed_report_equals_uninterrupted);
    tcase_add_test(tc, resumed_robust_report_equals_uninterrupted);
    suite_add_tcase(s, tc);
    SRunner *sr = srunner_create(s);
    srunner_run_all(sr, CK_NORMAL);
    int failed = srunner_ntests_failed(sr);
    srunner_free(sr);
    return failed ? 1 : 0;
}
