/* backend.c: the runner of a problem's jobs, and the two in-process
 * backends (serial, threads) of study/core/backend.h.
 *
 * The thread pool is the only pool of the study layer: its threads start
 * once per study command and live until the command ends; the thread that
 * submits a batch takes jobs itself (with the pool's first evaluator) while
 * it waits, so a batch of one job runs on the calling thread without a
 * hand-over, and `threads` workers means `threads` threads busy. */
#include <math.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "study/core/backend.h"
#include "study/core/internal.h"
#include "study/core/scenario.h"
#ifdef EEH_MPI
#include <mpi.h>
#endif

static int env_int(const char *const *names)
{
    for (const char *const *v = names; *v; v++) {
        const char *s = getenv(*v);
        char *end = NULL;
        long x = s ? strtol(s, &end, 10) : -1;
        if (s && end != s && *end == '\0' && x >= 0 && x < 1L << 30) return (int)x;
    }
    return -1;
}

int study_launcher_env(int *rank, int *size)
{
    static const char *const vars[] = {"OMPI_COMM_WORLD_SIZE", "PMIX_RANK", "PMI_RANK", "PMI_SIZE", NULL};
    static const char *const ranks[] = {"OMPI_COMM_WORLD_RANK", "PMIX_RANK", "PMI_RANK", NULL};
    static const char *const sizes[] = {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "PMIX_SIZE", "SLURM_NTASKS", NULL};
    int launched = 0;
    for (const char *const *v = vars; *v; v++)
        if (getenv(*v)) launched = 1;
    if (rank) *rank = launched ? env_int(ranks) : -1;
    if (size) *size = launched ? env_int(sizes) : -1;
    return launched;
}

void study_backends_text(char *buf, size_t n)
{
#ifdef EEH_MPI
    char lib[MPI_MAX_LIBRARY_VERSION_STRING] = "";
    int len = 0;
    MPI_Get_library_version(lib, &len); /* callable before MPI_Init */
    lib[strcspn(lib, ",\n")] = '\0';
    snprintf(buf, n, "backends: serial, threads (-j N), mpi (under mpirun or srun: %s)", lib[0] ? lib : "MPI");
#else
    snprintf(buf, n, "backends: serial, threads (-j N); no MPI (a build with -DEEH_MPI=ON has it: docs/cluster.md)");
#endif
}

/* ---- the runner ---- */

struct study_runner {
    const eeh_study *st;
    study_kind_jobs kj; /* the kind's own jobs (kj.ops NULL: none) */
    eeh_study_eval_fn eval;
    void *user;
    eeh_companions *cc;
    int own_cc;
    study_scen *sc; /* the scenarios' override lists */
};

eeh_status study_runner_create(study_runner **out, const eeh_study *st, const study_kind_jobs *kj,
                               eeh_study_eval_fn eval, void *user, eeh_companions *cc, eeh_error *err)
{
    if (kj && kj->ops) st = kj->ops->study(kj->own);
    study_runner *r = calloc(1, sizeof *r);
    if (!r) return eeh_fail(err, EEH_E_NOMEM, "out of memory");
    r->st = st, r->eval = eval, r->user = user, r->cc = cc;
    if (kj && kj->ops) r->kj = *kj;
    eeh_status rs = EEH_OK;
    if (!cc) {
        /* a study: every scenario's companion runs and slack (engine.c); a
         * kind with jobs of its own: what the kind says */
        size_t bound = r->kj.ops ? r->kj.ops->companions(r->kj.own) : study_companions_bound(st);
        rs = eeh_companions_create(&r->cc, bound, err);
        r->own_cc = rs == EEH_OK;
    }
    if (rs == EEH_OK) rs = study_scen_create(&r->sc, st, eval, user, err);
    if (rs) {
        study_runner_destroy(r);
        return rs;
    }
    *out = r;
    return EEH_OK;
}

