/* mpi_backend.c (built and registered only with -DEEH_MPI=ON; run as
 * `mpirun -np 3 mpi_backend SOURCE_DIR TMP`): the MPI backend
 * (src/study/core/backend_mpi.h) against the serial backend of the same runner.
 *   - mixed design and scenario jobs of the analytic problem, with rank 0
 *     running jobs too and handing out only: every result the same bytes as
 *     the serial backend's (wall times aside), placed by job index, the done
 *     callback once per job and never two at once;
 *   - a done callback that cancels after 5 results: at least 5 and at most
 *     5 + workers jobs ran (those in flight finish: one per worker, plus the
 *     queued job the answering rank has started already), the others keep
 *     ran = 0, and the next batch on the same backend is right (no stale
 *     answer, the skipped jobs' answers dropped);
 *   - a job that fails on a worker: its status and message as on rank 0;
 *   - calibration target jobs (an inner argmin search), and design jobs of
 *     the real model in both couplings (the two-way flag): bit-identical.
 * Not a Check test: Check forks every test, MPI processes must not fork.
 * Exit 0 = pass; every failure says which job and what differed. */
#include <math.h>
#include <mpi.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "study/core/backend.h"
#include "study/core/backend_mpi.h"
#include "study/study.h"

static int failures;
#define CHECK(cond, ...)                                                                                              \
    do {                                                                                                              \
        if (!(cond)) {                                                                                                \
            fprintf(stderr, "FAIL %s:%d: ", __FILE__, __LINE__);                                                      \
            fprintf(stderr, __VA_ARGS__);                                                                             \
            fputc('\n', stderr);                                                                                      \
            failures++;                                                                                               \
        }                                                                                                             \
    } while (0)

static const char *analytic = "[run]\nkind = analytic\n"
                              "[variable analytic.x]\nlower = -3\nupper = 3\n"
                              "[variable analytic.y]\nlower = -3\nupper = 3\n"
                              "[objective]\nminimize = analytic_q\naggregate = mean\n"
                              "[scenario a]\nset = analytic.s=-1\n"
                              "[scenario b]\nset = analytic.s=0.5\n"
                              "[scenario c]\nset = analytic.s=2\n";

/* analytic_q = (x - s)^2: a value at a setting, and the argmin over s (= x) */
static const char *calibration = "[run]\nkind = analytic\n"
                                 "[variable analytic.x]\nlower = -3\nupper = 3\n"
                                 "[target at_s1]\nset = analytic.s=1\nfigure = analytic_q\nvalue = 0.25\n"
                                 "[target where]\nargmin = analytic.s\nlower = -2\nupper = 2\nfigure = analytic_q\n"
                                 "value = 0.5\n";

/* the default problem's lever.EI, a short run */
static const char *model = "[eeh]\ncoupling = one_way\n[lever]\nratio = 10\n[harvester]\nCl = 100\n"
                           "[variable lever.EI]\nlower = 1.2e4\nupper = 1.31e4\n[objective]\nmaximize = paf\n";

enum { NJ = 40 };

typedef struct seen {
    int calls[NJ];
    int in_call, overlap, n, cancel_after;
} seen;

static int on_done(void *user, size_t i, const study_result *res)
{
    seen *s = user;
    if (__atomic_add_fetch(&s->in_call, 1, __ATOMIC_SEQ_CST) > 1) s->overlap = 1;
    CHECK(res->ran == 1, "done called for job %zu that did not run", i);
    if (i < NJ) s->calls[i]++;
    s->n++;
    int cancel = s->cancel_after > 0 && s->n >= s->cancel_after;
    __atomic_sub_fetch(&s->in_call, 1, __ATOMIC_SEQ_CST);
    return cancel;
}

/* The bytes of eeh_summary between the int n_cars and the next double: the
 * compiler's padding, never written by anyone, so not part of the result. */
static void clear_padding(eeh_summary *s)
{
    size_t from = offsetof(eeh_summary, n_cars) + sizeof s->n_cars, to = offsetof(eeh_summary, car_force_max_at_eeh);
    memset((char *)s + from, 0, to - from);
}

