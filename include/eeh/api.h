/* eeh/api.h: the stable entry points of libeeh — opaque handles, keys and
 * text. For programs in other languages (the Python module python/eeh uses
 * only these) and for programs that should keep working with a newer
 * libeeh.so without being recompiled.
 *
 * A problem is an eeh_case: opened from a problem file (or the built-in
 * default), changed key by key through the parameter registry (the same
 * keys, parsing and range checks as problem files and `--set`, listed by
 * `eeh keys`), and run. Results come back as the JSON documents the command
 * line writes (summary.json, report.json, scan.json, pareto.json) as text
 * the caller releases with eeh_free.
 *
 * No struct whose layout depends on the registry or on the summary figures
 * (eeh_params, eeh_summary, eeh_study) crosses this interface, so adding a
 * parameter key or a summary figure changes neither these signatures nor
 * the ABI. The one struct is the caller-owned eeh_error (eeh/status.h):
 * an int status and a fixed EEH_ERROR_LEN-byte message. The design is
 * described in docs/library.md. All functions are re-entrant. One eeh_case
 * serves one call at a time: a call made from another thread while a study
 * or simulation runs on the case fails EEH_E_INPUT "case is busy" and
 * changes nothing (eeh_case_interrupt is the call meant for that moment;
 * eeh_case_destroy then stops the run and the case is freed when it
 * returns). */
#ifndef EEH_API_H
#define EEH_API_H

#include <stddef.h>

#include "eeh/status.h"

