/* study/core/backend.h: where a study's evaluations run (not public).
 *
 * A study (the calling thread; under MPI rank 0) owns the cache, the
 * journal, the counters and the reports. It hands the evaluations it needs
 * to a BACKEND as a batch of JOBS and gets every job's RESULT back placed
 * by the job's index in the batch, so the numbers, the journal and the
 * optimum do not depend on which worker ran which job nor in which order
 * the jobs finished. Implementations:
 *   serial   the calling thread runs every job in index order (backend.c);
 *   threads  one pool of worker threads per study command, each with its own
 *            evaluator on one companion store (backend.c);
 *   mpi      worker ranks (-DEEH_MPI=ON, backend_mpi.c).
 *
 * A job is fully described by (kind, index, flags, x) relative to THE
 * PROBLEM: the eeh_study the command parsed (--set applied), and the
 * kind's own problem (study_kind_jobs: `eeh calibrate`'s eeh_calibration). Every process that runs jobs parses
 * the same problem with the same options and builds the same RUNNER from it
 * (study_runner_create), so a worker needs nothing else to run a job, and a
 * job gives the same result bit for bit wherever it runs (same binary).
 *
 * Jobs:
 *   STUDY_JOB_DESIGN    the base problem at x, no scenario (a study without
 *                       [scenario] sections, the nominal comparisons): one
 *                       eeh_evaluate; summary.
 *   STUDY_JOB_SCENARIO  scenario `index` (0..n_scen) at x: base, then x,
 *                       then the scenario's overrides; summary. A design of a
 *                       study with scenarios is n_scen such jobs, reduced by
 *                       the study in scenario order (study_scen_reduce).
 *   STUDY_JOB_TARGET    job `index` of the study kind's own (study_job_ops;
 *                       calibrate: target `index` at x: base, then x, then
 *                       the target's overrides, then its evaluation, an inner
 *                       1-D search for argmax/max/...); value, runs. A
 *                       calibration design is n_targets such jobs.
 *   STUDY_JOB_COMPANION a companion run of the design (index -1) or of
 *                       scenario `index` at x (flag STUDY_JOB_REFERENCE: the
 *                       PAF reference, STUDY_JOB_DRIVE: the no-EEH run with
 *                       its trace, else the no-EEH run), on the worker's
 *                       companion store; summary (the run's own). The MPI
 *                       backend's way of naming a run shared by a batch's
 *                       jobs, computed once for every rank.
 *   flag STUDY_JOB_TWO_WAY: eeh.coupling = two_way before x (the two-way
 *                       confirmations of a one-way search).
 * The [traffic] figures (energy_per_day, power_day_mean) are filled by the
 * runner for DESIGN and SCENARIO jobs.
 *
 * What every rank must do (MPI): parse the same problem, apply the same
 * --set list, build one runner from it (study_runner_create with the same
 * eeh_study and the same kind's jobs, src/study/study.h), make one
 * worker evaluator per worker (study_runner_evaluator), then run each job it
 * is given with study_runner_run and return the study_result. Rank 0 sends
 * jobs and receives results through its backend (ops->run); it writes the
 * journal, the cache and the reports; workers write nothing.
 *
 * Serialising (MPI): study_job and study_result are plain data (no
 * pointers; every rank runs the same binary), so each can be sent as
 * sizeof bytes (MPI_BYTE). eeh_summary is a fixed set of doubles and
 * fixed-size arrays (include/eeh/sim.h); if it ever gains a pointer this
 * comment and the MPI backend change together. */
#ifndef EEH_STUDY_BACKEND_H
#define EEH_STUDY_BACKEND_H

#include <stddef.h>

#include "eeh/evaluate.h"
#include "eeh/study.h"

/* ---- jobs and results ---- */

enum { STUDY_JOB_DESIGN = 0, STUDY_JOB_SCENARIO = 1, STUDY_JOB_TARGET = 2, STUDY_JOB_COMPANION = 3 };
enum { STUDY_JOB_TWO_WAY = 1, STUDY_JOB_REFERENCE = 2, STUDY_JOB_DRIVE = 4 };

typedef struct study_job {
    int kind;                     /* STUDY_JOB_* */
    int index;                    /* scenario (SCENARIO, COMPANION: -1 = none) or target (TARGET) index; 0 for DESIGN */
    int flags;                    /* STUDY_JOB_TWO_WAY, STUDY_JOB_REFERENCE, STUDY_JOB_DRIVE */
    int n_var;                    /* entries of x used (the problem's n_var) */
    double x[EEH_STUDY_MAX_VARS]; /* the design, each variable in its own unit (already rounded to its step) */
} study_job;

