/* test_backend.c: the evaluation backend (src/study/core/backend.h): jobs run by
 * the serial backend and by thread pools of 2 and 4 give the same results
 * bit for bit, placed by job index; every result is what eeh_evaluate gives
 * for the same parameters; the done callback sees each job once and can
 * cancel the rest. */
#include <pthread.h>

#include "study/core/backend.h"
#include "study_test.h"

/* Two variables of the analytic objective, three scenarios moving s. */
static const char *problem = "[run]\nkind = analytic\n"
                             "[variable analytic.x]\nlower = -3\nupper = 3\n"
                             "[variable analytic.y]\nlower = -3\nupper = 3\n"
                             "[objective]\nminimize = analytic_q\naggregate = mean\n"
                             "[scenario a]\nset = analytic.s=-1\n"
                             "[scenario b]\nset = analytic.s=0.5\n"
                             "[scenario c]\nset = analytic.s=2\n";

enum { NJ = 40 };

static void make_jobs(const eeh_study *st, study_job *jobs, size_t n)
{
    memset(jobs, 0, n * sizeof *jobs);
    for (size_t i = 0; i < n; i++) {
        jobs[i].kind = i % 4 == 3 ? STUDY_JOB_DESIGN : STUDY_JOB_SCENARIO;
        jobs[i].index = jobs[i].kind == STUDY_JOB_SCENARIO ? (int)(i % 3) : 0;
        jobs[i].n_var = (int)st->n_var;
        jobs[i].x[0] = -3 + 6.0 * (double)i / (double)(n - 1);
        jobs[i].x[1] = 0.25 * (double)(i % 5) - 0.5;
    }
}

typedef struct seen {
    pthread_mutex_t mu;
    int calls[NJ];
    int in_call; /* > 1 would mean two calls at once */
    int overlap;
    int cancel_after; /* > 0: cancel once this many have arrived */
    int n;
} seen;

static int on_done(void *user, size_t i, const study_result *res)
{
    seen *s = user;
    ck_assert_int_eq(res->ran, 1);
    if (__atomic_add_fetch(&s->in_call, 1, __ATOMIC_SEQ_CST) > 1) s->overlap = 1;
    s->calls[i]++;
    s->n++;
    int cancel = s->cancel_after > 0 && s->n >= s->cancel_after;
    __atomic_sub_fetch(&s->in_call, 1, __ATOMIC_SEQ_CST);
    return cancel;
}

static void run_with(const study_runner *r, int threads, const study_job *jobs, study_result *res, seen *s)
{
    study_backend *b = NULL;
    eeh_error err = {0};
    ck_assert_msg(study_backend_threads(&b, r, threads, &err) == EEH_OK, "%s", err.msg);
    ck_assert_int_eq(study_backend_workers(b), threads);
    ck_assert_str_eq(b->ops->name, threads > 1 ? "threads" : "serial");
    memset(s, 0, sizeof *s);
    ck_assert_int_eq(study_backend_run(b, jobs, NJ, res, on_done, s, &err), EEH_OK);
    /* a second batch on the same pool (threads live as long as the backend) */
    study_result again[3];
    ck_assert_int_eq(study_backend_run(b, jobs, 3, again, NULL, NULL, &err), EEH_OK);
    for (int i = 0; i < 3; i++) ck_assert(again[i].summary.analytic_q == res[i].summary.analytic_q);
    study_backend_destroy(b);
}

