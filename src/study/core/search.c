/* search.c: the optimisers of the studies (search.h): the algorithm table,
 * one phase, a start (global phase then polish), start points and seeds,
 * result codes, and the 1-D Brent search.
 *
 * Every search runs in the unit cube u in [0, 1]^n (log-scale variables
 * map through log10, integer steps are rounded by the caller's
 * study_u_to_x), so every algorithm sees a well-scaled problem and
 * xtol_rel becomes one absolute tolerance per coordinate.
 *
 * A new optimiser is one row of `algs` below: an NLopt algorithm names its
 * nlopt_algorithm and runs through run_nlopt; any other method gives its
 * own run function (search_runner: minimise fn over [0, 1]^n from u with
 * the phase's budget, honour search_ctl_stop, return a search_code). */
#include <math.h>
#include <nlopt.h>
#include <stdio.h>
#include <string.h>

#include "eeh/irregularity.h"
#include "study/core/internal.h"
#include "study/core/search.h"

/* ---- result codes (NLopt's numbers and names) ---- */

const char *search_code_name(int code)
{
    if (code == SEARCH_NONE) return "NONE";
    return nlopt_result_to_string((nlopt_result)code);
}

/* ---- the table ---- */

struct search_ctl {
    nlopt_opt opt;        /* the NLopt run in progress (NULL for another method) */
    int stop;             /* search_ctl_stop was called */
    const search_fn *fn;
};

void search_ctl_stop(search_ctl *ctl)
{
    ctl->stop = 1;
    if (ctl->opt) nlopt_force_stop(ctl->opt);
}

typedef struct search_alg search_alg;
/* Minimise ctl->fn from u (its end comes back in u) with the phase's
 * budget and the tolerances xtol (per coordinate) and maxtime (s, 0 = no
 * limit); the result code. */
typedef int (*search_runner)(const search_alg *a, const search_phase *ph, search_ctl *ctl, const double *xtol,
                             double maxtime, double *u);

#define F_LOCAL 1        /* a local search ([study] local); else a global one ([study] algorithm) */
#define F_CONSTRAINED 2  /* takes inequality constraints */
#define F_TOLERANT 4     /* a finite penalty for a failed evaluation does not derail it */
#define F_NEEDS_LOCAL 8  /* runs the [study] local search inside it (MLSL) */
#define F_LISTED 16      /* in the documentation's list (docs/study-format.md); the others are accepted too */

struct search_alg {
    const char *name;    /* [study] algorithm / local value, as in reports */
    int flags;
    int nlopt;           /* nlopt_algorithm, -1 = not NLopt */
    search_runner run;
};

static int run_nlopt(const search_alg *a, const search_phase *ph, search_ctl *ctl, const double *xtol,
                     double maxtime, double *u);

