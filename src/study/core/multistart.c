/* core/multistart.c: a search over a study's designs, run by optimize and
 * pareto (study_search_run, study_search_run_many; study/core/internal.h):
 * the search's own objective and constraints over the study's designs and
 * the starts in lockstep. The optimisers themselves (algorithms, phases,
 * start points, result codes) are search.c's.
 *
 * Each start is a global phase (optional) then a local polish (optional)
 * from the best point found (search_start_run); the starts run in lockstep
 * rounds (below), each seeded (search_seed) on its own thread, so a start
 * repeats bit for bit whatever runs alongside it.
 *
 * Constraints go to the algorithm as inequality constraints when it takes
 * them (COBYLA, ISRES, ORIG_DIRECT: study_alg_constrained); otherwise the
 * objective gets penalty * (sum of normalised violations). Failed
 * evaluations never reach the algorithm as NaN: tolerant algorithms see a
 * finite value worse than anything seen so far in the start; the others
 * are stopped and keep the best point so far (toolchain-notes.md). */
#include <math.h>
#include <pthread.h>
#include <stdlib.h>
#include <string.h>

#include "study/core/backend.h"
#include "study/core/internal.h"
#include "study/core/search.h"
/* ---- the search's own objective and constraints ---- */

static size_t n_limits(const study_search *s)
{
    size_t m = 0;
    for (size_t k = 0; k < s->st->n_con; k++) m += (size_t)(s->st->con[k].has_max + s->st->con[k].has_min);
    return m + (s->eps_active ? 1 : 0);
}

static double f2_min_form(const study_search *s, const eeh_study_point *pt)
{
    double v = pt->g[s->st->n_con];
    return s->maximize2 ? -v : v;
}

static double search_f(const study_search *s, const eeh_study_point *pt)
{
    return s->use_f2 ? f2_min_form(s, pt) : study_F(s->st, pt->f);
}

static void search_cons(const study_search *s, const eeh_study_point *pt, double *g)
{
    study_con_values(s->st, pt, g);
    if (s->eps_active) {
        size_t m = n_limits(s) - 1;
        double sc = s->eps != 0 ? fabs(s->eps) : 1.0;
        g[m] = pt->ok ? (f2_min_form(s, pt) - s->eps) / sc : 1.0;
    }
}

static double search_viol(const study_search *s, const eeh_study_point *pt)
{
    double g[2 * EEH_STUDY_MAX_CONS + 1], v = 0;
    search_cons(s, pt, g);
    for (size_t i = 0, m = n_limits(s); i < m; i++)
        if (g[i] > 0) v += g[i];
    return v;
}

static int search_better(const study_search *s, const eeh_study_point *a, const eeh_study_point *b)
{
    if (a->ok != b->ok) return a->ok > b->ok;
    if (!a->ok) return 0;
    double va = search_viol(s, a), vb = search_viol(s, b);
    int fa = a->feasible && va == 0, fb = b->feasible && vb == 0;
    if (fa != fb) return fa > fb;
    if (!fa) return va < vb;
    return search_f(s, a) < search_f(s, b);
}

/* ---- one start ---- */

typedef struct gang gang;
static int gang_eval(gang *g, int d, const double *x, eeh_study_point *pt);

typedef struct start_ctx {
    gang *g;
    int d;                  /* driver index in the gang */
    study_engine *e;
    const study_search *s;
    search_ctl *ctl;        /* the phase in progress, to stop it */
    int tolerant;           /* current run tolerates a finite penalty for failures */
    int penalised;          /* constraints folded into the objective */
    double worst;           /* worst value returned to the algorithm in this start */
    int have_worst;
    eeh_study_point best;   /* best point of this start */
    int have_best;
    int stopped;            /* the study was stopped */
    int failed_stop;        /* a failed evaluation stopped an intolerant algorithm */
    eeh_study_point last;   /* last point (constraints are asked at the objective's x) */
    int have_last;
    int code;               /* search_code of the last stage run (polish, else global); 0 = none ran */
} start_ctx;

static void u_to_x(const eeh_study *st, const double *u, double *x)
{
    for (size_t i = 0; i < st->n_var; i++) x[i] = study_u_to_x(&st->var[i], u[i]);
}