START_TEST(same_results_any_worker_count)
{
    eeh_study st;
    load_text(&st, "backend.ini", problem);
    study_runner *r = NULL;
    eeh_error err = {0};
    ck_assert_msg(study_runner_create(&r, &st, NULL, NULL, NULL, NULL, &err) == EEH_OK, "%s", err.msg);
    study_job jobs[NJ];
    make_jobs(&st, jobs, NJ);
    static study_result res[3][NJ];
    seen s;
    const int threads[3] = {1, 2, 4};
    for (int t = 0; t < 3; t++) {
        run_with(r, threads[t], jobs, res[t], &s);
        ck_assert_int_eq(s.n, NJ);
        ck_assert_int_eq(s.overlap, 0);
        for (int i = 0; i < NJ; i++) ck_assert_int_eq(s.calls[i], 1);
    }
    for (int i = 0; i < NJ; i++) {
        for (int t = 0; t < 3; t++) {
            ck_assert_int_eq(res[t][i].status, EEH_OK);
            ck_assert_int_eq(res[t][i].ran, 1);
            ck_assert_int_eq(res[t][i].runs, 1);
            res[t][i].wall_time = 0, res[t][i].summary.wall_time = 0; /* timings */
        }
        ck_assert_msg(!memcmp(&res[0][i], &res[1][i], sizeof res[0][i]), "job %d: serial vs 2 threads", i);
        ck_assert_msg(!memcmp(&res[0][i], &res[2][i], sizeof res[0][i]), "job %d: serial vs 4 threads", i);
        /* the independent path: eeh_evaluate on the parameters the job
         * describes, base + x (+ the scenario's s) */
        eeh_params p = st.base;
        p.analytic_x = jobs[i].x[0], p.analytic_y = jobs[i].x[1];
        if (jobs[i].kind == STUDY_JOB_SCENARIO) p.analytic_s = (double[]){-1, 0.5, 2}[jobs[i].index];
        eeh_summary ref;
        ck_assert_int_eq(eeh_evaluate(NULL, &p, NULL, &ref, &err), EEH_OK);
        ck_assert(res[0][i].summary.analytic_q == ref.analytic_q);
        ck_assert(res[0][i].summary.analytic_f == ref.analytic_f);
        /* analytic_q = (x - s)^2 (params.h) */
        double q = (p.analytic_x - p.analytic_s) * (p.analytic_x - p.analytic_s);
        ck_assert_double_eq_tol(res[0][i].summary.analytic_q, q, 1e-12 * (1 + q));
    }
    study_runner_destroy(r);
}
END_TEST

START_TEST(cancel_leaves_jobs_unrun)
{
    eeh_study st;
    load_text(&st, "backend_cancel.ini", problem);
    study_runner *r = NULL;
    eeh_error err = {0};
    ck_assert_int_eq(study_runner_create(&r, &st, NULL, NULL, NULL, NULL, &err), EEH_OK);
    study_job jobs[NJ];
    make_jobs(&st, jobs, NJ);
    static study_result res[NJ];
    for (int threads = 1; threads <= 4; threads *= 2) {
        study_backend *b = NULL;
        ck_assert_int_eq(study_backend_threads(&b, r, threads, &err), EEH_OK);
        seen s;
        memset(&s, 0, sizeof s);
        s.cancel_after = 5;
        ck_assert_int_eq(study_backend_run(b, jobs, NJ, res, on_done, &s, &err), EEH_OK);
        int ran = 0;
        for (int i = 0; i < NJ; i++) ran += res[i].ran;
        /* the 5th result cancels; at most the other workers' jobs then in flight finish */
        ck_assert_int_ge(ran, 5);
        ck_assert_int_le(ran, 5 + threads - 1);
        ck_assert_int_eq(s.n, ran);
        study_backend_destroy(b);
    }
    study_runner_destroy(r);
}
END_TEST

/* A replacement evaluator that reports the parameters it was given. */
static eeh_status echo_eval(void *user, const eeh_params *p, eeh_summary *s, eeh_error *err)
{
    (void)user;
    eeh_summary_clear(s);
    if (p->analytic_x > 2.5) return eeh_fail(err, EEH_E_SOLVER, "x = %g too large", p->analytic_x);
    s->analytic_f = p->coupling;
    s->analytic_q = p->analytic_x + 10 * p->analytic_s;
    return EEH_OK;
}

