/* study/core/internal.h: what the study modules share (not public).
 *
 * engine.c    evaluation of designs: variable transforms, cache, journal,
 *             counters, stop flag, progress line
 * spec.c      study sections -> eeh_study (validation)
 * search.c    the optimisers: algorithm table, phases, starts, codes, Brent (search.h)
 * multistart.c a search over the designs: objective, constraints, starts in
 *             lockstep threads (optimize and pareto)
 * optimize.c  the optimisation study
 * scan.c      grid / Latin hypercube scans
 * pareto.c    epsilon-constraint fronts
 * check.c     `eeh check` of optimize reports
 * reread.c    reading a report back: the problem it came from
 * load.c      a study's problem (file, name, built-in default) and its hash
 * study.c     the table of study kinds (study/study.h, study/core/kind.h)
 * output.c    the result lines of a study command
 * report.c    report files (JSON, Markdown, CSV, plots), one commit group each
 * calibrate.c `eeh calibrate`: [target NAME] sections, the fit, its report
 * overrides.c `set = KEY=VALUE, ...` lists of [target] and [scenario] sections
 *             (overrides.h) */
#ifndef EEH_STUDY_INTERNAL_H
#define EEH_STUDY_INTERNAL_H

#include <pthread.h>
#include <stddef.h>
#include <stdarg.h>
#include <jansson.h>
#include <stdio.h>

#include "eeh/evaluate.h"
#include "eeh/study.h"
#include "study/core/backend.h"
#include "study/core/search.h"
#include "util/util.h"


/* ---- errors of study-section entries (spec.c) ---- */
/* The one-line input error of an entry: "FILE:LINE: [section] key = 'value':
 * <what>" (en NULL: "FILE: <what>"); returns EEH_E_INPUT. Used by every
 * study-section reader (spec.c, scenario.c, calibrate.c). */
eeh_status study_entry_fail(const char *file, const eeh_problem_entry *en, eeh_error *err, const char *fmt, ...)
    __attribute__((format(printf, 4, 5)));
eeh_status study_entry_vfail(const char *file, const eeh_problem_entry *en, eeh_error *err, const char *fmt,
                             va_list ap);

/* Refuse a design variable that cannot change anything with the study's
 * final base parameters (after every --set): eeh.pitch with one harvester
 * or with eeh.positions. Called where optimize, scan and pareto start. */
eeh_status study_vars_effective(const eeh_study *st, eeh_error *err);

/* ---- variable transforms: u in [0, 1] <-> x in the variable's unit ---- */
double study_u_to_x(const eeh_study_var *v, double u); /* rounds integer steps */
double study_x_to_u(const eeh_study_var *v, double x);

/* ---- the engine ---- */
typedef struct study_engine study_engine;

/* Second objective of a Pareto study is stored as an extra constraint
 * figure (index n_con) so the cache keeps it with the point. */
eeh_status study_engine_create(study_engine **out, const eeh_study *st, const eeh_study_options *o,
                               const char *command, const char *figure2, double budget, eeh_error *err);
void study_engine_destroy(study_engine *e);
/* The engine's budget is the exact number of designs of one list known in
 * advance (a scan's), not an estimate: its progress line counts "N of M
 * designs" (the core names no kind: the kind says so after create). */
void study_engine_planned(study_engine *e);
/* A calibration's engine (calibrate.c): a design is its n targets' jobs
 * (STUDY_JOB_TARGET) on the backend of cal's runner; a record holds the
 * fitted values (journal columns t:NAME, the v3 journal's checksums, write
 * errors stop the study), pt.f = cost(cal, fitted) (NAN: the design fails),
 * pt.feasible = every run kept contact and met the [constraint]s. Best =
 * feasible first, then the lower cost. */
typedef struct study_cal_spec {
    study_kind_jobs jobs;                    /* the kind's own jobs (study/core/backend.h): a design's n targets */
    size_t n;                                /* targets, 1..EEH_CAL_MAX_TARGETS */
    const char *name[EEH_CAL_MAX_TARGETS];   /* their names (journal columns; kept by the caller) */
    double (*cost)(const void *own, const double *fitted); /* 1, of jobs.own's fitted values; NAN if not finite */
} study_cal_spec;
eeh_status study_engine_create_cal(study_engine **out, const eeh_study *st, const eeh_study_options *o,
                                   const char *command, const study_cal_spec *cal, eeh_error *err);