#ifdef __cplusplus
extern "C" {
#endif

/* The library version, e.g. "0.1.0" (EEH_VERSION_STRING of eeh/version.h
 * for the headers compiled against). */
const char *eeh_version(void);

/* Release a string returned by this API (NULL is fine). */
void eeh_free(void *p);

typedef struct eeh_case eeh_case;

/* Open a problem file (or a problem by name: eeh_find_problem); problem NULL = the built-in default: the registry's
 * defaults for eeh_case_simulate (as `eeh simulate` without a file), the
 * built-in study problems/fig10b_ei_peak.ini for eeh_case_study (as
 * `eeh optimize` without a file). Errors: "FILE:LINE: ..." (EEH_E_INPUT),
 * EEH_E_IO if the file cannot be read. *out is NULL on failure. */
eeh_status eeh_case_create(eeh_case **out, const char *problem, eeh_error *err);
/* Release the case. While another thread runs a study or simulation on it,
 * that run is interrupted (as eeh_case_interrupt) and frees the case when
 * it returns; c must not be used after this call either way. */
void eeh_case_destroy(eeh_case *c);

/* Set a model parameter by registry key from text ("83.3", "cvode", a
 * path), exactly as `--set key=value`; the assignments apply in order, to
 * simulations and to the base parameters of studies. Study settings
 * ([study], [variable ...], ...) are not keys here. On failure nothing
 * changes and err names the key and what is allowed (EEH_E_INPUT). The
 * checks that involve several keys run when the case is run. A parameter is
 * remembered once: its later assignment (by its key or an alias) replaces
 * the earlier one in the list a study's report gives as problem.set. */
eeh_status eeh_case_set(eeh_case *c, const char *key, const char *value, eeh_error *err);
/* The same with a number (REAL and INT keys; an enum by its index). */
eeh_status eeh_case_set_number(eeh_case *c, const char *key, double value, eeh_error *err);
/* Current value of a model parameter (the simulation's; eeh_case_study
 * starts from the same values for a problem file). */
eeh_status eeh_case_get_number(const eeh_case *c, const char *key, double *value, eeh_error *err);
/* ... as text (as in reports and `eeh keys`); *value to be eeh_free'd. */
eeh_status eeh_case_get(const eeh_case *c, const char *key, char **value, eeh_error *err);
/* Every model parameter as a JSON object {key: value} (numbers as numbers,
 * enums and paths as strings); *json to be eeh_free'd. */
eeh_status eeh_case_params_json(const eeh_case *c, char **json, eeh_error *err);

/* Run the simulation with its companion runs (as `eeh simulate`) and return
 * the summary document (the contents of summary.json) in *json
 * (eeh_free). out_dir NULL = write no file; else DIR/trace.csv and
 * DIR/summary.json are written together (atomically, or none). */
eeh_status eeh_case_simulate(eeh_case *c, const char *out_dir, char **json, eeh_error *err);

/* Run the problem's study: command "optimize", "scan", "pareto" or
 * "calibrate" (as `eeh optimize|scan|pareto|calibrate`), silently, and
 * return its report document (report.json, scan.json, pareto.json or
 * calibration.json) in *json (eeh_free). As on the command line, only
 * "optimize" runs on the built-in problem (a case opened with NULL); the
 * others need a problem file with their sections (EEH_E_INPUT otherwise). Every report
 * file, the history and the journal go to out_dir (existing journal:
 * resume = 1 continues it, else the run starts afresh and replaces it);
 * out_dir NULL = a temporary directory removed afterwards. The problem needs
 * the study sections the command reads (docs/study-format.md).
 * eeh_case_interrupt stops it early, as Ctrl-C stops the command: the
 * result is still EEH_OK with the best-so-far report, whose "interrupted"
 * is true (EEH_E_INTERRUPTED if no design had been evaluated yet, so there
 * is no report); the journal in out_dir lets resume = 1 continue it. */
eeh_status eeh_case_study(eeh_case *c, const char *command, const char *out_dir, int resume, char **json,
                          eeh_error *err);
/* Watch the studies of c as they run (a progress / objective callback, as
 * NLopt and SUNDIALS let a caller watch a solve): after each design of an
 * optimize, scan or pareto study is done, fn gets the number of designs
 * done so far and the best objective so far (NAN: none yet); a non-zero
 * return stops the study as eeh_case_interrupt does (the best-so-far report,
 * "interrupted": true). Called one at a time, possibly from a worker thread
 * of the study, with its lock held: fn must not call into c. Not (yet) for
 * calibrate. fn NULL = none. */
typedef int (*eeh_watch_fn)(void *user, long designs, double best);
void eeh_case_watch(eeh_case *c, eeh_watch_fn fn, void *user);
/* Ask the eeh_case_study running on c (in another thread; or from a signal
 * handler) to stop cleanly at the next evaluation. The one call that may be
 * made on a case while another thread uses it. The request is cleared when
 * that study returns (one made just before it began still stops it). */
void eeh_case_interrupt(eeh_case *c);

/* ---- one run's results as values: no JSON to parse ----
 *
 *     eeh_result *r;
 *     double paf;
 *     if (eeh_case_run(c, &r, &err) == EEH_OK && eeh_result_number(r, "paf", &paf, &err) == EEH_OK)
 *         printf("PAF %g %s, valid %d\n", paf, eeh_result_unit(r, "paf"), eeh_result_valid(r));
 *     eeh_result_destroy(r);
 */
typedef struct eeh_result eeh_result;
/* Run the simulation as eeh_case_simulate does and keep its summary
 * figures and its recorded trace in memory (*out, eeh_result_destroy). */
eeh_status eeh_case_run(eeh_case *c, eeh_result **out, eeh_error *err);
void eeh_result_destroy(eeh_result *r);
/* A summary figure by name (eeh_figures_json lists them): *value in its
 * SI unit, NAN when it does not apply to this run (null in summary.json);
 * EEH_E_INPUT (and *value NAN) for an unknown name. */
eeh_status eeh_result_number(const eeh_result *r, const char *figure, double *value, eeh_error *err);
/* The figure's SI unit ("1" = dimensionless); NULL for an unknown name. */
const char *eeh_result_unit(const eeh_result *r, const char *figure);
/* 1 if the run kept wheel-rail contact in its evaluation window
 * (summary.json "valid"); its warnings (0-based; NULL past the end). */
int eeh_result_valid(const eeh_result *r);
size_t eeh_result_n_warnings(const eeh_result *r);
const char *eeh_result_warning(const eeh_result *r, size_t i);
/* The one-way-estimate note (summary.json "estimate"), or NULL. */
const char *eeh_result_estimate(const eeh_result *r);
/* The evaluation window [s]. */
void eeh_result_window(const eeh_result *r, double *t0, double *t1);
/* The recorded trace: channel 0 is time "t" [s]; names and SI units as in
 * trace.csv; NULL / -1 / 0 for a channel that is not there. */
size_t eeh_result_n_channels(const eeh_result *r);
size_t eeh_result_n_samples(const eeh_result *r);
const char *eeh_result_channel_name(const eeh_result *r, size_t c);
const char *eeh_result_channel_unit(const eeh_result *r, size_t c);
int eeh_result_channel_index(const eeh_result *r, const char *name);
/* Copy up to n samples of channel c into buf; returns how many. */
size_t eeh_result_channel_copy(const eeh_result *r, size_t c, double *buf, size_t n);
/* The summary document (what eeh_case_simulate returns); *json eeh_free'd. */
eeh_status eeh_result_json(const eeh_result *r, char **json, eeh_error *err);

/* The file a problem name stands for (eeh_problem_find of eeh/problem.h:
 * the name as a path, ./problems/NAME[.ini], then $EEH_PROBLEM_PATH or the
 * installed share/eeh/problems), to be eeh_free'd; NULL if no such file
 * (or out of memory). eeh_case_create takes the same names. */
char *eeh_find_problem(const char *name);
/* The problems found by name (`eeh problems --json`): a JSON array of
 * {"name", "path", "about"}; eeh_free it. NULL when out of memory. */
char *eeh_problems_json(void);

/* The parameter registry as JSON text (the `eeh keys --json` array: key,
 * type, unit, default, allowed, min, max, values, doc); eeh_free it. NULL
 * when out of memory. */
char *eeh_keys_json(void);
/* The summary figures as JSON text: [{"name", "unit", "doc"}, ...]. */
char *eeh_figures_json(void);

#ifdef __cplusplus
}
#endif
#endif
