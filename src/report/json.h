/* report/json.h (internal, not installed): the JSON documents eeh writes,
 * as jansson values. Pure: no file system; callers write them atomically
 * (eeh/io.h). Kept out of the public headers so that programs linking
 * libeeh need no jansson headers; they get the documents as text through
 * eeh/api.h (eeh_case_simulate, ...). */
#ifndef EEH_REPORT_JSON_H
#define EEH_REPORT_JSON_H

#include <jansson.h>
#include <stdio.h>

#include "eeh/api.h"
#include "eeh/modes.h"
#include "eeh/params.h"
#include "eeh/report.h"
#include "eeh/sim.h"
#include "eeh/status.h"

/* Flags for json_dump*: doubles round-trip exactly (17 significant digits). */
#define EEH_JSON_FLAGS (JSON_INDENT(2) | JSON_REAL_PRECISION(17))

/* A double as JSON: json_real, or null for NAN/inf. */
json_t *eeh_json_number(double v);
/* {"key": value} of every registry key: numbers as numbers, enums and paths
 * as strings. */
json_t *eeh_params_json(const eeh_params *p);

typedef struct eeh_report_info {
    const char *problem;  /* problem name, or NULL */
    const char *path;     /* problem file, or NULL / "" for the built-in one */
    const char *estimate; /* eeh_problem_estimate_note of the problem run, or NULL (summary documents) */
} eeh_report_info;

/* The fields every eeh document starts with: "tool", "version", "problem"
 * (name, "default" for the built-in one) and "problem_file" (null for the
 * built-in one). Returns 0, or -1 when out of memory. */
int eeh_json_header(json_t *doc, const eeh_report_info *info);

/* The summary document of one run:
 *   {"tool": "eeh", "version": EEH_VERSION, "problem": ..., "problem_file": ...,
 *    "integrator": "newmark", "window": [t0, t1],
 *    "summary": {name: value (null = not applicable)}, "units": {name: unit},
 *    "params": {key: value}}
 * and "estimate": info->estimate when that is not NULL (a one-way run of a
 * problem whose answer is two-way). Returns a new reference (NULL only when out of memory). */
json_t *eeh_summary_json(const eeh_params *p, const eeh_summary *s, const eeh_report_info *info);
/* The `eeh modes` document:
 *   {"tool": "eeh", "version": ..., "problem": ..., "problem_file": ...,
 *    "speed": v, "contact_k": N/m, "point_stiffness": N/m,
 *    "point_stiffness_zimmermann": N/m,
 *    "groups": {"vehicle": [{"label", "f", "note"}...], "track": [...],
 *               "excitation": [...], "lever": [...]},   (every group present, maybe empty)
 *    "units": {"f": "Hz", "speed": "m/s", ...}}
 * f = null where not defined. New reference, NULL only when out of memory. */
json_t *eeh_modes_json(const eeh_modes_report *r, const eeh_report_info *info);
/* The registry as the `eeh keys --json` array: [{"key", "type" (real,
 * integer, enum, path), "unit", "default", "allowed" (text), "min", "max",
 * "min_excluded" (numbers), "values" (enums), "doc", and "aliases":
 * [{"key", "unit", "per_si", "doc"}] for a key that has aliases, e.g.
 * vehicle.speed_kmh under vehicle.speed}]. NULL when out of memory. */
json_t *eeh_keys_doc(void);
/* The summary figures as the `eeh figures --json` array: [{"name", "unit",
 * "doc"}]. NULL when out of memory. */
json_t *eeh_figures_doc(void);
/* The problems found by name (eeh_problem_list): [{"name", "path",
 * "about"}, ...] (`eeh problems --json`, eeh_problems_json); NULL when out
 * of memory. */
json_t *eeh_problems_doc(void);
/* Dump j to fp with EEH_JSON_FLAGS and a final newline. */
eeh_status eeh_json_write(FILE *fp, const json_t *j, eeh_error *err);

#endif