/* study_eval_batch with a calibration's fitted values into tv (n x targets,
 * NAN where a design failed or was not evaluated; tv may be NULL). */
int study_eval_fits(study_engine *e, const double *xs, size_t n, eeh_study_point *pts, double *tv);
/* The engine of calibration c (calibrate.c): its targets, its cost; st =
 * the study evaluated (NULL: c's own; the two-way copy for the
 * confirmation). The journal fuzzer reads through it too. */
eeh_status study_cal_engine(study_engine **out, const eeh_calibration *c, const eeh_study *st,
                            const eeh_study_options *o, const char *command, eeh_error *err);
/* The statistic stat (rms, mean, std, max, min, absmax) of column `column`
 * of the measured trace CSV read from f (path names it in messages): why
 * gets one line "PATH:LINE: ..." on an error (calibrate.c; a [target]'s
 * trace = CSV, and the trace fuzzer). */
eeh_status study_cal_trace_stat(FILE *f, const char *path, const char *column, const char *stat, double *out, char *why,
                                size_t nwhy);
/* model runs of the new designs, infeasible designs (new or resumed) */
void study_engine_cal_counts(study_engine *e, long *runs, long *infeasible);
/* every record (journal order = seq order) and its fitted values (n x
 * targets), both malloc'ed (NULL and 0 when out of memory) */
size_t study_engine_cal_all(study_engine *e, eeh_study_point **pts, double **tv);
/* Evaluate the designs xs[0..n) (row-major n x n_var, variables' units,
 * already rounded) into pts[0..n), on the engine's backend (study/core/backend.h;
 * the options' backend, or a pool of [study] threads of the engine's own).
 * A design in the cache or earlier in the list is not simulated again; the
 * new ones are numbered (seq) in list order and journaled in seq order, so
 * the outcome does not depend on the backend or the worker count. One
 * caller at a time per engine. Returns 0 normally, 1 if the study must stop
 * (flag, stop_after, a journal or backend failure: the designs not evaluated
 * have ok = 0, reason "stopped"). */
int study_eval_batch(study_engine *e, const double *xs, size_t n, eeh_study_point *pts);
int study_eval_one(study_engine *e, const double *x, eeh_study_point *pt);
int study_stopped(study_engine *e);
eeh_study_counts study_counts(study_engine *e);
/* EEH_OK, or the error that stopped the study (a journal write failed):
 * a study command checks it before writing its report. */
eeh_status study_engine_error(study_engine *e, eeh_error *err);

/* The journal reader (engine.c), on the bytes of a journal: fills e's cache
 * with every good record. Errors only for a journal of another problem,
 * command, version or column set (EEH_E_INPUT); a bad record is counted and
 * skipped. name is used in messages. */
typedef struct study_journal_scan {
    size_t keep;     /* bytes to keep: the header and every complete line (0 = start afresh) */
    long bad;        /* complete lines skipped (damaged, invalid, design already journaled) */
    long first_bad;  /* line number of the first of them (0 = none) */
    char why[96];    /* what was wrong with it */
    int cut;         /* the last line had no newline (a record cut by a crash): dropped */
    long cut_line;   /* its line number */
} study_journal_scan;
eeh_status study_journal_parse(study_engine *e, const char *name, const char *buf, size_t len, study_journal_scan *js,
                               eeh_error *err);

/* Exclusive lock on a study's output folder (o->out_dir; nothing without
 * one): flock on DIR/.eeh-lock, held from before the journal is opened until
 * the report is written. A second study on the same folder is refused
 * (EEH_E_IO, one line naming the folder and the holder's pid). The file is
 * removed on unlock; after a crash it stays, unlocked, and is reused. Every
 * study command that writes into out_dir holds it around its engines. */
typedef struct study_lock {
    int fd; /* -1 = not held */
    char path[EEH_PATH_LEN + 64];
    char dir[EEH_PATH_LEN + 64];     /* out_dir */
    char created[EEH_PATH_LEN + 64]; /* outermost folder of it that study_lock_out created ("" = none) */
} study_lock;
eeh_status study_lock_out(study_lock *l, const eeh_study_options *o, eeh_error *err);
/* outcome: the study's status; on an error the folders study_lock_out
 * created are removed again if empty (a failing study leaves nothing). */