/* Order: the lists of allowed values follow it. All derivative-free. */
static const search_alg algs[] = {
    {"GN_DIRECT_L", F_TOLERANT | F_LISTED, NLOPT_GN_DIRECT_L, run_nlopt},
    {"GN_DIRECT", F_TOLERANT | F_LISTED, NLOPT_GN_DIRECT, run_nlopt},
    {"GN_DIRECT_L_RAND", F_TOLERANT | F_LISTED, NLOPT_GN_DIRECT_L_RAND, run_nlopt},
    {"GN_ORIG_DIRECT", F_CONSTRAINED | F_TOLERANT | F_LISTED, NLOPT_GN_ORIG_DIRECT, run_nlopt},
    {"GN_ORIG_DIRECT_L", F_CONSTRAINED | F_TOLERANT | F_LISTED, NLOPT_GN_ORIG_DIRECT_L, run_nlopt},
    {"GN_CRS2_LM", F_TOLERANT | F_LISTED, NLOPT_GN_CRS2_LM, run_nlopt},
    {"GN_MLSL_LDS", F_NEEDS_LOCAL | F_LISTED, NLOPT_GN_MLSL_LDS, run_nlopt},
    {"GN_MLSL", F_NEEDS_LOCAL | F_LISTED, NLOPT_GN_MLSL, run_nlopt},
    {"GN_ISRES", F_CONSTRAINED | F_TOLERANT | F_LISTED, NLOPT_GN_ISRES, run_nlopt},
    {"GN_ESCH", F_TOLERANT | F_LISTED, NLOPT_GN_ESCH, run_nlopt}, /* ISRES, CRS2, ESCH: NLopt's population size */
    {"GN_DIRECT_NOSCAL", F_TOLERANT, NLOPT_GN_DIRECT_NOSCAL, run_nlopt},
    {"GN_DIRECT_L_NOSCAL", F_TOLERANT, NLOPT_GN_DIRECT_L_NOSCAL, run_nlopt},
    {"GN_DIRECT_L_RAND_NOSCAL", F_TOLERANT, NLOPT_GN_DIRECT_L_RAND_NOSCAL, run_nlopt},
    {"GN_AGS", 0, NLOPT_GN_AGS, run_nlopt}, /* only in an NLopt built with C++ (Debian's is not) */
    {"LN_BOBYQA", F_LOCAL | F_LISTED, NLOPT_LN_BOBYQA, run_nlopt},
    {"LN_COBYLA", F_LOCAL | F_CONSTRAINED | F_LISTED, NLOPT_LN_COBYLA, run_nlopt},
    {"LN_SBPLX", F_LOCAL | F_TOLERANT | F_LISTED, NLOPT_LN_SBPLX, run_nlopt},
    {"LN_NELDERMEAD", F_LOCAL | F_TOLERANT | F_LISTED, NLOPT_LN_NELDERMEAD, run_nlopt},
    {"LN_PRAXIS", F_LOCAL | F_LISTED, NLOPT_LN_PRAXIS, run_nlopt},
    {"LN_NEWUOA_BOUND", F_LOCAL | F_LISTED, NLOPT_LN_NEWUOA_BOUND, run_nlopt},
    {"LN_NEWUOA", F_LOCAL, NLOPT_LN_NEWUOA, run_nlopt},
};
#define N_ALGS ((int)(sizeof algs / sizeof *algs))

static int alg_find(const char *name)
{
    for (int i = 0; i < N_ALGS; i++)
        if (!strcmp(algs[i].name, name)) return i;
    return -1;
}

static const search_alg *alg_of(int id) { return id >= 0 && id < N_ALGS ? &algs[id] : NULL; }
static int has(int id, int flag) { return alg_of(id) && (alg_of(id)->flags & flag); }

const char *study_alg_name(int id)
{
    if (id < 0) return "none";
    return alg_of(id) ? alg_of(id)->name : "?";
}

int study_alg_default(int local) { return alg_find(local ? "LN_BOBYQA" : "GN_DIRECT_L"); }
int study_alg_constrained(int id) { return has(id, F_CONSTRAINED); }
int study_alg_tolerant(int id) { return has(id, F_TOLERANT); }
int study_alg_needs_local(int id) { return has(id, F_NEEDS_LOCAL); }

void study_alg_list(char *buf, size_t n, int local, int constrained, int listed, const char *sep, const char *last)
{
    size_t k = 0;
    if (n) buf[0] = 0;
    for (int i = 0; i < N_ALGS && k < n; i++) {
        const search_alg *a = &algs[i];
        if (!(a->flags & F_LOCAL) != !local || (constrained && !(a->flags & F_CONSTRAINED)) ||
            (listed && !(a->flags & F_LISTED)))
            continue;
        int w = snprintf(buf + k, n - k, "%s%s", k ? sep : "", a->name);
        if (w > 0) k += (size_t)w;
    }
    if (k < n) snprintf(buf + k, n - k, "%snone", k ? last : "");
}

static int compiled(const search_alg *a)
{
    return a->nlopt < 0 || !strstr(nlopt_algorithm_name((nlopt_algorithm)a->nlopt), "NOT COMPILED");
}

int study_alg_parse(const char *name, int local, int *id, char *why, size_t nwhy)
{
    if (!strcmp(name, "none")) {
        *id = -1;
        return 0;
    }
    char allowed[400];
    study_alg_list(allowed, sizeof allowed, local, 0, 1, ", ", " or ");
    int found = alg_find(name);
    if (found < 0) {
        /* an NLopt algorithm the table does not take (gradient-based, AUGLAG, ...) */
        int a = (int)nlopt_algorithm_from_string(name);
        if (a < 0 || a >= NLOPT_NUM_ALGORITHMS) {
            snprintf(why, nwhy, "unknown algorithm; allowed %s", allowed);
            return 1;
        }
        if (strstr(nlopt_algorithm_name((nlopt_algorithm)a), "NOT COMPILED")) {
            snprintf(why, nwhy, "not compiled into this NLopt build; allowed %s", allowed);
            return 1;
        }
        snprintf(why, nwhy, "not a %s derivative-free algorithm; allowed %s", local ? "local" : "global", allowed);
        return 1;
    }
    if (!compiled(&algs[found])) {
        snprintf(why, nwhy, "not compiled into this NLopt build; allowed %s", allowed);
        return 1;
    }
    if (!(algs[found].flags & F_LOCAL) != !local) {
        snprintf(why, nwhy, "not a %s derivative-free algorithm; allowed %s", local ? "local" : "global", allowed);
        return 1;
    }
    *id = found;
    return 0;
}