void study_runner_destroy(study_runner *r)
{
    if (!r) return;
    study_scen_destroy(r->sc);
    if (r->own_cc) eeh_companions_destroy(r->cc);
    free(r);
}

eeh_companions *study_runner_companions(const study_runner *r) { return r->cc; }
const eeh_study *study_runner_study(const study_runner *r) { return r->st; }

eeh_status study_runner_evaluator(const study_runner *r, eeh_evaluator **ev, eeh_error *err)
{
    *ev = NULL;
    if (r->eval) return EEH_OK;
    return eeh_evaluator_create_shared(ev, r->cc, err);
}

eeh_status study_runner_params(const study_runner *r, const study_job *job, eeh_params *p, eeh_error *err)
{
    const eeh_study *st = r->st;
    *p = st->base;
    if (job->n_var != (int)st->n_var)
        return eeh_fail(err, EEH_E_INPUT, "job of %d variables for a problem of %zu", job->n_var, st->n_var);
    eeh_status rs = EEH_OK;
    if (job->flags & STUDY_JOB_TWO_WAY) rs = eeh_params_set(p, "eeh.coupling", "two_way", err);
    for (size_t i = 0; i < st->n_var && rs == EEH_OK; i++) rs = eeh_params_set_number(p, st->var[i].key, job->x[i], err);
    if (rs == EEH_OK) rs = eeh_params_check(p, err);
    int scen = job->kind == STUDY_JOB_SCENARIO || (job->kind == STUDY_JOB_COMPANION && job->index >= 0);
    if (rs != EEH_OK || !scen) return rs;
    if (job->index < 0 || (size_t)job->index >= st->n_scen)
        return eeh_fail(err, EEH_E_INPUT, "scenario %d of %zu", job->index, st->n_scen);
    eeh_params q;
    rs = study_scen_params(r->sc, (size_t)job->index, p, &q, err);
    if (rs == EEH_OK) *p = q;
    return rs;
}

void study_runner_run(const study_runner *r, eeh_evaluator *ev, const study_job *job, study_result *res)
{
    double t0 = study_now();
    long c0 = eeh_evaluator_companion_runs(ev);
    memset(res, 0, sizeof *res);
    res->ran = 1;
    res->value = NAN;
    eeh_summary_clear(&res->summary);
    eeh_error err = {0};
    eeh_params p;
    eeh_status rs = study_runner_params(r, job, &p, &err);
    if (rs == EEH_OK) {
        switch (job->kind) {
        case STUDY_JOB_DESIGN:
        case STUDY_JOB_SCENARIO: /* p has the scenario's overrides */
            res->runs = 1;
            rs = study_scen_job(r->sc, ev, &p, &res->summary, &err);
            break;
        case STUDY_JOB_TARGET:
            if (!r->kj.ops || job->index < 0 || (size_t)job->index >= r->kj.ops->count(r->kj.own)) {
                rs = eeh_fail(&err, EEH_E_INPUT, "target %d: not a target of this problem", job->index);
                break;
            }
            rs = r->kj.ops->run(r->kj.own, (size_t)job->index, ev, r->eval, r->user, &p, res, &err);
            break;
        case STUDY_JOB_COMPANION:
            rs = ev ? eeh_companion_run(ev, &p, study_job_companion(job), &res->summary, &err)
                    : eeh_fail(&err, EEH_E_INPUT, "a companion run needs an evaluator");
            break;
        default:
            rs = eeh_fail(&err, EEH_E_INPUT, "job kind %d", job->kind);
        }
    }
    res->status = rs;
    if (rs != EEH_OK) {
        snprintf(res->msg, sizeof res->msg, "%s", err.msg);
        eeh_summary_clear(&res->summary);
        res->value = NAN;
    }
    res->companion_runs = eeh_evaluator_companion_runs(ev) - c0;
    res->wall_time = study_now() - t0;
}

