/* test_kinds.c: the table of study kinds (src/study/study.c, kind.h) is the
 * one list of studies: every row complete and found by its name, every
 * caller's list is the table's (the API's message, the command line), and
 * a kind's own jobs run on the runner and both backends through the kind's
 * ops, without the backend knowing the kind (a toy kind made here; before
 * issue 21 the runner took an eeh_calibration and called calibrate.c). */
#include <pthread.h>
#include <sys/wait.h>

#include "eeh/api.h"
#include "study/study.h"
#include "study_test.h"

START_TEST(table_rows_complete)
{
    /* the command line's order (docs/study-format.md, `eeh help`) */
    static const char *const names[] = {"optimize", "scan", "pareto", "calibrate"};
    static const char *const reports[] = {"report.json", "scan.json", "pareto.json", "calibration.json"};
    size_t n = 0;
    for (const eeh_study_kind *k; (k = eeh_study_kind_at(n)); n++) {
        ck_assert_uint_lt(n, 4);
        ck_assert_str_eq(k->name, names[n]);
        ck_assert_str_eq(k->report, reports[n]);
        ck_assert_ptr_nonnull(k->sections);
        ck_assert(k->parse && k->release && k->run);
        ck_assert_ptr_eq(eeh_study_kind_find(k->name), k);
        ck_assert_int_eq(k->builtin, n == 0); /* only optimize has the built-in problem (Fig. 10b) */
    }
    ck_assert_uint_eq(n, 4);
    ck_assert_ptr_null(eeh_study_kind_find("simulate"));
    ck_assert_ptr_null(eeh_study_kind_find(NULL));
    /* a report's kind checks it: every kind (before this, scan and pareto had none) */
    for (size_t i = 0; i < n; i++) ck_assert_msg(eeh_study_kind_at(i)->check, "%s", names[i]);
    char list[128];
    eeh_study_kind_list(list, sizeof list);
    ck_assert_str_eq(list, "optimize, scan, pareto, calibrate");
    eeh_study_kind_list(list, 10); /* cut, terminated */
    ck_assert_uint_lt(strlen(list), 10);
}
END_TEST

/* The API refuses a study that is not a row, naming the rows. */
START_TEST(api_names_the_table)
{
    eeh_case *c = NULL;
    eeh_error err = {0};
    ck_assert_int_eq(eeh_case_create(&c, NULL, &err), EEH_OK);
    char *text = NULL;
    ck_assert_int_eq(eeh_case_study(c, "simulate", NULL, 0, &text, &err), EEH_E_INPUT);
    ck_assert_str_eq(err.msg, "study 'simulate': one of optimize, scan, pareto, calibrate");
    ck_assert_ptr_null(text);
    eeh_case_destroy(c);
}
END_TEST

/* Every row is an `eeh` command: `eeh KIND --help` prints its usage. */
START_TEST(every_kind_a_command)
{
    for (size_t i = 0; eeh_study_kind_at(i); i++) {
        const char *name = eeh_study_kind_at(i)->name;
        char cmd[512];
        snprintf(cmd, sizeof cmd, "'%s' %s --help | grep -q '^usage: eeh %s '", EEH_BIN, name, name);
        int rc = system(cmd);
        ck_assert_msg(WIFEXITED(rc) && WEXITSTATUS(rc) == 0, "eeh %s --help", name);
    }
}
END_TEST

/* ---- a toy kind with jobs of its own ---- */

/* Job k of a design: the analytic objective's q at x with s = k (its
 * "target"), times the job's weight; the toy's problem is its study and
 * its weights. */
typedef struct toy {
    eeh_study st;
    double w[3];
    pthread_mutex_t mu;
    int calls;
} toy;