/* The same result, apart from the wall times, the companion runs (per
 * worker: the first job on each computes them) and padding bytes. */
static int same(study_result a, study_result b)
{
    a.wall_time = b.wall_time = 0;
    a.companion_runs = b.companion_runs = 0;
    a.summary.wall_time = b.summary.wall_time = 0;
    clear_padding(&a.summary);
    clear_padding(&b.summary);
    return !memcmp(&a, &b, sizeof a);
}

static void write_file(const char *path, const char *text)
{
    FILE *f = fopen(path, "w");
    if (!f || fputs(text, f) < 0 || fclose(f)) {
        fprintf(stderr, "cannot write %s\n", path);
        MPI_Abort(MPI_COMM_WORLD, 1);
    }
}

/* Every rank loads the problem (rank 0 wrote it) and builds its runner;
 * the workers serve until rank 0 stops them and return NULL. */
static study_runner *setup(const char *tmp, const char *name, const char *text, eeh_study *st,
                           eeh_calibration **cal, int rank)
{
    char path[1024];
    snprintf(path, sizeof path, "%s/%s", tmp, name);
    if (rank == 0) write_file(path, text);
    MPI_Barrier(MPI_COMM_WORLD);
    eeh_error err = {0};
    eeh_status s = cal ? eeh_calibration_create(cal, path, &err) : eeh_study_load(st, path, &err);
    study_runner *r = NULL;
    /* a calibration's targets are its kind's jobs (src/study/study.c) */
    study_kind_jobs kj = {cal ? eeh_study_kind_find("calibrate")->jobs : NULL, cal ? *cal : NULL};
    if (!s) s = study_runner_create(&r, cal ? NULL : st, &kj, NULL, NULL, NULL, &err);
    if (s) {
        fprintf(stderr, "rank %d: %s: %s\n", rank, name, err.msg);
        MPI_Abort(MPI_COMM_WORLD, 1);
    }
    if (rank > 0) {
        if (study_mpi_serve(r, MPI_COMM_WORLD)) {
            fprintf(stderr, "rank %d: serve failed\n", rank);
            MPI_Abort(MPI_COMM_WORLD, 1);
        }
        study_runner_destroy(r);
        return NULL;
    }
    return r;
}

static study_backend *mpi_backend(const study_runner *r, int local)
{
    study_backend *b = NULL;
    eeh_error err = {0};
    if (study_backend_mpi(&b, r, MPI_COMM_WORLD, local, &err)) {
        fprintf(stderr, "backend: %s\n", err.msg);
        MPI_Abort(MPI_COMM_WORLD, 1);
    }
    return b;
}

static void serial(const study_runner *r, const study_job *jobs, size_t n, study_result *res)
{
    study_backend *b = NULL;
    eeh_error err = {0};
    if (study_backend_serial(&b, r, &err) || study_backend_run(b, jobs, n, res, NULL, NULL, &err)) {
        fprintf(stderr, "serial: %s\n", err.msg);
        MPI_Abort(MPI_COMM_WORLD, 1);
    }
    study_backend_destroy(b);
}

