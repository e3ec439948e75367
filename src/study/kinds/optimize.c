/* optimize.c: the optimisation study: the search's objective and
 * constraints over the study's designs, the starts in lockstep, the
 * two-way confirmation and eeh_study_optimize. The optimisers themselves
 * (algorithms, phases, start points, result codes) are search.c's.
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

#include "eeh/irregularity.h"
#include "study/core/backend.h"
#include "study/core/internal.h"
#include "study/core/kind.h"
#include "study/core/scenario.h"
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

/* ---- eeh_study_optimize ---- */

/* The two-way confirmation ([study] confirm = two_way): the search above
 * ran on the one-way fast path (the problem's eeh.coupling = one_way); a
 * local polish in two-way coupling, started at the one-way optimum with a
 * first step of confirm_step of each range, then gives the optimum that is
 * reported. It has its own engine (cache and journal-confirm.tsv: a design
 * has another value two-way), so --resume covers it as well. */
static eeh_status confirm(const eeh_study *st, const eeh_study_options *o, eeh_study_result *r, eeh_error *err)
{
    eeh_study *two = malloc(sizeof *two);
    if (!two) return eeh_fail(err, EEH_E_NOMEM, "out of memory");
    *two = *st;
    eeh_status rs = eeh_params_set(&two->base, "eeh.coupling", "two_way", err);
    two->algorithm = -1;
    if (two->local < 0) two->local = study_alg_default(1);
    two->local_maxeval = st->confirm_maxeval;
    two->local_step = st->confirm_step;
    two->starts = 1; /* one polish: the backend's workers run the scenarios of each design */
    for (size_t i = 0; i < st->n_var; i++) two->var[i].initial = r->best.x[i];
    study_engine *e = NULL;
    if (rs == EEH_OK) rs = study_engine_create(&e, two, o, "confirm", NULL, st->confirm_maxeval, err);
    if (rs) {
        free(two);
        return rs;
    }
    study_search s = {two, two->algorithm, two->local, 0, 0, 0, 0};
    char text[1][96];
    eeh_study_point best;
    int any = 0;
    int code = 0;
    rs = study_search_run(e, &s, &best, &any, text, &code, err);
    if (rs == EEH_OK) rs = study_engine_error(e, err);
    if (rs == EEH_OK && any) {
        /* the two-way value at exactly the search optimum: the polish's
         * first point when that is x0, else (BOBYQA moves an x0 within its
         * first step of a bound away from it) evaluated now, after the
         * polish, so the journal of an x0 off the bounds is as it was */
        eeh_study_point *pts;
        size_t n;
        int have = 0;
        if ((pts = study_all_points(e, &n)))
            for (size_t i = 0; i < n && !have; i++)
                if (!memcmp(pts[i].x, r->best.x, st->n_var * sizeof *r->best.x)) r->confirm_start = pts[i], have = 1;
        free(pts);
        if (!have && !study_stopped(e)) {
            study_eval_one(e, r->best.x, &r->confirm_start);
            rs = study_engine_error(e, err);
            /* better than every point of the polish: it is the two-way optimum */
            if (rs == EEH_OK && r->confirm_start.ok > 0 && study_point_better(two, &r->confirm_start, &best))
                best = r->confirm_start;
        }
        r->status_code = code;
        r->search_best = r->best;
        r->best = best;
        r->confirmed = 1;
        if (rs == EEH_OK && st->n_scen) rs = study_scenarios_new(e, st, best.x, &r->scen_best, err);
    }
    r->confirm_counts = study_counts(e);
    r->confirm_time = study_elapsed(e);
    r->counts.simulated += r->confirm_counts.simulated;
    r->counts.resumed += r->confirm_counts.resumed;
    r->counts.cache_hits += r->confirm_counts.cache_hits;
    r->counts.failed += r->confirm_counts.failed;
    r->counts.journal_bad += r->confirm_counts.journal_bad;
    r->wall_time += r->confirm_time;
    if (study_stopped(e)) r->interrupted = 1;
    study_engine_destroy(e);
    free(two);
    return rs;
}

static eeh_status nominal(const eeh_study *st, const eeh_study_options *o, eeh_study_result *r, eeh_error *err);

/* t0: the backend's tally when the study command began (its counts: what
 * every engine of the study did since, the confirmation and nominal
 * comparison included) */