START_TEST(job_fields)
{
    eeh_study st;
    load_text(&st, "backend_fields.ini", problem);
    st.base.coupling = EEH_COUPLING_ONE_WAY; /* the problem's (the runner reads st when it runs) */
    study_runner *r = NULL;
    eeh_error err = {0};
    ck_assert_int_eq(study_runner_create(&r, &st, NULL, echo_eval, NULL, NULL, &err), EEH_OK);
    study_job j = {STUDY_JOB_SCENARIO, 2, STUDY_JOB_TWO_WAY, 2, {1.5, 0}};
    study_result res;
    study_runner_run(r, NULL, &j, &res);
    ck_assert_int_eq(res.status, EEH_OK);
    ck_assert(res.summary.analytic_f == EEH_COUPLING_TWO_WAY);
    ck_assert(res.summary.analytic_q == 1.5 + 10 * 2); /* scenario c: s = 2 */
    /* without the flag: the problem's coupling */
    j.flags = 0;
    study_runner_run(r, NULL, &j, &res);
    ck_assert(res.summary.analytic_f == EEH_COUPLING_ONE_WAY);
    /* a failing evaluation: status and text, every figure NAN */
    j.x[0] = 2.75;
    study_runner_run(r, NULL, &j, &res);
    ck_assert_int_eq(res.ran, 1);
    ck_assert_int_eq(res.status, EEH_E_SOLVER);
    ck_assert_str_eq(res.msg, "x = 2.75 too large");
    ck_assert(isnan(res.summary.analytic_q) && isnan(res.value));
    /* jobs the problem has not: one-line errors, not a crash */
    study_job bad = {STUDY_JOB_SCENARIO, 3, 0, 2, {0, 0}};
    study_runner_run(r, NULL, &bad, &res);
    ck_assert_int_eq(res.status, EEH_E_INPUT);
    bad.kind = STUDY_JOB_TARGET, bad.index = 0;
    study_runner_run(r, NULL, &bad, &res);
    ck_assert_int_eq(res.status, EEH_E_INPUT);
    bad.kind = STUDY_JOB_DESIGN, bad.n_var = 1;
    study_runner_run(r, NULL, &bad, &res);
    ck_assert_int_eq(res.status, EEH_E_INPUT);
    study_runner_destroy(r);
}
END_TEST


/* A backend of two workers with a companion store each, job i on worker
 * i % 2, one after the other: what MPI ranks do (each rank its own store). */
typedef struct two_stores {
    study_backend base;
    study_runner *r[2];
    eeh_evaluator *ev[2];
} two_stores;

static eeh_status two_run(study_backend *b, const study_job *jobs, size_t n, study_result *res, study_done_fn done,
                          void *user, eeh_error *err)
{
    (void)err;
    two_stores *t = (two_stores *)b;
    for (size_t i = 0; i < n; i++) res[i].ran = 0;
    for (size_t i = 0; i < n; i++) {
        study_runner_run(t->r[i % 2], t->ev[i % 2], &jobs[i], &res[i]);
        if (done && done(user, i, &res[i])) break;
    }
    return EEH_OK;
}

static int two_workers(const study_backend *b)
{
    (void)b;
    return 2;
}

static void two_destroy(study_backend *b)
{
    two_stores *t = (two_stores *)b;
    for (int k = 0; k < 2; k++) eeh_evaluator_destroy(t->ev[k]), study_runner_destroy(t->r[k]);
}

static const study_backend_ops two_ops = {"mpi", two_run, two_workers, two_destroy};