/* ---- one phase ---- */

/* per-coordinate absolute tolerance in u from xtol_rel */
static void xtol_of(const eeh_study *st, unsigned n, double *tol)
{
    for (unsigned i = 0; i < n; i++) {
        const eeh_study_var *v = &st->var[i];
        if (v->log_scale)
            tol[i] = st->xtol_rel / log(10.0) / (log10(v->upper) - log10(v->lower));
        else
            tol[i] = st->xtol_rel * fmax(fabs(v->lower), fabs(v->upper)) / (v->upper - v->lower);
    }
}

static double nlopt_f(unsigned n, const double *u, double *grad, void *data)
{
    (void)n, (void)grad;
    search_ctl *c = data;
    return c->fn->f(c, u, c->fn->user);
}

static void nlopt_g(unsigned m, double *res, unsigned n, const double *u, double *grad, void *data)
{
    (void)m, (void)n, (void)grad;
    search_ctl *c = data;
    c->fn->g(c, res, u, c->fn->user);
}

/* bounds [0, 1]^n, xtol, ftol_rel, maxeval, maxtime */
static void nlopt_common(nlopt_opt opt, const double *xtol, int maxeval, double ftol_rel, double maxtime)
{
    nlopt_set_lower_bounds1(opt, 0.0);
    nlopt_set_upper_bounds1(opt, 1.0);
    nlopt_set_xtol_abs(opt, xtol); /* also avoids the MLSL/AUGLAG crash of NLopt 2.7.1 */
    nlopt_set_ftol_rel(opt, ftol_rel);
    nlopt_set_maxeval(opt, maxeval);
    if (maxtime > 0) nlopt_set_maxtime(opt, maxtime);
}

static int run_nlopt(const search_alg *a, const search_phase *ph, search_ctl *ctl, const double *xtol,
                     double maxtime, double *u)
{
    const search_fn *fn = ctl->fn;
    nlopt_opt opt = nlopt_create((nlopt_algorithm)a->nlopt, fn->n);
    if (!opt) return SEARCH_OUT_OF_MEMORY;
    nlopt_common(opt, xtol, ph->maxeval, ph->ftol_rel, maxtime);
    const search_alg *sub = alg_of(ph->sub);
    if (sub && sub->nlopt >= 0) {
        nlopt_opt lo = nlopt_create((nlopt_algorithm)sub->nlopt, fn->n);
        nlopt_common(lo, xtol, ph->sub_maxeval, ph->sub_ftol_rel, maxtime);
        nlopt_set_local_optimizer(opt, lo);
        nlopt_destroy(lo);
    }
    if (ph->step) nlopt_set_initial_step(opt, ph->step);
    if (fn->m > 0 && (a->flags & F_CONSTRAINED)) {
        double tol[2 * EEH_STUDY_MAX_CONS + 1];
        for (unsigned i = 0; i < fn->m; i++) tol[i] = 1e-9;
        nlopt_add_inequality_mconstraint(opt, fn->m, nlopt_g, ctl, tol);
    }
    nlopt_set_min_objective(opt, nlopt_f, ctl);
    ctl->opt = opt;
    double f;
    nlopt_result res = nlopt_optimize(opt, u, &f);
    ctl->opt = NULL;
    nlopt_destroy(opt);
    return (int)res;
}

int search_phase_run(const eeh_study *st, double elapsed, const search_phase *ph, const search_fn *fn, double *u)
{
    const search_alg *a = alg_of(ph->alg);
    if (!a || fn->n < 1 || fn->n > EEH_STUDY_MAX_VARS || fn->m > 2 * EEH_STUDY_MAX_CONS + 1) return SEARCH_INVALID_ARGS;
    double xtol[EEH_STUDY_MAX_VARS];
    xtol_of(st, fn->n, xtol);
    search_ctl ctl = {NULL, 0, fn};
    return a->run(a, ph, &ctl, xtol, st->maxtime > 0 ? fmax(1e-3, st->maxtime - elapsed) : 0, u);
}

