/* bench_mpi.c (built only with -DEEH_MPI=ON): the per-evaluation overhead
 * of the MPI backend, against a one-way evaluation measured in the same run.
 *
 *   mpirun -np 2 [--oversubscribe] build-mpi/bench/bench_mpi [JOBS]
 *
 * Every rank loads the built-in default problem (paper Fig. 10b, one-way
 * coupling, lever.EI the variable) and builds its runner; rank 1 serves.
 * Rank 0 measures
 *   direct   JOBS one-way design jobs run on its own evaluator
 *            (study_runner_run): the baseline, the time of one evaluation;
 *   batch    the same jobs as one batch through the MPI backend with rank 0
 *            handing out only (local = 0), so each goes to rank 1 and back;
 *   serial   the same jobs one batch each (a serial search: every job waits
 *            for its message both ways; the worst case).
 *   thread   the same jobs handed to a second thread of rank 0 and waited
 *            for (the baseline: what any hand-over costs on this machine now).
 *   empty    jobs the runner refuses at once, one batch each: the round trip
 *            of the protocol itself, nothing computed.
 * The overhead of a job is its wall time at rank 0 (batch: the batch's wall
 * time / JOBS) minus its own wall time on the worker (study_result.wall_time),
 * so the evaluation's own speed, which varies with the machine's load,
 * cancels. Medians over the jobs (serial) and over 5 batches. */
#include <mpi.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "study/core/backend.h"
#include "study/core/backend_mpi.h"
#include "study/core/internal.h"

