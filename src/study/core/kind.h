/* study/core/kind.h: a study kind (not public): the ops one row of the kinds
 * table (study.c) holds for each of `eeh optimize|scan|pareto|calibrate`.
 *
 * A kind is its file (optimize.c, scan.c, pareto.c, calibrate.c: the run,
 * its report, its check) and one row of the table; the core (engine,
 * backend, spec, scenario, overrides, output) and every caller (cli/, api/,
 * the Python module through api/) reach a kind only through the table, so
 * every kind is available everywhere and none is named twice.
 *
 * Against the sketch of issue 21 (name, sections, parse, run, report,
 * check): `report` is the report's file name, not an op, because a kind
 * writes its report inside its run (under the output folder's lock, in one
 * commit group, before the lock is released: a separate op could not keep
 * that); what callers need of a finished run is the document's name (the
 * API reads it back) and the result lines (run's `out`). `parse` is a
 * problem loader with the --set list and -j (every rank of an MPI run must
 * build the same problem, so the loader is the one the CLI, the API and
 * the workers share), with `release`; `jobs` is new: the kind's own jobs
 * (calibrate's targets), which the runner and the backends run through
 * their ops without knowing the kind (study/core/backend.h). */
#ifndef EEH_STUDY_KIND_H
#define EEH_STUDY_KIND_H

#include <jansson.h>
#include <stddef.h>
#include <stdio.h>

#include "eeh/study.h"
#include "study/core/backend.h"

typedef struct eeh_study_kind eeh_study_kind;

/* THE PROBLEM of a study command, as every process loads it (parse). */
typedef struct study_problem {
    const eeh_study_kind *kind;
    const eeh_study *st; /* the study its designs are of (the kind's problem's own for calibrate) */
    void *own;           /* the kind's problem: an eeh_study (optimize, scan, pareto) or an eeh_calibration */
} study_problem;

/* What a finished run tells its caller (the CLI's exit code, the API's error). */
typedef struct study_outcome {
    int found;       /* a design was evaluated successfully */
    int interrupted; /* stopped (flag, stop_after): the report is the best so far */
    int wrote;       /* the report document is in the output folder */
} study_outcome;

struct eeh_study_kind {
    const char *name;     /* the command (`eeh NAME`) and the report's "command" member */
    const char *report;   /* the report document it writes into the output folder ("report.json") */
    const char *sections; /* its own problem-file sections, for messages ("[scan]"; "" = none needed) */
    int builtin;          /* 1: runs on the built-in problem without a file (optimize: Fig. 10b) */
    int locate;           /* 1: a run's error from the base parameters gets its source (eeh_study_locate) */
    /* Load the problem file path (NULL = the built-in problem; only with
     * builtin), apply sets[0..n_sets) (`--set`, checked) and jobs (-j N > 0:
     * worker threads) into pb; on an error pb holds nothing. */
    eeh_status (*parse)(study_problem *pb, const char *path, const char *const *sets, size_t n_sets, int jobs,
                        eeh_error *err);
    void (*release)(study_problem *pb);
    const study_job_ops *jobs; /* the kind's own jobs (NULL: its designs are DESIGN / SCENARIO jobs) */
    /* Run the study (o->out_dir: its report and journal) and write its
     * report; out: the result lines of the command line (NULL: none; under
     * o->quiet only a failure's line, on stderr). */
    eeh_status (*run)(const study_problem *pb, const eeh_study_options *o, FILE *out, study_outcome *oc,
                      eeh_error *err);
    /* `eeh check` of a report of this kind: data[0..len) its bytes, root
     * parsed; *pass = the re-run agrees; the table lines on out (may be
     * NULL). NULL: its reports are not checked. */
    eeh_status (*check)(const char *report_json, const char *data, size_t len, json_t *root, FILE *out, int *pass,
                        eeh_error *err);
};

/* The common parse / release of the kinds whose problem is an eeh_study
 * (eeh_study_load, --set, eeh_study_check_base, -j) (study.c). */
eeh_status study_problem_parse_study(study_problem *pb, const char *path, const char *const *sets, size_t n_sets,
                                     int jobs, eeh_error *err);
void study_problem_release_study(study_problem *pb);
/* The result lines the kinds on an eeh_study_result share (output.c):
 * the best design, "WORD: KEY = X UNIT, ...; FIGURE = F (maximised)", its
 * constraints and the bounds it sits on; and the last line, the counts and
 * where the report is (wrote: one was written into o->out_dir), or under
 * o->quiet only a study without a successful evaluation, on stderr. */
void study_say_best(const eeh_study *st, const eeh_study_point *best, const char *word, FILE *out);
void study_say_counts(const char *name, const eeh_study_options *o, const eeh_study_result *r, int wrote, FILE *out);

#endif