static eeh_status optimize_one(const eeh_study *st, const eeh_study_options *o, const study_backend_tally *t0,
                               eeh_study_result *r, eeh_error *err)
{
    study_engine *e;
    double budget = (double)st->starts * (st->maxeval + (st->local >= 0 ? st->local_maxeval : 0));
    eeh_status rs = study_engine_create(&e, st, o, "optimize", NULL, budget, err);
    if (rs) return rs;
    study_search s = {st, st->algorithm, st->local, 0, 0, 0, 0};
    char(*text)[96] = calloc((size_t)st->starts, sizeof *text);
    if (!text) {
        study_engine_destroy(e);
        return eeh_fail(err, EEH_E_NOMEM, "out of memory");
    }
    rs = study_search_run(e, &s, &r->best, &r->found, text, &r->status_code, err);
    r->search_evals = study_engine_seq_asked(e); /* not the journal's last seq: on --resume it may be a slice's */

    /* objective along each variable through the optimum over the whole
     * search range (report plots): slice_points evenly in the search space
     * (log10 for log variables) plus the optimum itself; evaluations after
     * search_evals, so the convergence plot leaves them out */
    study_slice slices[EEH_STUDY_MAX_VARS];
    memset(slices, 0, sizeof slices);
    if (rs == EEH_OK && r->found && st->slice_points > 1 && !study_stopped(e)) {
        /* every variable's slice in one batch (variable by variable, in order) */
        size_t np = (size_t)st->slice_points, nv = st->n_var, per = np + 1;
        double *xs = malloc(nv * per * nv * sizeof *xs);
        eeh_study_point *pts = malloc(nv * per * sizeof *pts);
        if (!xs || !pts) rs = eeh_fail(err, EEH_E_NOMEM, "out of memory");
        size_t m = 0;
        for (size_t i = 0; i < nv && rs == EEH_OK; i++) {
            double uc = study_x_to_u(&st->var[i], r->best.x[i]);
            size_t m0 = m;
            for (size_t j = 0; j < np; j++) {
                double u = (double)j / (double)(np - 1);
                if (m - m0 == j && uc < u) { /* the optimum, in order */
                    memcpy(xs + m * nv, r->best.x, nv * sizeof *xs);
                    m++;
                }
                memcpy(xs + m * nv, r->best.x, nv * sizeof *xs);
                xs[m * nv + i] = study_u_to_x(&st->var[i], u);
                m++;
            }
            if (m - m0 == np) memcpy(xs + m++ * nv, r->best.x, nv * sizeof *xs);
            slices[i].n = m - m0;
        }
        if (rs == EEH_OK) study_eval_batch(e, xs, m, pts); /* a stop leaves "stopped" points */
        for (size_t i = 0, k = 0; i < nv && rs == EEH_OK; i++)
            for (size_t j = 0; j < slices[i].n; j++, k++) {
                slices[i].x[j] = xs[k * nv + i];
                slices[i].f[j] = pts[k].ok ? pts[k].f : NAN;
            }
        free(xs), free(pts);
    }
    if (rs == EEH_OK) rs = study_engine_error(e, err);
    r->interrupted = study_stopped(e);
    r->counts = study_counts(e);
    r->wall_time = study_elapsed(e);
    r->all = study_all_points(e, &r->n_all);
    int do_confirm = rs == EEH_OK && st->confirm && r->found && !r->interrupted;
    if (rs == EEH_OK && st->n_scen && r->found && !do_confirm) rs = study_scenarios_new(e, st, r->best.x, &r->scen_best, err);
    study_engine_destroy(e);
    if (do_confirm) rs = confirm(st, o, r, err);
    if (r->interrupted) r->status_code = SEARCH_FORCED_STOP;
    if (rs == EEH_OK && !r->found && !r->interrupted) rs = study_no_success(st, r, err);
    if (rs == EEH_OK && st->n_scen && st->nominal && r->found && !r->interrupted) {
        double tn = study_now(); /* the comparison is part of the study's time (and its jobs of job_time) */
        rs = nominal(st, o, r, err);
        r->wall_time += study_now() - tn;
        if (r->interrupted) r->status_code = SEARCH_FORCED_STOP; /* stopped in the nominal comparison */
    }
    study_backend_count(o->backend, t0, &r->counts);
    if (rs == EEH_OK && o && o->out_dir && r->found) {
        const char *tp[EEH_STUDY_MAX_VARS + 1];
        (void)tp;
        char **lines = malloc(((size_t)st->starts + 1) * sizeof *lines);
        if (lines) {
            for (int k = 0; k < st->starts; k++) lines[k] = text[k];
            lines[st->starts] = NULL;
            rs = study_report_optimize(st, o, r, st->slice_points > 1 ? slices : NULL, (const char *const *)lines, err);
            free(lines);
        }
    }
    free(text);
    return rs;
}

/* A copy of st without scenarios: the base problem alone. */
static eeh_study *base_study(const eeh_study *st, int two_way, eeh_error *err)
{
    eeh_study *b = malloc(sizeof *b);
    if (!b) {
        eeh_fail(err, EEH_E_NOMEM, "out of memory");
        return NULL;
    }
    *b = *st;
    b->n_scen = 0;
    b->n_vary = 0;
    if (two_way) {
        b->base.coupling = EEH_COUPLING_TWO_WAY;
        b->confirm = 0;
    }
    return b;
}

/* The nominal comparison of a study with scenarios ([scenarios] nominal):
 * the same search on the base problem alone (reported in OUT/nominal/),
 * then the nominal optimum over the scenarios and the robust optimum on the
 * base problem, both in the coupling of the reported optimum. Every run
 * shares the study's companion store. */