static const eeh_study *toy_study(const void *own) { return &((const toy *)own)->st; }
static size_t toy_count(const void *own)
{
    (void)own;
    return 3;
}
static size_t toy_companions(const void *own)
{
    (void)own;
    return 4;
}
static eeh_status toy_run(const void *own, size_t k, eeh_evaluator *ev, eeh_study_eval_fn eval, void *user,
                          const eeh_params *p, study_result *res, eeh_error *err)
{
    (void)eval, (void)user;
    toy *t = (toy *)own;
    pthread_mutex_lock(&t->mu);
    t->calls++;
    pthread_mutex_unlock(&t->mu);
    eeh_params q = *p;
    q.analytic_s = (double)k;
    eeh_summary s;
    eeh_status rs = eeh_evaluate(ev, &q, NULL, &s, err);
    if (rs) return rs;
    res->value = t->w[k] * s.analytic_q;
    res->runs = 1;
    snprintf(res->infeasible, sizeof res->infeasible, "%s", k == 2 ? "toy: job 2 is never feasible" : "");
    return EEH_OK;
}
static const study_job_ops toy_ops = {toy_study, toy_count, toy_companions, toy_run};

START_TEST(kind_jobs_through_ops)
{
    static toy t;
    load_text(&t.st, "kinds_toy.ini",
              "[run]\nkind = analytic\n[variable analytic.x]\nlower = -3\nupper = 3\n[objective]\nminimize = analytic_q\n");
    t.w[0] = 1, t.w[1] = 2, t.w[2] = 0.5;
    pthread_mutex_init(&t.mu, NULL);
    study_kind_jobs kj = {&toy_ops, &t};
    eeh_error err = {0};
    study_runner *r = NULL;
    /* st NULL: the runner takes the kind's study from its ops */
    ck_assert_msg(study_runner_create(&r, NULL, &kj, NULL, NULL, NULL, &err) == EEH_OK, "%s", err.msg);
    ck_assert_ptr_eq(study_runner_study(r), &t.st);
    enum { N = 12 };
    study_job jobs[N];
    memset(jobs, 0, sizeof jobs);
    for (int i = 0; i < N; i++) {
        jobs[i].kind = STUDY_JOB_TARGET, jobs[i].index = i % 3, jobs[i].n_var = 1;
        jobs[i].x[0] = -2.5 + 0.4 * i;
    }
    for (int threads = 1; threads <= 2; threads++) {
        study_backend *b = NULL;
        ck_assert_int_eq(study_backend_threads(&b, r, threads, &err), EEH_OK);
        study_result res[N];
        t.calls = 0;
        ck_assert_int_eq(study_backend_run(b, jobs, N, res, NULL, NULL, &err), EEH_OK);
        ck_assert_int_eq(t.calls, N);
        for (int i = 0; i < N; i++) {
            ck_assert_int_eq(res[i].status, EEH_OK);
            /* analytic_q = (x - s)^2 (params.h), s = the job's index */
            double d = jobs[i].x[0] - (i % 3);
            ck_assert_double_eq_tol(res[i].value, t.w[i % 3] * d * d, 1e-12 * (1 + d * d));
            ck_assert_int_eq(res[i].runs, 1);
            ck_assert_str_eq(res[i].infeasible, i % 3 == 2 ? "toy: job 2 is never feasible" : "");
        }
        study_backend_destroy(b);
    }
    /* an index past the kind's count is refused by the runner */
    study_job bad = jobs[0];
    bad.index = 3;
    study_result res;
    study_runner_run(r, NULL, &bad, &res);
    ck_assert_int_eq(res.status, EEH_E_INPUT);
    ck_assert_msg(strstr(res.msg, "target 3: not a target of this problem"), "%s", res.msg);
    study_runner_destroy(r);
    /* without the kind's jobs the same job is refused too */
    ck_assert_int_eq(study_runner_create(&r, &t.st, NULL, NULL, NULL, NULL, &err), EEH_OK);
    study_runner_run(r, NULL, &jobs[0], &res);
    ck_assert_int_eq(res.status, EEH_E_INPUT);
    study_runner_destroy(r);
}
END_TEST

int main(void)
{
    Suite *s = suite_create("kinds");
    TCase *tc = tcase_create("core");
    tcase_set_timeout(tc, 120);
    tcase_add_test(tc, table_rows_complete);
    tcase_add_test(tc, api_names_the_table);
    tcase_add_test(tc, every_kind_a_command);
    tcase_add_test(tc, kind_jobs_through_ops);
    suite_add_tcase(s, tc);
    SRunner *sr = srunner_create(s);
    srunner_run_all(sr, CK_NORMAL);
    int nf = srunner_ntests_failed(sr);
    srunner_free(sr);
    return nf ? 1 : 0;
}