START_TEST(companion_runs_counted_where_they_ran)
{
    /* A two-way scan of 4 lever ratios: the no-EEH and PAF-reference runs
     * do not depend on the lever, so one shared store (the thread pool)
     * computes 2 of them for the whole study; two workers with a store each
     * (MPI ranks) compute 2 each: 4, counted from the jobs' results (rank 0
     * keeps no store; the count was 0 there). The report says where the
     * evaluations ran; the journals are the same. */
    const char *text = "[eeh]\nmount = lever\ncoupling = two_way\n[irregularity]\nkind = none\n"
                       "[solver]\nduration = 0.02\n"
                       "[variable lever.ratio]\nlower = 2\nupper = 8\n"
                       "[objective]\nmaximize = paf\n[scan]\npoints = 4\n[study]\nthreads = 2\n";
    eeh_study st;
    load_text(&st, "companions.ini", text);
    char d1[512], d2[512];
    tmp_dir(d1, sizeof d1, "companions_threads");
    tmp_dir(d2, sizeof d2, "companions_stores");
    eeh_error err = {0};
    eeh_study_options o = {0};
    o.quiet = 1;
    o.out_dir = d1;
    eeh_study_result r1, r2;
    ck_assert_msg(eeh_study_scan(&st, &o, &r1, &err) == EEH_OK, "%s", err.msg);
    ck_assert_int_eq(r1.counts.simulated, 4);
    ck_assert_int_eq(r1.counts.companion_runs, 2);
    ck_assert_str_eq(r1.counts.backend, "threads");
    ck_assert_int_eq(r1.counts.workers, 2);
    ck_assert(r1.counts.job_time > 0);

    two_stores t;
    memset(&t, 0, sizeof t);
    t.base.ops = &two_ops;
    for (int k = 0; k < 2; k++) {
        ck_assert_int_eq(study_runner_create(&t.r[k], &st, NULL, NULL, NULL, NULL, &err), EEH_OK);
        ck_assert_int_eq(study_runner_evaluator(t.r[k], &t.ev[k], &err), EEH_OK);
    }
    o.out_dir = d2;
    o.backend = &t.base;
    ck_assert_msg(eeh_study_scan(&st, &o, &r2, &err) == EEH_OK, "%s", err.msg);
    ck_assert_int_eq(r2.counts.simulated, 4);
    ck_assert_int_eq(r2.counts.companion_runs, 4);
    ck_assert_str_eq(r2.counts.backend, "mpi");
    for (int k = 0; k < 2; k++) ck_assert_int_eq(eeh_evaluator_companion_runs(t.ev[k]), 2);
    study_backend_destroy(&t.base);

    json_t *j1 = load_json(d1, "scan.json"), *j2 = load_json(d2, "scan.json");
    ck_assert_int_eq(json_integer_value(json_object_get(json_object_get(j1, "evaluations"), "companion_runs")), 2);
    ck_assert_int_eq(json_integer_value(json_object_get(json_object_get(j2, "evaluations"), "companion_runs")), 4);
    json_t *b1 = json_object_get(j1, "backend"), *b2 = json_object_get(j2, "backend");
    ck_assert_str_eq(json_string_value(json_object_get(b1, "name")), "threads");
    ck_assert_int_eq(json_integer_value(json_object_get(b1, "workers")), 2);
    ck_assert_str_eq(json_string_value(json_object_get(b2, "name")), "mpi");
    double busy = json_number_value(json_object_get(b1, "busy"));
    ck_assert_msg(busy > 0 && busy <= 1.0 + 1e-9, "busy %g", busy); /* job_time / (wall x workers) */
    json_decref(j1), json_decref(j2);
    char p1[600], p2[600], cmd[1400];
    snprintf(p1, sizeof p1, "%s/scan.md", d1);
    snprintf(p2, sizeof p2, "%s/journal-scan.tsv", d1);
    FILE *f = fopen(p1, "r");
    ck_assert_ptr_nonnull(f);
    char md[16384];
    md[fread(md, 1, sizeof md - 1, f)] = '\0';
    fclose(f);
    ck_assert_msg(strstr(md, "| evaluated on | 2 threads, busy "), "%s", md);
    snprintf(cmd, sizeof cmd, "cmp -s '%s' '%s/journal-scan.tsv'", p2, d2);
    ck_assert_int_eq(system(cmd), 0);
    eeh_study_result_destroy(&r1);
    eeh_study_result_destroy(&r2);
}
END_TEST

int main(void)
{
    Suite *s = suite_create("backend");
    TCase *tc = tcase_create("core");
    tcase_set_timeout(tc, 300);
    tcase_add_test(tc, same_results_any_worker_count);
    tcase_add_test(tc, cancel_leaves_jobs_unrun);
    tcase_add_test(tc, companion_runs_counted_where_they_ran);
    tcase_add_test(tc, job_fields);
    suite_add_tcase(s, tc);
    SRunner *sr = srunner_create(s);
    srunner_run_all(sr, CK_NORMAL);
    int nf = srunner_ntests_failed(sr);
    srunner_free(sr);
    return nf ? 1 : 0;
}
