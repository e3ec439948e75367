/* eeh/study.h: studies over the model: optimisation (NLopt), parameter
 * scans, Pareto fronts and re-checks of committed reports.
 *
 * A study is described by the study sections of a problem file (format:
 * docs/study-format.md). eeh_study_from_problem validates them into an
 * eeh_study; the runners below evaluate designs through eeh_evaluate, with
 * a cache (a design vector is never simulated twice in a study), an
 * append-only journal (resume after an interruption) and a report written
 * atomically into a results directory.
 *
 * Design vectors are in the parameters' own SI units; log-scale variables
 * are searched in log space and integer steps are rounded before a design
 * is evaluated, so the cache sees the design actually simulated. */
#ifndef EEH_STUDY_H
#define EEH_STUDY_H

#include <signal.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include "eeh/evaluate.h"
#include "eeh/params.h"
#include "eeh/problem.h"
#include "eeh/sim.h"
#include "eeh/status.h"

#ifdef __cplusplus
extern "C" {
#endif

#define EEH_STUDY_MAX_VARS 16
#define EEH_STUDY_MAX_VALUES 16 /* values of a discrete [variable KEY] values = V1 V2 ... */
#define EEH_STUDY_MAX_CONS 16
#define EEH_STUDY_NAME_LEN 64

typedef struct eeh_study_var {
    char key[EEH_STUDY_NAME_LEN]; /* registry key (REAL or INT) */
    double lower, upper;          /* bounds, in the key's unit */
    int log_scale;                /* 1: searched in log10 space (lower > 0) */
    double step;                  /* key's unit; > 0: values are lower + k step; 0 = continuous */
    double initial;               /* key's unit, first start point */
    int line;                     /* line of the [variable] section header entry */
    int n_values;                 /* > 0: a discrete variable ([variable KEY] values = ..., eeh calibrate
                                     only): one fit per value; lower, upper = the first and last value */
    double values[EEH_STUDY_MAX_VALUES]; /* key's unit, strictly increasing */
} eeh_study_var;

/* How a figure is reduced over a study's scenarios (docs/study-format.md,
 * "Designing for service"). Weights w_j > 0 are normalised to sum 1. */
typedef enum {
    EEH_AGG_MEAN = 0,     /* sum w_j v_j */
    EEH_AGG_MIN = 1,      /* min v_j (weights ignored) */
    EEH_AGG_MAX = 2,      /* max v_j (weights ignored) */
    EEH_AGG_QUANTILE = 3, /* weighted lower quantile: smallest v_(k) (ascending) with sum_{i<=k} w_(i) >= P */
    EEH_AGG_CVAR = 4,     /* mean of the worst fraction A of the weight (worst: lowest for a maximised figure
                             or a min bound, highest otherwise) */
    EEH_AGG_WORST = 5     /* constraints only: the scenario value that violates the bounds most (max for a
                             max bound, min for a min bound; the default) */
} eeh_study_aggregate;

typedef struct eeh_study_con {
    char figure[EEH_STUDY_NAME_LEN]; /* summary figure constrained */
    int has_min, has_max;
    double min, max;                 /* figure's unit */
    int line;
    int aggregate;                   /* eeh_study_aggregate over the scenarios (default EEH_AGG_WORST) */
    double aggregate_p;              /* 1, P of quantile:P or A of cvar:A */
} eeh_study_con;

#define EEH_STUDY_MAX_SCENARIOS 128
#define EEH_STUDY_SCENARIO_SET_LEN 320

/* One operating scenario: the study's base parameters with `set` applied
 * after the design variables (a [scenario NAME] section, or one point of a
 * [scenarios] vary grid). */
typedef struct eeh_study_scenario {
    char name[EEH_STUDY_NAME_LEN];         /* section name, or "g<k>" for grid point k (from 1) */
    char set[EEH_STUDY_SCENARIO_SET_LEN];  /* override list "KEY=VALUE, ..." (registry text, keys' units) */
    double weight;                         /* 1, > 0, relative (normalised over the scenarios) */
    double trains_per_day;                 /* 1/day, this scenario's share of [traffic] (NAN without it) */
    double vary_value[4];                  /* grid point: its value of each vary key (key's unit; NAN if not numeric
                                              or a named scenario) */
    int line;                              /* line of its set / vary entry */
} eeh_study_scenario;

typedef enum { EEH_SCAN_GRID = 0, EEH_SCAN_LHS = 1 } eeh_scan_method;

/* [study] invalid: a design whose run is invalid (eeh_summary_valid: a wheel
 * left the rail in the window) is infeasible (kept, never the optimum while
 * a valid design exists, and the optimiser is steered away as from a failed
 * one), accepted like any other, or a failed evaluation. */
typedef enum { EEH_INVALID_INFEASIBLE = 0, EEH_INVALID_ACCEPT = 1, EEH_INVALID_FAIL = 2 } eeh_study_invalid;

typedef struct eeh_study {
    eeh_params base;             /* model parameters of the problem */
    char path[EEH_PATH_LEN];     /* problem file ("" = built in) */
    char name[128];              /* problem name: results/<name>/ */
    uint64_t problem_hash;       /* FNV-1a 64 of the problem file contents (0 if built in) */

    int algorithm;               /* algorithm of the global phase, an id of the study's algorithm table (its
                                    name: the [study] algorithm value, as in reports), -1 = none */
    int local;                   /* algorithm of the polish (and MLSL's local search), such an id, -1 = none */
    int maxeval;                 /* 1, evaluations per start for the global phase */
    int local_maxeval;           /* 1, evaluations per start for the polish */
    double maxtime;              /* s, wall time of the whole study; 0 = unlimited */
    double xtol_rel;             /* 1, relative tolerance on each variable */
    double ftol_rel;             /* 1, relative tolerance on the objective */
    double local_step;           /* 1, polish initial step as a fraction of each variable's search range */
    double penalty;              /* 1, weight of the constraint penalty for algorithms without constraints */
    uint64_t seed;               /* the algorithms' and the start points' seed */
    int starts;                  /* 1, independent starts (multi-start) */
    int threads;                 /* 1, worker threads for multi-start and scans */
    int slice_points;            /* 1, points of each objective slice through the optimum in the report; 0 = none */
    int confirm;                 /* 1: confirm the optimum two-way (search runs with the problem's eeh.coupling = one_way) */
    int confirm_maxeval;         /* 1, evaluations of the two-way confirmation polish */
    double confirm_step;         /* 1, its first step as a fraction of each variable's search range */
    int invalid;                 /* eeh_study_invalid: what a design whose run lost contact counts as */

    size_t n_var;
    eeh_study_var var[EEH_STUDY_MAX_VARS];

    char objective[EEH_STUDY_NAME_LEN]; /* summary figure */
    int maximize;                       /* 1: maximise, 0: minimise */
    int has_objective;

    size_t n_con;
    eeh_study_con con[EEH_STUDY_MAX_CONS];

    /* Designing for service: every design is evaluated under each scenario
     * and the objective and constraint figures are aggregated over them
     * (n_scen = 0: the base problem alone, as before). */
    size_t n_scen;
    eeh_study_scenario scen[EEH_STUDY_MAX_SCENARIOS];
    int aggregate;               /* eeh_study_aggregate of the objective (and of every other figure) */
    double aggregate_p;          /* 1, its P (quantile) or A (cvar) */
    int nominal;                 /* 1: optimize also optimises the base problem alone and compares ([scenarios] nominal) */
    size_t n_vary;               /* [scenarios] vary: keys of the grid (0 = named scenarios only) */
    char vary_key[4][EEH_STUDY_NAME_LEN];
    double trains_per_day;       /* 1/day, [traffic] trains over the harvester per day (NAN = no [traffic]) */

    int scan_method;             /* eeh_scan_method */
    int scan_points;             /* 1, grid points per variable */
    int scan_samples;            /* 1, Latin hypercube samples */
    int has_scan_ref;            /* 1: [scan] reference given */
    double scan_ref;             /* objective's unit: horizontal reference line on the scan's line plots */
    char scan_ref_label[128];    /* its legend entry ([scan] reference_label; "" = "reference") */
    int has_scan;                /* 1: the problem has a [scan] section; else `eeh scan` runs the default
                                    design and says so (count, estimated time) before running it */

    char objective2[EEH_STUDY_NAME_LEN]; /* second Pareto objective ("" = none) */
    int maximize2;
    int pareto_points;           /* 1, points on the front including its ends */

    int n_targets;               /* [target NAME] sections: a calibration problem (eeh_calibration_create) */

    double x_tol_rel, x_tol_abs; /* `eeh check`: tolerance on each variable (abs in its unit) */
    double f_tol_rel, f_tol_abs; /* `eeh check`: tolerance on the objective (abs in its unit) */
    int has_expected_f;
    double expected_f;           /* [check] expected objective, overrides the report's */
    int has_expected_x[EEH_STUDY_MAX_VARS];
    double expected_x[EEH_STUDY_MAX_VARS];

    int key_line[EEH_PROBLEM_MAX_KEYS]; /* where each base key came from (eeh_problem.key_line; --set = EEH_KEY_FROM_SET) */
} eeh_study;

/* Validate the study sections of a problem into st. Errors are one line:
 * "FILE:LINE: [section] key = value: what is allowed". */
eeh_status eeh_study_from_problem(eeh_study *st, const eeh_problem *pb, eeh_error *err);

/* Apply "key=value" (as `--set`, after the problem file) to the study's
 * base parameters: validated like eeh_problem_set (errors "--set K=V: ...";
 * study-section keys and the study's design variables are refused). The
 * assignment is folded into problem_hash, so a journal or report made
 * without it (or with another value) is not taken for this study's. Run
 * eeh_study_check_base after the last one. On failure st is unchanged. */
eeh_status eeh_study_set(eeh_study *st, const char *assignment, eeh_error *err);
/* The cross-key checks of the base parameters (eeh_params_check), the
 * message located like eeh_study_locate. */
eeh_status eeh_study_check_base(const eeh_study *st, eeh_error *err);
/* Give an error raised from the study's base parameters (building or
 * running the model) its source, "FILE:LINE: " or "--set K=V: "; see
 * eeh_problem_locate. */
void eeh_study_locate(const eeh_study *st, eeh_error *err);

/* Optional replacement of eeh_evaluate (tests and benchmarks). */
typedef eeh_status (*eeh_study_eval_fn)(void *user, const eeh_params *p, eeh_summary *s, eeh_error *err);

/* Where a study's evaluations run (src/study/core/backend.h: the thread pool, MPI). */
typedef struct eeh_study_backend eeh_study_backend;

typedef struct eeh_study_options {
    const char *out_dir;         /* reports and journal go here; NULL = write nothing */
    int resume;                  /* 1: pre-fill the cache from out_dir's journal */
    int quiet;                   /* 1: no progress line even on a terminal */
    volatile sig_atomic_t *stop; /* set to non-zero (e.g. by a SIGINT handler) to stop cleanly; may be NULL */
    long stop_after;             /* > 0: stop once this many new simulations have begun (exact across threads; tests) */
    eeh_study_eval_fn eval;      /* NULL = eeh_evaluate (must be thread-safe: scenarios run concurrently) */
    void *eval_user;
    eeh_companions *companions;  /* companion-run store shared by the study's evaluators; NULL = the study
                                    makes one for its own runs (eeh/evaluate.h) */
    /* The uniform study command options (parsed by the CLI, src/cli/study_args.c). */
    const char *const *sets;     /* --set KEY=VALUE in order, already applied to the study's base (eeh_study_set); for reports */
    size_t n_sets;
    int jobs;                    /* -j N: worker threads, > 0 overrides [study] threads (already in eeh_study.threads); 0 = the problem's */
    int progress;                /* 1: progress as periodic log lines on stderr (every 5 s and at the end),
                                    also when stderr is not a terminal (batch jobs); quiet wins */
    const char *plot_format;     /* plots: "png" (NULL or "" = png), "svg" or "pdf" */
    int plot_paper;              /* plots: 1 = `--style paper` (eeh_plot_style.paper), 0 = screen */
    /* Watch the study as it runs (optimize, scan, pareto; a progress or
     * objective callback, as NLopt and SUNDIALS let a caller watch a solve):
     * called after each design is done, with the count of designs done
     * (simulated + cache hits) and the best objective so far (NAN: none yet);
     * non-zero stops the study cleanly (as *stop). Called with the study's
     * lock held, possibly from a worker thread, one call at a time. NULL = none. */
    int (*watch)(void *user, long designs, double best);
    void *watch_user;
    eeh_study_backend *backend;  /* runs the evaluations; NULL = a pool of [study] threads threads in this
                                    process, made and ended by the study command (src/study/core/backend.h) */
} eeh_study_options;

/* One evaluated design. */
typedef struct eeh_study_point {
    double x[EEH_STUDY_MAX_VARS]; /* variables' units */
    int ok;                       /* 1 = evaluated; 0 = failed (reason) */
    char reason[160];
    double f;                     /* objective figure (NAN if failed) */
    double g[EEH_STUDY_MAX_CONS]; /* constraint figures (NAN if failed) */
    int feasible;                 /* ok and every constraint holds (and valid, unless [study] invalid = accept) */
    int valid;                    /* 1: the run kept wheel-rail contact (eeh_summary_valid); 0 also if failed */
    long seq;                     /* evaluation number in the study (journal order, from 1) */
    eeh_summary summary;          /* every summary figure of the evaluation (all NAN if it failed) */
} eeh_study_point;

typedef struct eeh_study_counts {
    long simulated;   /* new simulations in this run */
    long resumed;     /* designs taken from the journal */
    long cache_hits;  /* evaluations answered by the cache */
    long failed;      /* failed evaluations (new or resumed) */
    long companion_runs; /* no-EEH and PAF-reference runs computed, summed over the workers' stores: once per
                            scenario per study on threads (one shared store); under MPI once per rank that needed it */
    long journal_bad; /* journal records skipped on resume (damaged, invalid, repeated, cut short) */
    char backend[16]; /* where the evaluations ran: "serial", "threads" or "mpi" (src/study/core/backend.h) */
    int workers;      /* evaluations at once there: threads, or MPI ranks running jobs */
    double job_time;  /* s, time the workers spent in evaluations, summed over workers (job_time / (wall_time x
                         workers): how busy they were) */
} eeh_study_counts;

typedef struct eeh_study_result {
    eeh_study_point best;        /* optimum (best feasible; least infeasible if none) */
    int found;                   /* 1 if any evaluation succeeded */
    int interrupted;             /* stopped by the stop flag / stop_after */
    eeh_study_counts counts;
    double wall_time;            /* s, the study's (confirmation and nominal comparison included) */
    size_t n_points;             /* scan points or Pareto front points */
    eeh_study_point *points;     /* scan table, or the non-dominated front (f, f2 in g[n_con]) */
    long pareto_dominated;       /* candidates removed as dominated */
    eeh_study_point end1, end2;  /* Pareto: the single-objective optima */
    int confirmed;               /* 1: best is the two-way confirmation of search_best */
    eeh_study_point search_best; /* optimum of the (one-way) search before the confirmation */
    eeh_study_point confirm_start; /* two-way evaluation at search_best's design */
    eeh_study_counts confirm_counts; /* evaluations of the confirmation (also in counts) */
    double confirm_time;         /* s, wall time of the confirmation (also in wall_time) */
    size_t n_all;                /* every distinct design evaluated (cache contents) */
    eeh_study_point *all;
    long search_evals;           /* optimize: evaluations of the search itself (seq 1..search_evals); later
                                    seqs in `all` are the report's slices */
    long planned;                /* scan: designs planned (n_points when complete) */
    int status_code;             /* why the study stopped, a result code (> 0 success, < 0 failure; the
                                    numbers of NLopt's result codes; eeh_study_status_name): optimize:
                                    the result of the stage that gave the optimum
                                    (the polish, else the global phase; the confirmation if confirmed);
                                    scan and pareto: 1 = every design done, -5 = stopped (FORCED_STOP) */
    /* scenarios (st->n_scen > 0) */
    eeh_summary *scen_best;      /* n_scen: every figure of each scenario at best.x (NULL if not evaluated) */
    int has_nominal;             /* optimize with [scenarios] nominal = yes: the base problem was optimised alone */
    eeh_study_point nominal;     /* that optimum (its f, g: the base problem alone, same search and confirmation) */
    eeh_summary *scen_nominal;   /* n_scen: each scenario at nominal.x */
    eeh_study_point nominal_agg; /* nominal.x over the scenarios: the aggregated objective and constraints */
    eeh_study_point best_at_base; /* best.x on the base problem alone (the design point) */
} eeh_study_result;

/* -1 if x (variable i's unit) sits on variable i's lower bound, +1 on its
 * upper bound, 0 inside: within half a step (stepped variables), else
 * within the search's tolerance on that coordinate (xtol_rel, at least
 * 1e-9 and at most 1 % of the range). An optimum on a bound usually means
 * the bound is too tight: the reports say "widen it". */
int eeh_study_at_bound(const eeh_study *st, size_t i, double x);
/* "lever.ratio = 12 = upper bound: widen it ([variable lever.ratio] upper)"
 * for side = eeh_study_at_bound(...) != 0. */
void eeh_study_bound_text(const eeh_study *st, size_t i, double x, int side, char *buf, size_t n);

/* The name of a status code ("XTOL_REACHED", "FORCED_STOP", ...; "NONE"
 * for 0, "UNKNOWN" for a number that is no code). */
const char *eeh_study_status_name(int code);

/* Frees points and all (r stays valid, empty). The runners below free them
 * themselves when they return an error (the counts are kept). */
void eeh_study_result_destroy(eeh_study_result *r);

eeh_status eeh_study_optimize(const eeh_study *st, const eeh_study_options *o, eeh_study_result *r, eeh_error *err);
eeh_status eeh_study_scan(const eeh_study *st, const eeh_study_options *o, eeh_study_result *r, eeh_error *err);
/* Pareto front between the objective and [pareto] objective2; in each
 * point of r->points the second objective is in g[st->n_con]. */
eeh_status eeh_study_pareto(const eeh_study *st, const eeh_study_options *o, eeh_study_result *r, eeh_error *err);

/* ---- calibration: `eeh calibrate` (docs/calibration-format in docs/study-format.md) ----
 *
 * A calibration fits the problem's [variable KEY] parameters to targets,
 * [target NAME] sections: a summary figure at a setting (`set =` override
 * list), or the location / the extreme value of a figure over one more key
 * (`argmax|argmin|max|min = KEY` over [lower, upper], an inner 1-D search),
 * against a value given or measured (`trace = CSV`: a statistic of one
 * column). The objective is the sum of squared weighted residuals (relative
 * or log); a global search then a local polish ([study] settings), every
 * design cached and journaled; optional two-way confirmation; local
 * sensitivity (finite-difference Jacobian, covariance, correlations,
 * singular values) at the optimum. */

#define EEH_CAL_MAX_TARGETS 32

typedef struct eeh_calibration eeh_calibration; /* the study plus its targets */

/* Load a calibration problem (a problem file with [target NAME] sections).
 * Errors are one line "FILE:LINE: [target NAME] key = value: what is allowed". */
eeh_status eeh_calibration_create(eeh_calibration **out, const char *path, eeh_error *err);
void eeh_calibration_destroy(eeh_calibration *c);
const eeh_study *eeh_calibration_study(const eeh_calibration *c);
size_t eeh_calibration_n_targets(const eeh_calibration *c);
const char *eeh_calibration_target_name(const eeh_calibration *c, size_t i);
double eeh_calibration_target_value(const eeh_calibration *c, size_t i); /* target's unit; NAN if i is out of range */
double eeh_calibration_target_weight(const eeh_calibration *c, size_t i); /* 1 (0: reported, not fitted); NAN if out of range */
/* `--set KEY=VALUE` on the calibration's base parameters, like
 * eeh_study_set (folded into the problem hash; design variables refused),
 * and also refused for a key a target searches (argmax = KEY, ...). A
 * target's own set = list still wins for its runs. Run
 * eeh_calibration_check_base after the last one. */
eeh_status eeh_calibration_set(eeh_calibration *c, const char *assignment, eeh_error *err);
eeh_status eeh_calibration_check_base(const eeh_calibration *c, eeh_error *err);
/* -j N: worker threads (> 0 overrides [study] threads; results do not depend on it). */
void eeh_calibration_set_threads(eeh_calibration *c, int threads);

typedef struct eeh_calibration_fit {
    int ok;                              /* 1: every target evaluated */
    int feasible;                        /* 1: ok, and every run kept wheel-rail contact (unless [study]
                                            invalid = accept) and met every [constraint FIGURE] */
    double x[EEH_STUDY_MAX_VARS];        /* variables' units */
    double cost;                         /* 1, sum of squared weighted residuals */
    double fitted[EEH_CAL_MAX_TARGETS];  /* target's unit (figure, or the KEY's unit for argmax/argmin) */
    double residual[EEH_CAL_MAX_TARGETS];/* 1, weighted residual (its square enters the cost) */
    long seq;                            /* design number in its journal */
} eeh_calibration_fit;

/* One choice of the discrete variables' values ([variable KEY] values =
 * ...): a whole calibration of the continuous variables with the discrete
 * ones held at its values; its report in OUT/KEY=VALUE[,KEY=VALUE]/. */
typedef struct eeh_calibration_choice {
    double x[EEH_STUDY_MAX_VARS]; /* variables' units: the choice's discrete values, its fit's continuous ones */
    int found, feasible, interrupted;
    double cost;                  /* 1, its fit's (NAN if nothing succeeded) */
    long designs;                 /* designs of its search (new and from its journal) */
    char folder[EEH_STUDY_NAME_LEN * 2]; /* KEY=VALUE[,KEY=VALUE]: its sub-folder of the output folder */
} eeh_calibration_choice;

typedef struct eeh_calibration_result {
    int found;                   /* 1 if any design succeeded */
    int interrupted;
    eeh_calibration_fit best;    /* the reported fit (two-way if confirmed) */
    int confirmed;               /* 1: best is the two-way confirmation of search_best */
    eeh_calibration_fit search_best; /* optimum of the search (its coupling) */
    eeh_calibration_fit confirm_start; /* two-way re-evaluation at search_best.x */
    eeh_study_counts counts;     /* designs (simulated = new designs evaluated) */
    long runs;                   /* model evaluations (eeh_evaluate calls) of new designs */
    long confirm_designs;        /* designs of the confirmation (also in counts) */
    long infeasible;             /* designs evaluated whose runs lost contact or broke a [constraint] (new or resumed) */
    double wall_time, confirm_time; /* s */
    /* local sensitivity at search_best (the search's coupling), in u = the
     * fraction of each variable's search range (log10 range for log-scale) */
    int has_sensitivity;
    long sensitivity_at;         /* the evaluation (seq) it was taken at: the fit's (search_best), unless the
                                    differences kept finding better designs (the report says so) */
    double fd_step;              /* 1, finite-difference step in u */
    double jac[EEH_CAL_MAX_TARGETS][EEH_STUDY_MAX_VARS]; /* d residual_i / d u_j */
    double sv[EEH_STUDY_MAX_VARS];                       /* singular values of jac, descending */
    double vt[EEH_STUDY_MAX_VARS][EEH_STUDY_MAX_VARS];   /* vt[k][j]: right singular vector k (unit, u space) */
    int has_cov;                 /* 1 if targets > variables (residual variance estimable) */
    double sigma2;               /* cost / (targets - variables) */
    double cov[EEH_STUDY_MAX_VARS][EEH_STUDY_MAX_VARS];  /* variables' units squared: sigma2 (J^T J)^+ mapped to x */
    double corr[EEH_STUDY_MAX_VARS][EEH_STUDY_MAX_VARS];
    size_t n_all;                /* designs of the search, in journal order (caller frees with the result) */
    eeh_calibration_fit *all;
    /* discrete variables: every choice (caller frees with the result); the
     * fit above is the best one's (feasible first, then the cost), all its
     * designs; counts, runs and times are of every choice */
    size_t n_choices;
    eeh_calibration_choice *choices;
    long choice;                 /* index of the fit's choice (-1: none) */
} eeh_calibration_result;

eeh_status eeh_study_calibrate(const eeh_calibration *c, const eeh_study_options *o, eeh_calibration_result *r,
                               eeh_error *err);
void eeh_calibration_result_destroy(eeh_calibration_result *r);

/* Re-run the problem an optimisation report came from and compare with the
 * [check] tolerances; prints a table to out (may be NULL). *pass = 1 only if
 * every figure holds. An error (unreadable report, changed problem) is not a
 * failed comparison: it returns non-OK. */
eeh_status eeh_study_check(const char *report_json, FILE *out, int *pass, eeh_error *err);

/* Load a problem file and its study (the problem reader plus validation);
 * path NULL = the built-in default problem (paper Fig. 10b: maximise PAF
 * over lever.EI in [1.2e4, 1.31e4] N m^2 with r_l = 10, C_l = 100 N s/m). */
eeh_status eeh_study_load(eeh_study *st, const char *path, eeh_error *err);

#ifdef __cplusplus
}
#endif
#endif