static void analytic_jobs(const char *tmp, int rank, int size)
{
    eeh_study *st = malloc(sizeof *st);
    study_runner *r = setup(tmp, "analytic.ini", analytic, st, NULL, rank);
    if (!r) {
        free(st);
        return;
    }
    static study_job jobs[NJ];
    static study_result ref[NJ], res[NJ];
    for (size_t i = 0; i < NJ; i++) {
        jobs[i].kind = i % 4 == 3 ? STUDY_JOB_DESIGN : STUDY_JOB_SCENARIO;
        jobs[i].index = jobs[i].kind == STUDY_JOB_SCENARIO ? (int)(i % 3) : 0;
        jobs[i].n_var = 2;
        jobs[i].x[0] = -3 + 6.0 * (double)i / (NJ - 1);
        jobs[i].x[1] = 0.25 * (double)(i % 5) - 0.5;
    }
    jobs[7].n_var = 1; /* refused by the runner: an error result, wherever it runs */
    serial(r, jobs, NJ, ref);
    CHECK(ref[7].status == EEH_E_INPUT && ref[7].msg[0], "job 7 should fail: %d '%s'", ref[7].status, ref[7].msg);
    eeh_error err = {0};
    for (int local = 1; local >= 0; local--) {
        study_backend *b = mpi_backend(r, local);
        CHECK(!strcmp(b->ops->name, "mpi"), "backend name %s", b->ops->name);
        CHECK(study_backend_workers(b) == size - 1 + local, "workers %d with %d ranks, local %d",
              study_backend_workers(b), size, local);
        seen s;
        memset(&s, 0, sizeof s);
        memset(res, 0xff, sizeof res);
        CHECK(study_backend_run(b, jobs, NJ, res, on_done, &s, &err) == EEH_OK, "run: %s", err.msg);
        CHECK(s.n == NJ && !s.overlap, "done: %d calls (want %d), overlap %d", s.n, NJ, s.overlap);
        for (int i = 0; i < NJ; i++) {
            CHECK(s.calls[i] == 1, "local %d: job %d: done called %d times", local, i, s.calls[i]);
            CHECK(same(res[i], ref[i]), "local %d: job %d differs from the serial backend (status %d '%s' q %.17g vs %d '%s' q %.17g)",
                  local, i, res[i].status, res[i].msg, res[i].summary.analytic_q, ref[i].status, ref[i].msg,
                  ref[i].summary.analytic_q);
        }
        /* cancel after 5 results */
        memset(&s, 0, sizeof s);
        s.cancel_after = 5;
        CHECK(study_backend_run(b, jobs, NJ, res, on_done, &s, &err) == EEH_OK, "run: %s", err.msg);
        int ran = 0;
        for (int i = 0; i < NJ; i++) {
            ran += res[i].ran;
            if (res[i].ran) CHECK(same(res[i], ref[i]), "cancelled batch: job %d differs", i);
        }
        /* the others in flight finish: one per worker, and the rank whose
         * answer cancelled has started its queued next job already */
        int w = study_backend_workers(b);
        CHECK(ran >= 5 && ran <= 5 + w, "local %d: %d jobs ran after a cancel at 5 (%d workers)", local, ran, w);
        CHECK(s.n == ran, "done calls %d, jobs run %d", s.n, ran);
        /* the next batch: the right answers, none left over from the cancelled one */
        CHECK(study_backend_run(b, jobs + 10, 6, res, NULL, NULL, &err) == EEH_OK, "run: %s", err.msg);
        for (int i = 0; i < 6; i++) CHECK(same(res[i], ref[10 + i]), "batch after the cancel: job %d differs", 10 + i);
        study_backend_destroy(b);
    }
    study_runner_destroy(r);
    study_mpi_stop_workers(MPI_COMM_WORLD);
    free(st);
    printf("mpi_backend: %d analytic design/scenario jobs on %d ranks = serial backend; cancel; error text\n", NJ,
           size);
}

static void target_jobs(const char *tmp, int rank, int size)
{
    eeh_calibration *cal = NULL;
    study_runner *r = setup(tmp, "calibration.ini", calibration, NULL, &cal, rank);
    if (!r) {
        eeh_calibration_destroy(cal);
        return;
    }
    enum { N = 12 };
    study_job jobs[N];
    study_result ref[N], res[N];
    memset(jobs, 0, sizeof jobs);
    for (int i = 0; i < N; i++) {
        jobs[i].kind = STUDY_JOB_TARGET;
        jobs[i].index = i % 2;
        jobs[i].n_var = 1;
        jobs[i].x[0] = -1.5 + 0.25 * i;
    }
    serial(r, jobs, N, ref);
    study_backend *b = mpi_backend(r, 1);
    eeh_error err = {0};
    CHECK(study_backend_run(b, jobs, N, res, NULL, NULL, &err) == EEH_OK, "run: %s", err.msg);
    for (int i = 0; i < N; i++) {
        CHECK(ref[i].status == EEH_OK && isfinite(ref[i].value) && ref[i].runs >= 1, "target job %d: %d '%s'", i,
              ref[i].status, ref[i].msg);
        CHECK(same(res[i], ref[i]), "target job %d: %.17g (%ld runs) vs serial %.17g (%ld runs)", i, res[i].value,
              res[i].runs, ref[i].value, ref[i].runs);
    }
    /* closed forms: (x - 1)^2 at s = 1; argmin over s of (x - s)^2 = x (to the search's xtol) */
    CHECK(fabs(ref[0].value - 2.5 * 2.5) < 1e-12, "at_s1 at x = -1.5: %.17g, want 6.25", ref[0].value);
    CHECK(fabs(ref[1].value - (-1.25)) < 1e-3, "argmin at x = -1.25: %.17g", ref[1].value);
    study_backend_destroy(b);
    study_runner_destroy(r);
    study_mpi_stop_workers(MPI_COMM_WORLD);
    eeh_calibration_destroy(cal);
    printf("mpi_backend: %d calibration target jobs on %d ranks = serial backend\n", N, size);
}

