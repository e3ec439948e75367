/* study/study.h: the study kinds, for the callers (not public): cli/,
 * api/ (and the Python module through it) reach every study through these
 * and name no kind. The table is study.c; a kind is study/core/kind.h. */
#ifndef EEH_STUDY_STUDY_H
#define EEH_STUDY_STUDY_H

#include <stddef.h>
#include <stdio.h>

#include "eeh/study.h"
#include "study/core/backend.h"
#include "study/core/kind.h"

/* The kinds in table order (the command line's order); NULL past the last. */
const eeh_study_kind *eeh_study_kind_at(size_t i);
/* The kind named name ("optimize", ...); NULL if none. */
const eeh_study_kind *eeh_study_kind_find(const char *name);
/* "optimize, scan, pareto, calibrate" (messages). */
void eeh_study_kind_list(char *buf, size_t n);

/* Load kind k's problem (k->parse): path NULL = the built-in problem, refused
 * with one line naming what k needs unless k->builtin. */
eeh_status eeh_study_problem_load(study_problem *pb, const eeh_study_kind *k, const char *path,
                                  const char *const *sets, size_t n_sets, int jobs, eeh_error *err);
void eeh_study_problem_free(study_problem *pb);
/* The problem's own jobs for a runner (study_runner_create). */
study_kind_jobs eeh_study_problem_jobs(const study_problem *pb);

/* Run pb's study (its kind's run: report included); out as eeh_study_kind.run. */
eeh_status eeh_study_run(const study_problem *pb, const eeh_study_options *o, FILE *out, study_outcome *oc,
                         eeh_error *err);

#endif