/* The EEH_COMPANION_* run a COMPANION job names, and the flag naming a run. */
static inline int study_job_companion(const study_job *j)
{
    return j->flags & STUDY_JOB_REFERENCE ? EEH_COMPANION_REFERENCE
           : j->flags & STUDY_JOB_DRIVE   ? EEH_COMPANION_DRIVE
                                          : EEH_COMPANION_NOEEH;
}
static inline int study_job_companion_flag(int kind)
{
    return kind == EEH_COMPANION_REFERENCE ? STUDY_JOB_REFERENCE : kind == EEH_COMPANION_DRIVE ? STUDY_JOB_DRIVE : 0;
}

typedef struct study_result {
    int ran;                      /* 1: the job was run; 0: cancelled before it started (nothing else is set) */
    eeh_status status;            /* EEH_OK, or why the evaluation failed (bad design, solver, ...) */
    char msg[EEH_ERROR_LEN];      /* status != EEH_OK: the error's one line ("" otherwise) */
    eeh_summary summary;          /* DESIGN, SCENARIO: every figure (NAN = not applicable; all NAN if failed) */
    double value;                 /* TARGET: the fitted value, in the target's unit (NAN if failed) */
    long runs;                    /* model evaluations (eeh_evaluate calls) the job made, >= 1 if it ran */
    char infeasible[200];         /* TARGET: why a run of it makes the design infeasible (contact lost under
                                     [study] invalid = infeasible, a [constraint] broken); "" = none */
    double wall_time;             /* s, the job's own wall time on its worker */
    long companion_runs;          /* companion runs (no-EEH, PAF reference) the job computed on its worker:
                                     0 when its worker's store had them (each MPI rank has its own store) */
} study_result;

/* ---- a study kind's own jobs ---- */

/* The jobs of kind STUDY_JOB_TARGET belong to a study kind (calibrate: a
 * design's targets, each with its inner search): the kind's ops say how
 * many a problem has and run one, so the runner and the backends run them
 * without knowing the kind (src/study/core/kind.h: eeh_study_kind.jobs). own is
 * the kind's problem (the eeh_calibration), kept by the caller. */
typedef struct study_job_ops {
    const eeh_study *(*study)(const void *own); /* the study its jobs evaluate (base, variables) */
    size_t (*count)(const void *own);           /* jobs of a design: indexes 0..count */
    size_t (*companions)(const void *own);      /* bound of a runner's own companion store */
    /* job `index` at the design parameters p (base + x, checked): fills
     * res->value (the job's unit; NAN on failure), res->runs and
     * res->infeasible ("" = none); EEH_OK or why it failed (err) */
    eeh_status (*run)(const void *own, size_t index, eeh_evaluator *ev, eeh_study_eval_fn eval, void *user,
                      const eeh_params *p, study_result *res, eeh_error *err);
} study_job_ops;

typedef struct study_kind_jobs {
    const study_job_ops *ops; /* NULL: the problem has no jobs of its kind's own (DESIGN, SCENARIO only) */
    const void *own;
} study_kind_jobs;

/* ---- the runner: what a worker does with a job ---- */

typedef struct study_runner study_runner;

/* The runner of a problem. kj: the kind's own jobs (their study is then
 * kj->ops->study(kj->own) and st is ignored; NULL or kj->ops NULL: none),
 * else st. eval/user: the study options' replacement of eeh_evaluate (NULL
 * = eeh_evaluate; tests). cc: the companion store the workers' evaluators
 * share (NULL: the runner makes its own). The runner keeps pointers to st,
 * kj->own and cc: they outlive it. */
eeh_status study_runner_create(study_runner **out, const eeh_study *st, const study_kind_jobs *kj,
                               eeh_study_eval_fn eval, void *user, eeh_companions *cc, eeh_error *err);
void study_runner_destroy(study_runner *r);
eeh_companions *study_runner_companions(const study_runner *r);
const eeh_study *study_runner_study(const study_runner *r);
/* One worker's evaluator on the runner's companion store (*ev = NULL with
 * an eval replacement); each worker thread / rank has its own. */
eeh_status study_runner_evaluator(const study_runner *r, eeh_evaluator **ev, eeh_error *err);
/* The parameters job evaluates (checked): the base problem, the two-way
 * flag, x and (SCENARIO, COMPANION of a scenario) the scenario's
 * overrides; a TARGET job's before the kind's own (kj->ops->run). */
