/* study/core/overrides.h: override lists, the `set = KEY=VALUE, KEY=VALUE` of a
 * [target NAME] (calibration) or [scenario NAME] (robust design) section.
 *
 * One concept in one place: a study evaluates a design under an override
 * list by applying the design's variables to the base parameters, then the
 * list (so an override wins over a design variable of the same key only if
 * the caller forbids that combination; see the callers' rules). Keys are
 * model keys of the registry (eeh keys); values are the registry's text
 * form in the key's own SI unit (enum names are allowed, e.g.
 * irregularity.kind=none). Not public. */
#ifndef EEH_STUDY_OVERRIDES_H
#define EEH_STUDY_OVERRIDES_H

#include <stddef.h>

#include "eeh/params.h"
#include "eeh/problem.h"
#include "eeh/status.h"

#define STUDY_MAX_OVERRIDES 24
#define STUDY_OVERRIDE_KEY_LEN 64
/* a value may be a file path (irregularity.file), which the registry takes
 * up to EEH_PATH_LEN - 1 characters: a scenario's set = of a CSV in a deep
 * folder was refused "too long value" at 96 */
#define STUDY_OVERRIDE_VALUE_LEN EEH_PATH_LEN

typedef struct study_overrides {
    size_t n;
    char key[STUDY_MAX_OVERRIDES][STUDY_OVERRIDE_KEY_LEN];     /* registry key, e.g. "lever.EI" */
    char value[STUDY_MAX_OVERRIDES][STUDY_OVERRIDE_VALUE_LEN]; /* value text, in the key's unit */
} study_overrides;

/* Parse the value of a `set = ` entry: assignments KEY=VALUE separated by
 * commas (blanks around either are ignored; an empty list is allowed).
 * Every key must be a registry key, at most once per list; every value is
 * checked by applying the whole list to a copy of base and running the
 * cross-key checks (eeh_params_check), so a list that parses can be applied
 * to base without error. Errors are one line:
 *   "FILE:LINE: [section] set = 'TEXT': <what is wrong>"  (EEH_E_INPUT).
 * en may be NULL (then the message starts "FILE: set = 'TEXT'"). */
eeh_status study_overrides_parse(study_overrides *ov, const char *file, const eeh_problem_entry *en,
                                 const char *text, const eeh_params *base, eeh_error *err);

/* Apply the list in order to p (no cross-key check; run eeh_params_check
 * if p differs from the base the list was parsed against). */
eeh_status study_overrides_apply(const study_overrides *ov, eeh_params *p, eeh_error *err);

/* 1 if the list sets key (itself or through an alias: eeh_param_same). */
int study_overrides_has(const study_overrides *ov, const char *key);

/* The list as text, "KEY=VALUE, KEY=VALUE" ("" for an empty list), for
 * reports and messages; truncated to n - 1 characters. */
void study_overrides_format(const study_overrides *ov, char *buf, size_t n);

#endif