static int cmp(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

static double median(double *x, int n)
{
    qsort(x, (size_t)n, sizeof *x, cmp);
    return n % 2 ? x[n / 2] : 0.5 * (x[n / 2 - 1] + x[n / 2]);
}

/* The baseline of a hand-over: the same job given to another thread of
 * rank 0 (mutex + condition variable) and waited for, as a thread pool
 * does; what the machine charges for waking a waiting thread after a job,
 * whatever the backend. */
typedef struct handoff {
    pthread_mutex_t mu;
    pthread_cond_t cv;
    const study_runner *r;
    eeh_evaluator *ev;
    const study_job *job; /* non-NULL: to run */
    study_result *res;
    int quit;
} handoff;

static void *handoff_main(void *arg)
{
    handoff *h = arg;
    pthread_mutex_lock(&h->mu);
    for (;;) {
        while (!h->job && !h->quit) pthread_cond_wait(&h->cv, &h->mu);
        if (h->quit) break;
        pthread_mutex_unlock(&h->mu);
        study_runner_run(h->r, h->ev, h->job, h->res);
        pthread_mutex_lock(&h->mu);
        h->job = NULL;
        pthread_cond_broadcast(&h->cv);
    }
    pthread_mutex_unlock(&h->mu);
    return NULL;
}

static void die(const char *what, const eeh_error *err)
{
    fprintf(stderr, "bench_mpi: %s: %s\n", what, err->msg);
    MPI_Abort(MPI_COMM_WORLD, 1);
}

int main(int argc, char **argv)
{
    int provided, rank, size;
    MPI_Init_thread(&argc, &argv, MPI_THREAD_MULTIPLE, &provided);
    MPI_Comm_rank(MPI_COMM_WORLD, &rank);
    MPI_Comm_size(MPI_COMM_WORLD, &size);
    if (size != 2) {
        if (rank == 0) fprintf(stderr, "bench_mpi: run it as mpirun -np 2 bench_mpi [JOBS]\n");
        MPI_Finalize();
        return 2;
    }
    eeh_error err0 = {0};
    if (study_mpi_begin(MPI_COMM_WORLD, -1, &err0)) die("ranks", &err0);
    int n = argc > 1 ? atoi(argv[1]) : 40;
    if (n < 5) n = 5;
    if (n > 1000) n = 1000;
    eeh_error err = {0};
    eeh_study *st = malloc(sizeof *st);
    study_runner *r = NULL;
    if (!st || eeh_study_load(st, NULL, &err)) die("default problem", &err);
    if (study_runner_create(&r, st, NULL, NULL, NULL, NULL, &err)) die("runner", &err);
    if (rank > 0) {
        int rc = study_mpi_serve(r, MPI_COMM_WORLD);
        study_runner_destroy(r);
        free(st);
        study_mpi_end(MPI_COMM_WORLD);
        MPI_Finalize();
        return rc;
    }

    study_job *jobs = calloc((size_t)n, sizeof *jobs);
    study_result *res = calloc((size_t)n, sizeof *res);
    double *t = calloc((size_t)n, sizeof *t), *o = calloc((size_t)n, sizeof *o);
    if (!jobs || !res || !t || !o) return 1;
    const eeh_study_var *v = &st->var[0];
    for (int i = 0; i < n; i++) {
        jobs[i].kind = STUDY_JOB_DESIGN;
        jobs[i].n_var = 1;
        jobs[i].x[0] = v->lower + (v->upper - v->lower) * (i + 0.5) / n;
    }

    /* direct, on rank 0 (companion runs computed once first, as in a study) */
    eeh_evaluator *ev = NULL;
    if (study_runner_evaluator(r, &ev, &err)) die("evaluator", &err);
    study_runner_run(r, ev, &jobs[0], &res[0]);
    for (int i = 0; i < n; i++) {
        double t0 = study_now();
        study_runner_run(r, ev, &jobs[i], &res[i]);
        t[i] = study_now() - t0;
        if (res[i].status) {
            fprintf(stderr, "bench_mpi: job %d: %s\n", i, res[i].msg);
            return 1;
        }
    }
    double direct = median(t, n);

    /* the thread hand-over, same jobs */
    handoff h = {PTHREAD_MUTEX_INITIALIZER, PTHREAD_COND_INITIALIZER, r, ev, NULL, NULL, 0};
    pthread_t th;
    if (pthread_create(&th, NULL, handoff_main, &h)) return 1;
    for (int i = 0; i < n; i++) {
        double t0 = study_now();
        pthread_mutex_lock(&h.mu);
        h.job = &jobs[i], h.res = &res[i];
        pthread_cond_broadcast(&h.cv);
        while (h.job) pthread_cond_wait(&h.cv, &h.mu);
        pthread_mutex_unlock(&h.mu);
        o[i] = study_now() - t0 - res[i].wall_time;
    }
    pthread_mutex_lock(&h.mu);
    h.quit = 1;
    pthread_cond_broadcast(&h.cv);
    pthread_mutex_unlock(&h.mu);
    pthread_join(th, NULL);
    double thread = median(o, n);
    eeh_evaluator_destroy(ev);

    study_backend *b = NULL;
    if (study_backend_mpi(&b, r, MPI_COMM_WORLD, 0, &err)) die("backend", &err);
    /* warm rank 1's companion runs */
    if (study_backend_run(b, jobs, 1, res, NULL, NULL, &err)) die("run", &err);

    /* serial: one job per batch */
    for (int i = 0; i < n; i++) {
        double t0 = study_now();
        if (study_backend_run(b, &jobs[i], 1, &res[i], NULL, NULL, &err)) die("run", &err);
        o[i] = study_now() - t0 - res[i].wall_time;
    }
    double serial = median(o, n);

    /* batches of n */
    double ob[5], wb[5];
    for (int k = 0; k < 5; k++) {
        double t0 = study_now();
        if (study_backend_run(b, jobs, (size_t)n, res, NULL, NULL, &err)) die("run", &err);
        double wall = study_now() - t0, own = 0;
        for (int i = 0; i < n; i++) own += res[i].wall_time;
        ob[k] = (wall - own) / n;
        wb[k] = own / n;
    }
    double batch = median(ob, 5), remote = median(wb, 5);

    /* the protocol alone: jobs the runner refuses at once (no variable), the
     * whole round trip of a message and its answer */
    study_job empty = jobs[0];
    empty.n_var = 0;
    for (int i = 0; i < n; i++) {
        double t0 = study_now();
        if (study_backend_run(b, &empty, 1, &res[i], NULL, NULL, &err)) die("run", &err);
        o[i] = study_now() - t0;
    }
    double trip = median(o, n);
    study_backend_destroy(b);

    double load[3] = {0};
    FILE *la = fopen("/proc/loadavg", "r");
    if (la) {
        if (fscanf(la, "%lf %lf %lf", &load[0], &load[1], &load[2]) != 3) load[0] = load[1] = load[2] = 0;
        fclose(la);
    }
    printf("bench_mpi: %d one-way design jobs of the default problem, 2 ranks, load average %.2f %.2f %.2f\n", n,
           load[0], load[1], load[2]);
    printf("  one evaluation, direct on rank 0:        %8.3f ms (median)\n", 1e3 * direct);
    printf("  one evaluation, on rank 1 (its own time): %8.3f ms (median of batch means)\n", 1e3 * remote);
    printf("  MPI backend overhead per job, batch of %d: %8.1f us = %.2f %% of the direct evaluation\n", n,
           1e6 * batch, 100 * batch / direct);
    printf("  MPI backend overhead per job, batches of 1: %8.1f us = %.2f %% (a serial search, every message waited for)\n",
           1e6 * serial, 100 * serial / direct);
    printf("  round trip of an empty job (the protocol):  %8.1f us\n", 1e6 * trip);
    printf("  baseline: hand-over to a thread and back:   %8.1f us = %.2f %% (ratio MPI batches of 1 / thread %.2f)\n",
           1e6 * thread, 100 * thread / direct, serial / thread);
    free(jobs), free(res), free(t), free(o);
    study_runner_destroy(r);
    free(st);
    study_mpi_stop_workers(MPI_COMM_WORLD);
    study_mpi_end(MPI_COMM_WORLD);
    MPI_Finalize();
    return 0;
}