eeh_status study_runner_params(const study_runner *r, const study_job *job, eeh_params *p, eeh_error *err);
/* Run one job on the worker whose evaluator is ev. Thread-safe for
 * distinct ev. Fills every field of *res (ran = 1). */
void study_runner_run(const study_runner *r, eeh_evaluator *ev, const study_job *job, study_result *res);

/* ---- the backend ---- */

typedef struct eeh_study_backend study_backend;

/* Called once for each job as its result arrives, in any order, never two
 * calls at once, in the submitting process (the thread backend: on a worker
 * thread, serialised by the pool). res is the result already placed at
 * results[i]. Return non-zero to cancel the jobs not yet started (their
 * results keep ran = 0); jobs already running finish. May be NULL. */
typedef int (*study_done_fn)(void *user, size_t i, const study_result *res);

typedef struct study_backend_ops {
    const char *name; /* "serial", "threads", "mpi" */
    /* Run jobs[0..n) and return when every one has finished or was
     * cancelled; results[i] is job i's result. One call at a time per
     * backend (the study's driver serialises its batches). Returns EEH_OK
     * unless the backend itself failed (a worker could not start, a rank
     * died): an evaluation's failure is in its result's status. */
    eeh_status (*run)(study_backend *b, const study_job *jobs, size_t n, study_result *results, study_done_fn done,
                      void *user, eeh_error *err);
    /* How many jobs run at once (batch sizes; never changes the numbers). */
    int (*workers)(const study_backend *b);
    void (*destroy)(study_backend *b);
} study_backend_ops;

/* What a backend's jobs did, summed over every result it returned
 * (study_backend_run keeps it; implementations leave it alone). */
typedef struct study_backend_tally {
    long companion_runs; /* the results' companion_runs: every such run done on any worker */
    double job_time;     /* s, the results' wall_time: the time workers spent in jobs */
} study_backend_tally;

/* Every implementation's struct begins with this (zeroed: calloc). */
struct eeh_study_backend {
    const study_backend_ops *ops;
    study_backend_tally tally;
};

static inline eeh_status study_backend_run(study_backend *b, const study_job *jobs, size_t n, study_result *results,
                                           study_done_fn done, void *user, eeh_error *err)
{
    eeh_status rs = b->ops->run(b, jobs, n, results, done, user, err);
    for (size_t i = 0; i < n; i++)
        if (results[i].ran) b->tally.companion_runs += results[i].companion_runs, b->tally.job_time += results[i].wall_time;
    return rs;
}

/* c->backend, c->workers (b's name and workers), and c->companion_runs,
 * c->job_time: what b's jobs did since `since` (a copy of b->tally taken
 * when the study began). */
void study_backend_count(const study_backend *b, const study_backend_tally *since, eeh_study_counts *c);
static inline int study_backend_workers(const study_backend *b) { return b->ops->workers(b); }
static inline void study_backend_destroy(study_backend *b)
{
    if (b) b->ops->destroy(b);
}

/* The calling thread runs each job in index order with one evaluator. */
eeh_status study_backend_serial(study_backend **out, const study_runner *r, eeh_error *err);
/* A pool of `threads` worker threads (1..64; 1 = serial), each with its own
 * evaluator on r's companion store; the threads live as long as the
 * backend. The calling thread waits in run. */
eeh_status study_backend_threads(study_backend **out, const study_runner *r, int threads, eeh_error *err);

/* The backend of a study command: o->backend if the caller gave one (MPI),
 * else a new thread pool of st->threads over a new runner of (st, kj) on
 * o->companions. *own is set when the caller must release it with
 * study_backend_release. */
typedef struct study_backend_ref {
    study_backend *b;
    study_runner *runner; /* the runner made here (NULL if o->backend) */
    int own;
} study_backend_ref;
eeh_status study_backend_acquire(study_backend_ref *ref, const eeh_study *st, const study_kind_jobs *kj,
                                 const eeh_study_options *o, eeh_error *err);
void study_backend_release(study_backend_ref *ref);

/* The MPI launcher's environment of this process, in every build: 1 if
 * started by mpirun/mpiexec (Open MPI: OMPI_COMM_WORLD_SIZE/RANK), PMI
 * (MPICH, Slurm: PMI_SIZE/RANK) or PMIx (PMIX_RANK), with *rank and *size
 * where the environment says them (else -1). The MPI build calls MPI_Init
 * only then (study_mpi_launched); the build without MPI refuses to run as
 * one of several ranks (main.c), which would race for the output. */
int study_launcher_env(int *rank, int *size);
/* The backends this build has, one line for `eeh --version`. */
void study_backends_text(char *buf, size_t n);

#endif