static const eeh_study_point *point_at(start_ctx *c, const double *u)
{
    const eeh_study *st = c->s->st;
    double x[EEH_STUDY_MAX_VARS];
    u_to_x(st, u, x);
    if (c->have_last && !memcmp(c->last.x, x, st->n_var * sizeof *x)) return &c->last;
    int stop = gang_eval(c->g, c->d, x, &c->last);
    memcpy(c->last.x, x, st->n_var * sizeof *x);
    c->have_last = 1;
    if (stop) {
        c->stopped = 1;
        search_ctl_stop(c->ctl);
    }
    const eeh_study_point *pt = &c->last;
    if (pt->ok > 0 && (!c->have_best || search_better(c->s, pt, &c->best))) {
        c->best = *pt;
        c->have_best = 1;
    }
    if (!pt->ok && !c->stopped && !c->tolerant) {
        c->failed_stop = 1;
        search_ctl_stop(c->ctl);
    }
    return pt;
}

static double fallback(start_ctx *c)
{
    /* finite and worse than anything seen in this start */
    return c->have_worst ? c->worst + fmax(1.0, fabs(c->worst)) : 1e10;
}

static double obj_cb(search_ctl *ctl, const double *u, void *data)
{
    start_ctx *c = data;
    c->ctl = ctl;
    const eeh_study_point *pt = point_at(c, u);
    if (!pt->ok || (!pt->valid && c->s->st->invalid == EEH_INVALID_INFEASIBLE)) return fallback(c);
    double F = search_f(c->s, pt);
    if (c->penalised) F += c->s->st->penalty * search_viol(c->s, pt);
    if (!c->have_worst || F > c->worst) c->worst = F, c->have_worst = 1;
    return F;
}

static void con_cb(search_ctl *ctl, double *res, const double *u, void *data)
{
    start_ctx *c = data;
    c->ctl = ctl;
    const eeh_study_point *pt = point_at(c, u);
    if (!pt->ok) {
        for (size_t i = 0, m = n_limits(c->s); i < m; i++) res[i] = 1.0;
        return;
    }
    search_cons(c->s, pt, res);
}

static double start_elapsed(void *data) { return study_elapsed(((start_ctx *)data)->e); }

/* before a phase: what it tolerates and whether the constraints are folded
 * into the objective; the polish runs unless the start or the study was
 * stopped or maxtime is over */
static int start_begin(void *data, const search_phase *ph, int polish)
{
    start_ctx *c = data;
    study_engine *e = c->e;
    const eeh_study *st = c->s->st;
    if (!polish && study_stopped(e)) return 1;
    if (polish && (c->stopped || c->failed_stop || study_stopped(e) || (st->maxtime > 0 && study_elapsed(e) >= st->maxtime)))
        return 1;
    c->tolerant = study_alg_tolerant(ph->sub >= 0 ? ph->sub : ph->alg);
    if (polish) c->have_worst = 0;
    c->penalised = n_limits(c->s) > 0 && !study_alg_constrained(ph->alg);
    return 0;
}

/* after the global phase: the polish starts from this start's best */
static void start_between(void *data, double *u)
{
    start_ctx *c = data;
    const eeh_study *st = c->s->st;
    if (c->have_best)
        for (size_t i = 0; i < st->n_var; i++) u[i] = study_x_to_u(&st->var[i], c->best.x[i]);
}

static void run_start(start_ctx *c, int k, char *text)
{
    const study_search *s = c->s;
    const eeh_study *st = s->st;
    study_engine *e = c->e;
    double u[EEH_STUDY_MAX_VARS];
    search_seed(st, k);
    search_start_point(st, st->n_var, k, u);

    if (st->maxtime > 0 && study_elapsed(e) >= st->maxtime) {
        snprintf(text, 96, "start %d: skipped (maxtime)", k);
        c->code = SEARCH_MAXTIME_REACHED;
        return;
    }
    search_start ss = {st, s->algorithm, s->local, {(unsigned)st->n_var, obj_cb, (unsigned)n_limits(s), con_cb, c},
                       start_elapsed, start_begin, start_between};
    search_outcome out;
    search_start_run(&ss, u, &out);
    const char *r1 = out.code[0] ? search_code_name(out.code[0]) : "-";
    const char *r2 = out.code[1] ? search_code_name(out.code[1]) : "-";
    int last = out.code[1] ? out.code[1] : out.code[0];
    if (last) c->code = c->stopped ? SEARCH_FORCED_STOP : last;
    if (c->have_best)
        snprintf(text, 96, "start %d: global %s, polish %s, best %.10g%s", k, r1, r2,
                 s->use_f2 ? c->best.g[st->n_con] : c->best.f, search_viol(s, &c->best) > 0 ? " (infeasible)" : "");
    else
        snprintf(text, 96, "start %d: global %s, polish %s, no successful evaluation", k, r1, r2);
}