void study_unlock_out(study_lock *l, eeh_status outcome);
/* A study of one engine (scan, pareto): the out-dir lock, one backend for
 * the study (with its runner's companion store unless the options bring
 * one), run(st, options with that backend, r, err), then release and
 * unlock; on an error r is freed. */
typedef eeh_status (*study_run_fn)(const eeh_study *st, const eeh_study_options *o, eeh_study_result *r,
                                   eeh_error *err);
eeh_status study_run_locked(const eeh_study *st, const eeh_study_options *o, eeh_study_result *r, eeh_error *err,
                            study_run_fn run);

/* The whole of a file (caller frees *data; errno kept on failure). */
eeh_status study_read_file(const char *path, char **data, size_t *n, eeh_error *err);

/* The report reader of `eeh check` (check.c), on the bytes of a
 * report.json: what the check needs, validated (EEH_E_INPUT with a one-line
 * message naming the member otherwise). name is used in messages. */
/* FNV-1a 64 of a problem file's bytes and of the named parameter set it
 * selects (NULL or "" = none): eeh_study.problem_hash before any --set. */
uint64_t study_problem_hash(const void *data, size_t n, const char *parameter_set);

/* A report's problem.set: the --set list in order (eeh_study_options.sets),
 * only when there is one; `eeh check` re-applies it. */
void study_json_sets(json_t *problem, const eeh_study_options *o);
/* Where the problem is, for `eeh check` from any directory (report.c):
 * besides problem.path (as given, relative to where the study ran),
 * problem.from_report (relative to the report's folder dir) and
 * problem.absolute, for a problem file that still resolves. */
void study_problem_where(json_t *problem, const char *dir);

/* Where a study's evaluations ran, from its counts (eeh_study_counts:
 * backend, workers, job_time): the reports' "backend" object {"name":
 * "serial"|"threads"|"mpi", "workers": N, "busy": job_time / (wall_time x
 * workers)}, and the same in words for the Markdown ("2 threads, busy 97 %
 * of the wall time"). A fact of the run: `eeh check` compares none of it. */
json_t *study_backend_json(const eeh_study_counts *c, double wall_time);
void study_backend_text(const eeh_study_counts *c, double wall_time, char *buf, size_t n);

/* Most --set assignments a report's problem.set may hold for `eeh check`. */
#define STUDY_MAX_SETS 64

typedef struct study_report_ref {
    char path[EEH_PATH_LEN];        /* problem.path, as the study was given it ("" = built in) */
    char from_report[EEH_PATH_LEN]; /* problem.from_report: relative to the report's folder ("" = absent) */
    char absolute[EEH_PATH_LEN];    /* problem.absolute ("" = absent) */
    char hash[40];                  /* problem.hash, "fnv1a64:" and 16 hex digits */
    size_t n_sets;                  /* problem.set: the --set list the study ran with */
    char sets[STUDY_MAX_SETS][320];
    size_t n_x;                     /* a design's x (optimum.x, best.x, front[k].x): every member, a finite number */
    char x_key[EEH_STUDY_MAX_VARS][EEH_STUDY_NAME_LEN];
    double x[EEH_STUDY_MAX_VARS];
    char figure[EEH_STUDY_NAME_LEN]; /* the design's objective.figure */
    int has_value;                   /* the design's objective.value is a number (its figure's unit) */
    double value;
} study_report_ref;
eeh_status study_report_read(const char *name, const char *buf, size_t len, study_report_ref *ref, eeh_error *err);
/* Reading a report back (reread.c): the problem a report came from (ref:
 * its problem member), found from any directory (relative to the report,
 * its absolute path, as recorded; the first whose bytes have the report's
 * hash) into found[0..n) ("" = the built-in problem); command names the
 * study in messages. */
eeh_status study_report_problem(const char *report, const study_report_ref *ref, const char *command, char *found,
                                size_t n, eeh_error *err);
/* The parts every kind's `eeh check` shares (reread.c). The problem
 * member of report root (path, hash, from_report, absolute, set) into ref. */
eeh_status study_report_read_problem(const char *name, const json_t *root, study_report_ref *ref, eeh_error *err);
/* A design of the report, pt (named where in messages: "optimum", "best",
 * "front[3]"): its x and objective figure / value into ref's design fields. */
