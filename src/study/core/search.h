/* study/search.h: the optimisers of the studies (not public).
 *
 * search.c is the one file that knows how a search is done: the table of
 * algorithms ([study] algorithm / local names, what each needs and
 * tolerates), one phase of a search (an algorithm from a start point in
 * the unit cube u in [0, 1]^n, with its stopping criteria), a start (the
 * global phase then the local polish), the start points and seeds of a
 * multi-start, the result codes and their names, and the 1-D Brent search
 * of the calibration's argmax / max targets. It is the only file that
 * includes NLopt's header or names an NLopt algorithm: a new optimiser is
 * a row of its table (an NLopt one) or a row plus its run function (any
 * other method).
 *
 * Algorithms are named by an id, an index into the table (-1 = none);
 * eeh_study.algorithm and .local hold such ids. */
#ifndef EEH_STUDY_SEARCH_H
#define EEH_STUDY_SEARCH_H

#include <stddef.h>

#include "eeh/status.h"
#include "eeh/study.h"

/* ---- result codes ----
 * Why a phase, a start or a study stopped: > 0 success, < 0 failure. The
 * numbers and names are NLopt's result codes', as the reports have always
 * carried them (report.json status.code and status.name). */
typedef enum search_code {
    SEARCH_FAILURE = -1,
    SEARCH_INVALID_ARGS = -2,
    SEARCH_OUT_OF_MEMORY = -3,
    SEARCH_ROUNDOFF_LIMITED = -4,
    SEARCH_FORCED_STOP = -5, /* stopped by the study (flag, stop_after, a failure an algorithm cannot take) */
    SEARCH_NONE = 0,         /* nothing ran */
    SEARCH_SUCCESS = 1,
    SEARCH_STOPVAL_REACHED = 2,
    SEARCH_FTOL_REACHED = 3,
    SEARCH_XTOL_REACHED = 4,
    SEARCH_MAXEVAL_REACHED = 5,
    SEARCH_MAXTIME_REACHED = 6
} search_code;

/* "XTOL_REACHED", "FORCED_STOP", ..., "NONE" for 0; NULL for a number
 * that is no code. */
const char *search_code_name(int code);

/* ---- the algorithm table ---- */

/* [study] algorithm (local = 0: a global one) or local (local = 1) = name:
 * *id = its id (-1 for "none"). Otherwise returns non-zero and why gets
 * what is wrong and what is allowed ("unknown algorithm; allowed ...",
 * "not compiled into this NLopt build; ...", "not a local derivative-free
 * algorithm; ..."). */
int study_alg_parse(const char *name, int local, int *id, char *why, size_t nwhy);
const char *study_alg_name(int id);     /* "GN_DIRECT_L"; "none" for -1, "?" for a bad id */
int study_alg_default(int local);       /* [study] algorithm / local when not given */
int study_alg_constrained(int id);      /* takes inequality constraints itself */
int study_alg_tolerant(int id);         /* tolerates a finite penalty for a failed evaluation */
int study_alg_needs_local(int id);      /* a global search that runs [study] local inside it (MLSL) */
/* The names a choice allows, in table order, separated by sep, the last
 * one by last (then "none"): local = 1 the local ones, 0 the global ones;
 * constrained = 1 only those that take constraints; listed = 1 only the
 * ones the documentation lists (the rest are accepted). */
void study_alg_list(char *buf, size_t n, int local, int constrained, int listed, const char *sep, const char *last);

/* ---- one phase ---- */

typedef struct search_ctl search_ctl; /* the phase running, handed to its callbacks */
/* Stop the phase from inside a callback: the algorithm returns after this
 * evaluation (its code is then the caller's to set: SEARCH_FORCED_STOP). */
void search_ctl_stop(search_ctl *ctl);

/* What is searched: the objective f (minimised) and m inequality
 * constraints g_i(u) <= 0 over u in [0, 1]^n. */
typedef struct search_fn {
    unsigned n;                                                  /* 1..EEH_STUDY_MAX_VARS */
    double (*f)(search_ctl *ctl, const double *u, void *user);   /* finite (a failure: a finite penalty) */
    unsigned m;                                                  /* constraints (0 = none) */
    void (*g)(search_ctl *ctl, double *res, const double *u, void *user); /* res[0..m) at u */
    void *user;
} search_fn;

typedef struct search_phase {
    int alg;             /* its algorithm (id) */
    int sub;             /* the local search inside a study_alg_needs_local one (id), -1 = none */
    int maxeval;         /* 1, evaluations of the phase (sub: its own, sub_maxeval) */
    int sub_maxeval;
    double ftol_rel;     /* 1, relative tolerance on f (0 = none); the sub's: sub_ftol_rel */
    double sub_ftol_rel;
    const double *step;  /* first step on each coordinate (fraction of the range); NULL = the algorithm's */
} search_phase;

/* Run one phase from u (its end, the algorithm's best, comes back in u):
 * bounds [0, 1]^n; per-coordinate xtol from st's xtol_rel (the variables'
 * first n); the rest of st->maxtime after `elapsed` s; fn's constraints go
 * to the algorithm when it takes them (study_alg_constrained; else the
 * caller folds them into f). Returns the phase's result code. */
int search_phase_run(const eeh_study *st, double elapsed, const search_phase *ph, const search_fn *fn, double *u);

/* ---- a start: the global phase, then the polish ---- */

typedef struct search_start {
    const eeh_study *st;  /* budgets: maxeval (the global phase), local_maxeval (the polish, and the local
                             search inside MLSL), ftol_rel (the polish), local_step (search_polish_step) */
    int global, local;    /* ids (-1 = none); global's inner local search is `local` (study_alg_needs_local) */
    search_fn fn;
    double (*elapsed)(void *user); /* s of the study so far (maxtime); fn.user is passed */
    /* Before a phase (polish = 0 the global one, 1 the polish) with what it
     * runs: the caller sets what the phase changes (tolerance of failures,
     * penalties); non-zero skips the phase. */
    int (*begin)(void *user, const search_phase *ph, int polish);
    /* After the global phase ran, u its end: put the polish's start in u. */
    void (*between)(void *user, double *u);
} search_start;

typedef struct search_outcome {
    int code[2];          /* result of the global phase, the polish (SEARCH_NONE: did not run) */
} search_outcome;

/* Run a start from u (search_start_point). */
void search_start_run(const search_start *s, double *u, search_outcome *out);

/* The polish's first step on each coordinate (a fraction of its range):
 * local_step, at least 0.1 when no global phase precedes it ([study]
 * algorithm = none), at most 0.5. */
double search_polish_step(const eeh_study *st, int after_global);

/* Start k of a multi-start over the first n variables: k = 0 the
 * variables' initial values, else a uniform draw of the generator seeded
 * from (st->seed, k); and the algorithms' own seed for start k (seed + k,
 * on the calling thread), so a start repeats bit for bit whatever runs
 * alongside it. */
void search_start_point(const eeh_study *st, size_t n, int k, double *u);
void search_seed(const eeh_study *st, int k);

/* ---- the 1-D inner search ----
 * Maximise g on [a, b] from x (g(x) = gx known): Brent's method (Brent
 * 1973, "Algorithms for minimization without derivatives", ch. 5,
 * procedure localmin) on -g, to tolerance tol (absolute, in x), at most 100
 * steps. *xb, *gb: the best point seen. An error of g ends it (returned). */
typedef eeh_status (*search_fn1)(void *user, double x, double *g);
eeh_status search_brent_max(search_fn1 g, void *user, double a, double b, double x, double gx, double tol, double *xb,
                            double *gb);

#endif