/* ---- the starts in lockstep ----
 *
 * Every start of the searches run together (the starts of a search; the
 * two ends of a Pareto front; its epsilon levels) is a DRIVER: one search
 * start on a thread of its own, GANG_THREADS drivers at a time, the next one
 * taking the place of one that ends. The drivers advance in ROUNDS: each
 * posts the design its search asks for and waits; when every running
 * driver has posted, the designs of the round go to the engine as one batch
 * (in driver order), so the backend has up to GANG_THREADS designs (times
 * their scenarios) to share out, and which designs are simulated, their seq
 * numbers and the journal follow from the drivers' own sequences alone:
 * the same whatever the backend or the number of workers. A driver that
 * ends is replaced before the next round is formed, so the membership of a
 * round is deterministic too. The algorithms themselves stay sequential inside
 * a start (docs/study-format.md, "Parallel evaluation"). */

#define GANG_THREADS 64

struct gang {
    study_engine *e;
    const study_search *s; /* ns searches */
    int ns, starts, total; /* driver d: search d / starts, start d % starts */
    pthread_mutex_t mu;
    pthread_cond_t cv;
    int active, waiting, next;
    long round;
    int *posted;           /* total */
    double *x;             /* total x n_var: the posted designs */
    eeh_study_point *pt;   /* total: the answers */
    int *stop;             /* total: the stop flag of the answer */
    double *bx;            /* GANG_THREADS x n_var: a round's designs, in driver order */
    eeh_study_point *bpt;  /* GANG_THREADS */
    int *bidx;             /* GANG_THREADS */
    /* per driver */
    eeh_study_point *best;
    int *have;
    int *code;             /* search_code of its last stage */
    char (*text)[96];
};

/* Every running driver has posted: evaluate the round (under g->mu, which
 * is released meanwhile: the other drivers are all waiting). */
static void gang_round(gang *g)
{
    size_t nv = study_engine_study(g->e)->n_var;
    int m = 0;
    for (int d = 0; d < g->total && m < GANG_THREADS; d++)
        if (g->posted[d]) {
            g->bidx[m] = d;
            memcpy(g->bx + (size_t)m * nv, g->x + (size_t)d * nv, nv * sizeof *g->bx);
            m++;
        }
    pthread_mutex_unlock(&g->mu);
    int stop = study_eval_batch(g->e, g->bx, (size_t)m, g->bpt);
    pthread_mutex_lock(&g->mu);
    for (int k = 0; k < m; k++) {
        int d = g->bidx[k];
        g->pt[d] = g->bpt[k];
        g->stop[d] = stop;
        g->posted[d] = 0;
    }
    g->waiting = 0;
    g->round++;
    pthread_cond_broadcast(&g->cv);
}

static int gang_eval(gang *g, int d, const double *x, eeh_study_point *pt)
{
    size_t nv = study_engine_study(g->e)->n_var;
    pthread_mutex_lock(&g->mu);
    memcpy(g->x + (size_t)d * nv, x, nv * sizeof *x);
    g->posted[d] = 1;
    g->waiting++;
    long r = g->round;
    if (g->waiting == g->active) gang_round(g);
    else
        while (g->round == r) pthread_cond_wait(&g->cv, &g->mu);
    *pt = g->pt[d];
    int stop = g->stop[d];
    pthread_mutex_unlock(&g->mu);
    return stop;
}