eeh_status study_report_read_point(const char *name, const json_t *pt, const char *where, study_report_ref *ref,
                                   eeh_error *err);
/* The report's study: its problem file found (study_report_problem, into
 * path[0..n), "" = built in), loaded, with the report's --set list. */
eeh_status study_check_study(const char *report_json, const study_report_ref *ref, const char *command, eeh_study *st,
                             char *path, size_t n, eeh_error *err);
/* ref's design x in st's variable order into want (expected: a [check]
 * expected_x overrides), and its objective figure is st's. */
eeh_status study_check_x(const char *report_json, const eeh_study *st, const study_report_ref *ref, const char *where,
                         int expected, double *want, eeh_error *err);
/* Evaluate designs xs[0..n) (n x n_var) of st into pts on an engine of its
 * own (no out_dir: nothing journaled or written; figure2 as study_engine_create). */
eeh_status study_check_eval(const eeh_study *st, const char *command, const char *figure2, const double *xs, size_t n,
                            eeh_study_point *pts, eeh_error *err);
/* The check table: its header, and one row on out (may be NULL); returns
 * 1 if got agrees with expected: side 0 |got - expected| <= tol, side > 0
 * got <= expected + tol, side < 0 got >= expected - tol (both finite). */
void study_check_head(FILE *out);
int study_check_row(FILE *out, const char *what, double expected, double got, double tol, int side);
/* "missing", "a string", "an object", ... of a JSON member for a message */
const char *study_json_kind(const json_t *v);
/* src into dst[0..n), or EEH_E_INPUT "NAME: WHAT is longer than N-1 bytes" */
eeh_status study_report_copy(char *dst, size_t n, const char *src, const char *name, const char *what, eeh_error *err);

/* Every distinct design evaluated, in seq order (caller frees). */
eeh_study_point *study_all_points(study_engine *e, size_t *n);
double study_elapsed(study_engine *e);
long study_engine_seq(study_engine *e); /* evaluations numbered so far (the last seq), the journal's included */
/* The highest seq of the designs answered to the engine's callers so far (a
 * journaled design asked again keeps its seq): the last evaluation of what
 * was asked. After --resume study_engine_seq is the whole journal's, which
 * may hold evaluations asked only later (a report's slices). */
long study_engine_seq_asked(study_engine *e);
const eeh_study *study_engine_study(study_engine *e);
size_t study_engine_ncon(study_engine *e); /* n_con (+1 for a Pareto figure) */

/* Scenarios: the scenario summaries at x (those of the best point if x is
 * it, else evaluated now on the backend, not counted); the bound of a
 * study's companion store. */
eeh_status study_engine_scenarios_at(study_engine *e, const double *x, eeh_summary *per, eeh_error *err);
size_t study_companions_bound(const eeh_study *st);
/* *out = a new array of the n_scen summaries at x (study_engine_scenarios_at) */
eeh_status study_scenarios_new(study_engine *e, const eeh_study *st, const double *x, eeh_summary **out,
                               eeh_error *err);

/* Objective in minimisation form (maximised figures negated). */
static inline double study_F(const eeh_study *st, double f) { return st->maximize ? -f : f; }
/* Normalised constraint violation values g_i <= 0 when satisfied. */
void study_con_values(const eeh_study *st, const eeh_study_point *pt, double *g);
double study_violation(const eeh_study *st, const eeh_study_point *pt);
/* a better than b for the optimum: feasible first, then lower F, then less violation. */
int study_point_better(const eeh_study *st, const eeh_study_point *a, const eeh_study_point *b);

/* `eeh check` of the reports of optimize and calibrate (optimize_check.c,
 * calibrate.c; the check op of study/core/kind.h; scan's and pareto's are
 * in their files). */
eeh_status study_check_optimize(const char *report_json, const char *data, size_t len, json_t *root, FILE *out,
                                int *pass, eeh_error *err);
eeh_status study_check_calibrate(const char *report_json, const char *data, size_t len, json_t *root, FILE *out,
                                 int *pass, eeh_error *err);
/* `eeh check` of a calibration report (root: the parsed calibration.json;
 * problem: its problem file, found by check.c). */