void study_backend_count(const study_backend *b, const study_backend_tally *since, eeh_study_counts *c)
{
    snprintf(c->backend, sizeof c->backend, "%s", b->ops->name);
    c->workers = study_backend_workers(b);
    c->companion_runs = b->tally.companion_runs - since->companion_runs;
    c->job_time = b->tally.job_time - since->job_time;
}

/* ---- serial ---- */

typedef struct serial_backend {
    study_backend base;
    const study_runner *r;
    eeh_evaluator *ev;
} serial_backend;

static eeh_status serial_run(study_backend *b, const study_job *jobs, size_t n, study_result *results,
                             study_done_fn done, void *user, eeh_error *err)
{
    (void)err;
    serial_backend *s = (serial_backend *)b;
    size_t i = 0;
    for (; i < n; i++) {
        study_runner_run(s->r, s->ev, &jobs[i], &results[i]);
        if (done && done(user, i, &results[i])) {
            i++;
            break;
        }
    }
    for (; i < n; i++) results[i].ran = 0;
    return EEH_OK;
}

static int serial_workers(const study_backend *b)
{
    (void)b;
    return 1;
}

static void serial_destroy(study_backend *b)
{
    serial_backend *s = (serial_backend *)b;
    eeh_evaluator_destroy(s->ev);
    free(s);
}

static const study_backend_ops serial_ops = {"serial", serial_run, serial_workers, serial_destroy};

eeh_status study_backend_serial(study_backend **out, const study_runner *r, eeh_error *err)
{
    serial_backend *s = calloc(1, sizeof *s);
    if (!s) return eeh_fail(err, EEH_E_NOMEM, "out of memory");
    s->base.ops = &serial_ops;
    s->r = r;
    eeh_status rs = study_runner_evaluator(r, &s->ev, err);
    if (rs) {
        free(s);
        return rs;
    }
    *out = &s->base;
    return EEH_OK;
}

/* ---- threads ---- */

#define POOL_MAX 64

typedef struct pool_backend {
    study_backend base;
    const study_runner *r;
    int n;                        /* workers: the helper threads started + the calling thread */
    eeh_evaluator *ev[POOL_MAX];  /* ev[0]: the submitting thread's; ev[k]: helper k's */
    pthread_t th[POOL_MAX];
    int started;                  /* helper threads running */
    pthread_mutex_t mu;
    pthread_cond_t work, idle;
    int quit;
    /* the batch in progress (jobs == NULL: none) */
    const study_job *jobs;
    study_result *res;
    size_t n_jobs, next;
    int active;                   /* jobs being run */
    study_done_fn done;
    void *user;
} pool_backend;

typedef struct pool_helper {
    pool_backend *p;
    int k;
} pool_helper;

/* Take and run jobs while the batch has some; under p->mu. */
static void pool_take(pool_backend *p, eeh_evaluator *ev)
{
    while (p->jobs && p->next < p->n_jobs) {
        size_t i = p->next++;
        p->active++;
        pthread_mutex_unlock(&p->mu);
        study_runner_run(p->r, ev, &p->jobs[i], &p->res[i]);
        pthread_mutex_lock(&p->mu);
        p->active--;
        if (p->done && p->done(p->user, i, &p->res[i])) p->next = p->n_jobs; /* cancel the rest */
        if (p->next >= p->n_jobs && p->active == 0) pthread_cond_broadcast(&p->idle);
    }
}

static void *pool_main(void *arg)
{
    pool_helper *h = arg;
    pool_backend *p = h->p;
    eeh_evaluator *ev = p->ev[h->k];
    free(h);
    pthread_mutex_lock(&p->mu);
    while (!p->quit) {
        pool_take(p, ev);
        if (!p->quit) pthread_cond_wait(&p->work, &p->mu);
    }
    pthread_mutex_unlock(&p->mu);
    return NULL;
}