static void model_jobs(const char *tmp, int rank, int size)
{
    eeh_study *st = malloc(sizeof *st);
    study_runner *r = setup(tmp, "model.ini", model, st, NULL, rank);
    if (!r) {
        free(st);
        return;
    }
    enum { N = 6 };
    study_job jobs[N];
    study_result ref[N], res[N];
    memset(jobs, 0, sizeof jobs);
    for (int i = 0; i < N; i++) {
        jobs[i].kind = STUDY_JOB_DESIGN;
        jobs[i].flags = i % 2 ? STUDY_JOB_TWO_WAY : 0;
        jobs[i].n_var = 1;
        jobs[i].x[0] = 1.2e4 + 400.0 * (i / 2); /* pairs: one-way, two-way at one design */
    }
    serial(r, jobs, N, ref);
    study_backend *b = mpi_backend(r, 1);
    eeh_error err = {0};
    CHECK(study_backend_run(b, jobs, N, res, NULL, NULL, &err) == EEH_OK, "run: %s", err.msg);
    for (int i = 0; i < N; i++) {
        CHECK(ref[i].status == EEH_OK && isfinite(ref[i].summary.paf), "model job %d: %d '%s'", i, ref[i].status,
              ref[i].msg);
        CHECK(same(res[i], ref[i]), "model job %d (%s): paf %.17g vs serial %.17g", i, i % 2 ? "two-way" : "one-way",
              res[i].summary.paf, ref[i].summary.paf);
    }
    /* the flag reaches the worker: one design, one-way and two-way, two PAFs */
    for (int i = 0; i + 1 < N; i += 2)
        CHECK(res[i + 1].summary.paf != res[i].summary.paf, "job %d: the two-way flag made no difference", i + 1);
    study_backend_destroy(b);
    study_runner_destroy(r);
    study_mpi_stop_workers(MPI_COMM_WORLD);
    free(st);
    printf("mpi_backend: %d model design jobs (one-way and two-way) on %d ranks = serial backend\n", N, size);
}

int main(int argc, char **argv)
{
    int provided, rank, size;
    MPI_Init_thread(&argc, &argv, MPI_THREAD_MULTIPLE, &provided);
    MPI_Comm_rank(MPI_COMM_WORLD, &rank);
    MPI_Comm_size(MPI_COMM_WORLD, &size);
    if (argc < 2 || size < 2 || provided < MPI_THREAD_SERIALIZED) {
        if (rank == 0) fprintf(stderr, "usage: mpirun -np N (N >= 2) mpi_backend TMP\n");
        MPI_Finalize();
        return 2;
    }
    const char *tmp = argv[1];
    if (rank == 0) mkdir(tmp, 0777);
    eeh_error err = {0};
    CHECK(study_mpi_begin(MPI_COMM_WORLD, -1, &err) == EEH_OK, "ranks: %s", err.msg);
    analytic_jobs(tmp, rank, size);
    target_jobs(tmp, rank, size);
    model_jobs(tmp, rank, size);
    int all = 0;
    MPI_Reduce(&failures, &all, 1, MPI_INT, MPI_SUM, 0, MPI_COMM_WORLD);
    study_mpi_end(MPI_COMM_WORLD);
    MPI_Finalize();
    if (rank == 0) printf("mpi_backend: %s\n", all ? "FAILED" : "passed");
    return rank == 0 && all ? 1 : 0;
}