eeh_status study_calibration_check(json_t *root, const char *report_json, const char *problem, FILE *out, int *pass,
                                   eeh_error *err);

/* ---- monotonic clock ---- */
double study_now(void);

/* ---- progress line of a study (the study engine and calibrate) ----
 * On a terminal one line redrawn in place, at most 10 times a second; with
 * --progress (batch jobs, logs) a line every 5 s, the first after the first
 * evaluation, and a last one ("done: " or "stopped: ") when the study ends. */
typedef struct study_progress {
    int mode;    /* 0 none (--quiet, or stderr not a terminal), 1 a line redrawn in place, 2 log lines */
    int shown;   /* a redrawn line is on the terminal */
    double last; /* s, study_now() of the last line */
    long lines;  /* log lines written (mode 2) */
} study_progress;
void study_progress_init(study_progress *p, const eeh_study_options *o);
/* Whether a line is due now (and if so, its time is taken). */
int study_progress_due(study_progress *p);
void study_progress_show(study_progress *p, const char *command, const char *text);
/* Whether the end wants a last line (a batch log that has begun). */
int study_progress_wants_last(const study_progress *p);
/* The end: the last line `text` (NULL: none), then the terminal's line closed. */
void study_progress_end(const study_progress *p, const char *command, int stopped, const char *text);

/* ---- reports ---- */
/* A Markdown table being filled cell by cell (header row first, then the
 * rows, ncols cells each), written through eeh_md_table. Large: allocate
 * it on the heap or once per report function. Cells past the capacity are
 * dropped; a formatted cell is cut at 199 characters. */
#define STUDY_MD_CELLS 1024
typedef struct study_md {
    size_t ncols, n;                  /* columns, cells filled (header included) */
    const char *cell[STUDY_MD_CELLS];
    char text[STUDY_MD_CELLS][200];   /* formatted cells */
} study_md;
void study_md_cell(study_md *t, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
void study_md_str(study_md *t, const char *s); /* a string the caller keeps alive (NULL = empty) */
void study_md_put(FILE *md, const study_md *t);

typedef struct study_slice {
    size_t n;
    double x[65], f[65]; /* variable value, objective (NAN if failed): slice_points (<= 64) and the optimum */
} study_slice;

/* The report files of each command, as one commit group (eeh/io.h); the
 * plots through eeh/report.h. */
eeh_status study_report_optimize(const eeh_study *st, const eeh_study_options *o, const eeh_study_result *r,
                                 const study_slice *slices, const char *const *start_results, eeh_error *err);
eeh_status study_report_scan(const eeh_study *st, const eeh_study_options *o, const eeh_study_result *r,
                             eeh_error *err);
eeh_status study_report_pareto(const eeh_study *st, const eeh_study_options *o, const eeh_study_result *r,
                               eeh_error *err);

/* The error of a study in which no evaluation succeeded (EEH_E_SOLVER, with
 * the first failure's reason): it writes no report. */
eeh_status study_no_success(const eeh_study *st, const eeh_study_result *r, eeh_error *err);

/* Build a search for the optimum (shared by optimize and pareto). */
typedef struct study_search {
    const eeh_study *st;
    int algorithm, local;        /* as in eeh_study; overrides for Pareto sub-problems */
    int use_f2;                  /* optimise the Pareto figure instead of the objective */
    int eps_active;              /* constrain the Pareto figure: sense2 * f2 <= eps */
    double eps;
    int maximize2;
} study_search;

/* Run every start of a search (the starts in lockstep rounds, optimize.c,
 * their designs evaluated in batches on the engine's backend); best is the
 * best point found (by the search's own objective); *best_code (may be
 * NULL) the search_code of the start that found it (FORCED_STOP if
 * stopped). Returns EEH_OK even when stopped; *any is 0 if nothing
 * succeeded. study_search_run_many: ns independent searches together (the
 * ends, the epsilon levels of a Pareto front), best[q], any[q],
 * best_code[q] per search, start_results ns x starts. */
eeh_status study_search_run(study_engine *e, const study_search *s, eeh_study_point *best, int *any,
                            char (*start_results)[96], int *best_code, eeh_error *err);
eeh_status study_search_run_many(study_engine *e, const study_search *s, int ns, eeh_study_point *best, int *any,
                                 char (*start_results)[96], int *best_code, eeh_error *err);

#endif