static eeh_status pool_run(study_backend *b, const study_job *jobs, size_t n, study_result *results,
                           study_done_fn done, void *user, eeh_error *err)
{
    (void)err;
    pool_backend *p = (pool_backend *)b;
    if (n == 0) return EEH_OK;
    for (size_t i = 0; i < n; i++) results[i].ran = 0;
    pthread_mutex_lock(&p->mu);
    p->jobs = jobs, p->res = results, p->n_jobs = n, p->next = 0, p->active = 0;
    p->done = done, p->user = user;
    if (n > 1) pthread_cond_broadcast(&p->work);
    pool_take(p, p->ev[0]); /* the calling thread works too */
    while (p->active > 0) pthread_cond_wait(&p->idle, &p->mu);
    p->jobs = NULL, p->res = NULL, p->n_jobs = p->next = 0;
    p->done = NULL, p->user = NULL;
    pthread_mutex_unlock(&p->mu);
    return EEH_OK;
}

static int pool_workers(const study_backend *b) { return ((const pool_backend *)b)->n; }

static void pool_destroy(study_backend *b)
{
    pool_backend *p = (pool_backend *)b;
    pthread_mutex_lock(&p->mu);
    p->quit = 1;
    pthread_cond_broadcast(&p->work);
    pthread_mutex_unlock(&p->mu);
    for (int k = 0; k < p->started; k++) pthread_join(p->th[k], NULL);
    for (int k = 0; k < POOL_MAX; k++) eeh_evaluator_destroy(p->ev[k]);
    pthread_mutex_destroy(&p->mu);
    pthread_cond_destroy(&p->work);
    pthread_cond_destroy(&p->idle);
    free(p);
}

static const study_backend_ops pool_ops = {"threads", pool_run, pool_workers, pool_destroy};

eeh_status study_backend_threads(study_backend **out, const study_runner *r, int threads, eeh_error *err)
{
    if (threads <= 1) return study_backend_serial(out, r, err);
    if (threads > POOL_MAX) threads = POOL_MAX;
    pool_backend *p = calloc(1, sizeof *p);
    if (!p) return eeh_fail(err, EEH_E_NOMEM, "out of memory");
    p->base.ops = &pool_ops;
    p->r = r;
    pthread_mutex_init(&p->mu, NULL);
    pthread_cond_init(&p->work, NULL);
    pthread_cond_init(&p->idle, NULL);
    eeh_status rs = EEH_OK;
    for (int k = 0; k < threads && rs == EEH_OK; k++) rs = study_runner_evaluator(r, &p->ev[k], err);
    if (rs) {
        pool_destroy(&p->base);
        return rs;
    }
    /* a helper that cannot start leaves its share to the others */
    for (int k = 1; k < threads; k++) {
        pool_helper *h = malloc(sizeof *h);
        if (!h) break;
        h->p = p, h->k = k;
        if (pthread_create(&p->th[p->started], NULL, pool_main, h)) {
            free(h);
            break;
        }
        p->started++;
    }
    p->n = p->started + 1;
    *out = &p->base;
    return EEH_OK;
}

/* ---- a study command's backend ---- */

eeh_status study_backend_acquire(study_backend_ref *ref, const eeh_study *st, const study_kind_jobs *kj,
                                 const eeh_study_options *o, eeh_error *err)
{
    memset(ref, 0, sizeof *ref);
    if (o && o->backend) {
        ref->b = o->backend;
        return EEH_OK;
    }
    if (kj && kj->ops) st = kj->ops->study(kj->own);
    eeh_status rs = study_runner_create(&ref->runner, st, kj, o ? o->eval : NULL, o ? o->eval_user : NULL,
                                        o ? o->companions : NULL, err);
    if (rs == EEH_OK) rs = study_backend_threads(&ref->b, ref->runner, st->threads, err);
    if (rs) {
        study_runner_destroy(ref->runner);
        memset(ref, 0, sizeof *ref);
        return rs;
    }
    ref->own = 1;
    return EEH_OK;
}

void study_backend_release(study_backend_ref *ref)
{
    if (ref->own) study_backend_destroy(ref->b);
    study_runner_destroy(ref->runner);
    memset(ref, 0, sizeof *ref);
}