/* ---- a start ---- */

double search_polish_step(const eeh_study *st, int after_global)
{
    return fmin(after_global ? st->local_step : fmax(st->local_step, 0.1), 0.5);
}

void search_start_run(const search_start *s, double *u, search_outcome *out)
{
    const eeh_study *st = s->st;
    void *user = s->fn.user;
    out->code[0] = out->code[1] = SEARCH_NONE;
    if (s->global >= 0) {
        /* ftol would end a global search on a plateau */
        search_phase g = {s->global, study_alg_needs_local(s->global) ? s->local : -1, st->maxeval,
                          st->local_maxeval, 0.0, st->ftol_rel, NULL};
        if (!s->begin || !s->begin(user, &g, 0)) {
            out->code[0] = search_phase_run(st, s->elapsed(user), &g, &s->fn, u);
            if (s->between) s->between(user, u);
        }
    }
    if (s->local >= 0) {
        double step[EEH_STUDY_MAX_VARS];
        for (unsigned i = 0; i < s->fn.n; i++) step[i] = search_polish_step(st, s->global >= 0);
        search_phase p = {s->local, -1, st->local_maxeval, 0, st->ftol_rel, 0.0, step};
        if (!s->begin || !s->begin(user, &p, 1)) out->code[1] = search_phase_run(st, s->elapsed(user), &p, &s->fn, u);
    }
}

/* ---- multi-start ---- */

void search_start_point(const eeh_study *st, size_t n, int k, double *u)
{
    if (k == 0) {
        for (size_t i = 0; i < n; i++) u[i] = study_x_to_u(&st->var[i], st->var[i].initial);
        return;
    }
    eeh_rng rng;
    eeh_rng_seed(&rng, st->seed * 1000003ULL + (uint64_t)k);
    for (size_t i = 0; i < n; i++) u[i] = eeh_rng_uniform(&rng);
}

void search_seed(const eeh_study *st, int k) { nlopt_srand((unsigned long)(st->seed + (uint64_t)k)); }

/* ---- Brent ---- */

eeh_status search_brent_max(search_fn1 g, void *user, double a, double b, double x, double gx, double tol, double *xb,
                            double *gb)
{
    const double cg = 0.5 * (3.0 - sqrt(5.0)), eps = 1e-10;
    double w = x, v = x, fx = -gx, fw = fx, fv = fx, d = 0, e = 0;
    for (int it = 0; it < 100; it++) {
        double m = 0.5 * (a + b), tol1 = eps * fabs(x) + tol / 3.0, t2 = 2.0 * tol1;
        if (fabs(x - m) <= t2 - 0.5 * (b - a)) break;
        double p = 0, q = 0, r = 0;
        if (fabs(e) > tol1) {
            r = (x - w) * (fx - fv);
            q = (x - v) * (fx - fw);
            p = (x - v) * q - (x - w) * r;
            q = 2.0 * (q - r);
            if (q > 0) p = -p;
            else q = -q;
            r = e;
            e = d;
        }
        if (fabs(p) < fabs(0.5 * q * r) && p > q * (a - x) && p < q * (b - x)) {
            d = p / q; /* parabolic step */
            double u = x + d;
            if (u - a < t2 || b - u < t2) d = x < m ? tol1 : -tol1;
        } else {
            e = (x < m ? b : a) - x; /* golden section */
            d = cg * e;
        }
        double u = x + (fabs(d) >= tol1 ? d : d > 0 ? tol1 : -tol1), gu;
        eeh_status rs = g(user, u, &gu);
        if (rs) return rs;
        double fu = -gu;
        if (fu <= fx) {
            if (u < x) b = x;
            else a = x;
            v = w, fv = fw, w = x, fw = fx, x = u, fx = fu;
        } else {
            if (u < x) a = u;
            else b = u;
            if (fu <= fw || w == x) v = w, fv = fw, w = u, fw = fu;
            else if (fu <= fv || v == x || v == w) v = u, fv = fu;
        }
    }
    *xb = x, *gb = -fx;
    return EEH_OK;
}