static void gang_drive(gang *g, int d)
{
    start_ctx c;
    memset(&c, 0, sizeof c);
    c.g = g, c.d = d, c.e = g->e;
    c.s = &g->s[d / g->starts];
    int k = d % g->starts;
    run_start(&c, k, g->text[d]);
    g->best[d] = c.best;
    g->have[d] = c.have_best;
    g->code[d] = c.code ? c.code : (study_stopped(g->e) ? SEARCH_FORCED_STOP : SEARCH_SUCCESS);
}

static void *gang_main(void *arg)
{
    gang *g = arg;
    pthread_mutex_lock(&g->mu);
    while (g->next < g->total) {
        int d = g->next++;
        pthread_mutex_unlock(&g->mu);
        gang_drive(g, d);
        pthread_mutex_lock(&g->mu);
        if (g->next < g->total) continue; /* the next driver takes this one's place at once */
        g->active--;
        if (g->active > 0 && g->waiting == g->active) gang_round(g);
    }
    pthread_mutex_unlock(&g->mu);
    return NULL;
}

eeh_status study_search_run_many(study_engine *e, const study_search *s, int ns, eeh_study_point *best, int *any,
                                 char (*start_results)[96], int *best_code, eeh_error *err)
{
    const eeh_study *st = s[0].st;
    size_t nv = st->n_var;
    gang g;
    memset(&g, 0, sizeof g);
    g.e = e, g.s = s, g.ns = ns, g.starts = st->starts, g.total = ns * st->starts;
    size_t T = (size_t)g.total;
    g.posted = calloc(T, sizeof *g.posted);
    g.x = calloc(T * nv, sizeof *g.x);
    g.pt = calloc(T, sizeof *g.pt);
    g.stop = calloc(T, sizeof *g.stop);
    g.bx = calloc(GANG_THREADS * nv, sizeof *g.bx);
    g.bpt = calloc(GANG_THREADS, sizeof *g.bpt);
    g.bidx = calloc(GANG_THREADS, sizeof *g.bidx);
    g.best = calloc(T, sizeof *g.best);
    g.have = calloc(T, sizeof *g.have);
    g.code = calloc(T, sizeof *g.code);
    g.text = start_results ? start_results : calloc(T, sizeof *g.text);
    eeh_status rs = EEH_OK;
    if (!g.posted || !g.x || !g.pt || !g.stop || !g.bx || !g.bpt || !g.bidx || !g.best || !g.have || !g.code || !g.text)
        rs = eeh_fail(err, EEH_E_NOMEM, "out of memory");
    if (rs == EEH_OK) {
        pthread_mutex_init(&g.mu, NULL);
        pthread_cond_init(&g.cv, NULL);
        int nt = g.total < GANG_THREADS ? g.total : GANG_THREADS;
        pthread_t th[GANG_THREADS];
        int started = 0;
        pthread_mutex_lock(&g.mu);
        g.active = nt;
        for (int i = 1; i < nt; i++)
            if (pthread_create(&th[started], NULL, gang_main, &g) == 0) started++;
        g.active = started + 1; /* the drivers that run: these threads and this one */
        pthread_mutex_unlock(&g.mu);
        gang_main(&g);
        for (int i = 0; i < started; i++) pthread_join(th[i], NULL);
        pthread_mutex_destroy(&g.mu);
        pthread_cond_destroy(&g.cv);
        for (int q = 0; q < ns; q++) {
            any[q] = 0;
            int kbest = 0;
            for (int k = 0; k < st->starts; k++) {
                int d = q * st->starts + k;
                if (g.have[d] && (!any[q] || search_better(&s[q], &g.best[d], &best[q]))) {
                    best[q] = g.best[d];
                    any[q] = 1;
                    kbest = k;
                }
            }
            if (best_code) best_code[q] = study_stopped(e) ? SEARCH_FORCED_STOP : g.code[q * st->starts + kbest];
        }
    }
    free(g.posted), free(g.x), free(g.pt), free(g.stop), free(g.bx), free(g.bpt), free(g.bidx);
    free(g.best), free(g.have), free(g.code);
    if (!start_results) free(g.text);
    return rs;
}

eeh_status study_search_run(study_engine *e, const study_search *s, eeh_study_point *best, int *any,
                            char (*start_results)[96], int *best_code, eeh_error *err)
{
    return study_search_run_many(e, s, 1, best, any, start_results, best_code, err);
}