static eeh_status nominal(const eeh_study *st, const eeh_study_options *o, eeh_study_result *r, eeh_error *err)
{
    eeh_study *b = base_study(st, 0, err);
    if (!b) return EEH_E_NOMEM;
    eeh_study_options on = *o;
    char dir[EEH_PATH_LEN + 16];
    if (o->out_dir) {
        snprintf(dir, sizeof dir, "%s/nominal", o->out_dir);
        on.out_dir = dir;
    }
    eeh_study_result rn;
    eeh_status rs = eeh_study_optimize(b, &on, &rn, err);
    if (rs == EEH_OK && rn.interrupted) r->interrupted = 1; /* a stop in it stops the study: --resume goes on */
    if (rs == EEH_OK && !rn.found && !rn.interrupted)
        rs = eeh_fail(err, EEH_E_DIVERGED, "nominal optimisation: no evaluation succeeded");
    if (rs == EEH_OK && !rn.interrupted) {
        r->nominal = rn.best;
        r->has_nominal = 1;
    }
    /* its evaluations, split as its own engine counted them (on --resume
     * some come from OUT/nominal's journal: nfev the same as uninterrupted) */
    long extra = rs == EEH_OK ? rn.counts.simulated : 0;
    if (rs == EEH_OK) r->counts.resumed += rn.counts.resumed;
    eeh_study_result_destroy(&rn);
    free(b);
    if (rs) return rs;
    if (r->interrupted) { /* no nominal optimum yet: nothing to compare */
        r->counts.simulated += extra;
        return EEH_OK;
    }

    /* cross evaluations, in the reported optimum's coupling */
    eeh_study *sc = malloc(sizeof *sc), *b2 = base_study(st, r->confirmed, err);
    if (!sc || !b2) {
        free(sc), free(b2);
        return eeh_fail(err, EEH_E_NOMEM, "out of memory");
    }
    *sc = *st;
    if (r->confirmed) {
        sc->base.coupling = EEH_COUPLING_TWO_WAY;
        sc->confirm = 0;
    }
    eeh_study_options ox = *o;
    ox.out_dir = NULL;
    ox.resume = 0;
    study_engine *e = NULL;
    rs = study_engine_create(&e, sc, &ox, "nominal", NULL, 1, err);
    if (rs == EEH_OK) {
        if (study_eval_one(e, r->nominal.x, &r->nominal_agg)) r->interrupted = 1;
        rs = study_engine_error(e, err);
        if (rs == EEH_OK) rs = study_scenarios_new(e, sc, r->nominal.x, &r->scen_nominal, err);
        extra += study_counts(e).simulated;
        study_engine_destroy(e);
    }
    if (rs == EEH_OK) rs = study_engine_create(&e, b2, &ox, "nominal", NULL, 1, err);
    if (rs == EEH_OK) {
        if (study_eval_one(e, r->best.x, &r->best_at_base)) r->interrupted = 1;
        rs = study_engine_error(e, err);
        extra += study_counts(e).simulated;
        study_engine_destroy(e);
    }
    r->counts.simulated += extra;
    free(sc), free(b2);
    return rs;
}

eeh_status eeh_study_optimize(const eeh_study *st, const eeh_study_options *o, eeh_study_result *r, eeh_error *err)
{
    memset(r, 0, sizeof *r);
    study_lock lk;
    eeh_status rs = study_vars_effective(st, err);
    if (rs) return rs;
    rs = study_lock_out(&lk, o, err);
    if (rs) return rs;
    eeh_study_options oo = {0};
    if (o) oo = *o;
    eeh_companions *cc = NULL;
    if (!oo.companions && !oo.backend) rs = eeh_companions_create(&cc, study_companions_bound(st), err);
    study_backend_ref bref = {0};
    if (cc) oo.companions = cc;
    if (!rs) rs = study_backend_acquire(&bref, st, NULL, &oo, err); /* one pool for every engine of the study */
    if (!rs) {
        oo.backend = bref.b;
        study_backend_tally t0 = bref.b->tally;
        rs = optimize_one(st, &oo, &t0, r, err);
    }
    study_backend_release(&bref);
    eeh_companions_destroy(cc);
    study_unlock_out(&lk, rs);
    if (rs) eeh_study_result_destroy(r); /* on error nothing is left to free */
    return rs;
}

/* ---- the kind (study/core/kind.h) ---- */

static eeh_status kind_run(const study_problem *pb, const eeh_study_options *o, FILE *out, study_outcome *oc,
                           eeh_error *err)
{
    eeh_study_result r;
    eeh_status s = eeh_study_optimize(pb->st, o, &r, err);
    if (s) return s;
    oc->found = r.found, oc->interrupted = r.interrupted, oc->wrote = r.found;
    if (out && !o->quiet) {
        if (r.found) study_say_best(pb->st, &r.best, "optimum", out);
        else fprintf(out, "no successful evaluation before the interruption\n");
    }
    if (out) study_say_counts("optimize", o, &r, oc->wrote, out);
    eeh_study_result_destroy(&r);
    return EEH_OK;
}

const eeh_study_kind study_kind_optimize = {
    .name = "optimize", .report = "report.json", .sections = "[variable] [objective]", .builtin = 1, .locate = 1,
    .parse = study_problem_parse_study, .release = study_problem_release_study, .jobs = NULL, .run = kind_run,
    .check = study_check_optimize};
