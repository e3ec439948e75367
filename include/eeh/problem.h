/* eeh/problem.h: problem files and `--set key=value` overrides.
 *
 * A problem file is INI (read with libinih). Model parameters live in
 * sections named after the first part of their registry key:
 *
 *     [vehicle]
 *     speed = 83.33      ; m/s   -> key vehicle.speed
 *
 * Sections that describe a study ([study], [variable KEY], [objective],
 * [constraint NAME], [scan], [pareto], [check]) are not model parameters:
 * the reader keeps their entries, with line numbers, for src/study to
 * interpret, so every error can still name file:line.
 *
 * The complete format is described in docs/problem-format.md. In short:
 * '#' or ';' start a comment (at the start of a line, or after a blank);
 * indentation is ignored; a key may be given once per file; a value is
 * taken verbatim (no quotes); relative paths are relative to the file's
 * directory; after reading, the cross-key checks (eeh_params_check) run. */
#ifndef EEH_PROBLEM_H
#define EEH_PROBLEM_H

#include <stddef.h>
#include "eeh/params.h"
#include "eeh/status.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct eeh_problem_entry {
    char section[96];  /* full section name, e.g. "variable lever.EI" */
    char key[64];
    char value[256];
    int line;          /* 1-based line in the file; 0 for --set */
} eeh_problem_entry;

/* Upper bound on the registry's size (eeh_param_table), for key_line. */
#define EEH_PROBLEM_MAX_KEYS 1024

typedef struct eeh_problem {
    char path[EEH_PATH_LEN];   /* "" for the built-in default problem */
    char name[128];            /* file name without directory and extension; "default" */
    eeh_params params;
    size_t n_extra, cap_extra;
    eeh_problem_entry *extra;  /* study-section entries, in file order */
    char parameter_set[64];    /* [problem] parameter_set = NAME of the file ("" = none; its text: eeh_parameter_set_text) */
    /* Where each model key got its value, by registry index: > 0 the line
     * of the last file read (path), EEH_KEY_FROM_SET (--set), 0 default. */
    int key_line[EEH_PROBLEM_MAX_KEYS];
} eeh_problem;

#define EEH_KEY_FROM_SET (-1)

/* Problem files by name (src/io/problem_find.c; docs/problem-format.md,
 * "Finding a problem by name"). eeh_problem_read, eeh_study_load and
 * eeh_calibration_create accept a name wherever they accept a path: NAME is
 * the file NAME if it exists, else the first of DIR/NAME, DIR/NAME.ini over
 * the directories of eeh_problem_dirs. */
/* The directories searched, in order: "problems" (of the current
 * directory), then every directory of $EEH_PROBLEM_PATH (colon-separated)
 * if set and not empty, else the installed DATADIR/eeh/problems (found
 * next to the running libeeh.so or eeh binary, then the configured
 * install prefix's). Fills at most max entries, returns how many. */
size_t eeh_problem_dirs(char dirs[][EEH_PATH_LEN], size_t max);
/* Resolve a problem name into path (n bytes): 1 if a file was found, else
 * 0 with path = name (the caller's open then fails naming it). */
int eeh_problem_find(const char *name, char *path, size_t n);
/* 1 if name is a bare problem name ("fig10b_ei_peak": no '/', no ".ini"),
 * which an error then calls a problem not found rather than a file. */
int eeh_problem_is_name(const char *name);
/* Every problem found by name (`eeh problems`): the *.ini files of the
 * directories of eeh_problem_dirs and of their subdirectories (name
 * "SUB/NAME"), sorted by name within a directory, a name already found in
 * an earlier directory left out. fn gets the name (what eeh_problem_find
 * takes), the file and the first sentence of its leading comment ("" if
 * none). EEH_E_NOMEM only. */
typedef void (*eeh_problem_list_fn)(void *user, const char *name, const char *path, const char *about);
eeh_status eeh_problem_list(eeh_problem_list_fn fn, void *user, eeh_error *err);

/* One answer per problem file: a problem whose model is one-way
 * ([eeh] coupling = one_way, the fast path its study searches with) but
 * whose study's answer is two-way ([study] confirm = two_way: the reported
 * optimum is the two-way polish). A simulation of it is the one-way
 * estimate, not the problem's answer; this returns the one line that says
 * so (summary.json "estimate", the CLI's stderr note, the Python warning),
 * or NULL when the simulation is the answer's own model. */
const char *eeh_problem_estimate_note(const eeh_problem *pb);

/* Defaults of every parameter, no study sections. */
void eeh_problem_create(eeh_problem *pb);
/* Read a file on top of what pb holds; sets pb->path and pb->name.
 * Errors: "FILE:LINE: ..." (EEH_E_INPUT; EEH_E_IO if it cannot be read).
 * On failure pb is unchanged. */
eeh_status eeh_problem_read(eeh_problem *pb, const char *path, eeh_error *err);
/* The core of eeh_problem_read: parse len bytes of problem text (need not
 * be NUL-terminated; may contain anything). source names the text in
 * messages and gives the directory for relative paths. Does not touch
 * pb->path or pb->name. On failure pb is unchanged. */
eeh_status eeh_problem_parse(eeh_problem *pb, const char *source, const char *text, size_t len, eeh_error *err);
/* Apply "key=value" to a model key (keys of study sections are not allowed
 * here). Errors: "--set KEY=VALUE: ...". On failure pb is unchanged. Run
 * eeh_params_check after the last one. */
eeh_status eeh_problem_set(eeh_problem *pb, const char *assignment, eeh_error *err);
void eeh_problem_destroy(eeh_problem *pb);

/* Give an error raised later from these parameters (building the model,
 * running it) its source: a message "key 'K' ..." for a key set in the file
 * gets "FILE:LINE: " in front, one set by --set gets "--set K=V: ". If K
 * itself is a default, the first other key the message names that came
 * from the file or --set is used; else "FILE: " (nothing for the built-in
 * problem). Messages that do not start with "key '" are left alone (they
 * already name their source, e.g. a CSV file's FILE:LINE). */
void eeh_problem_locate(const eeh_problem *pb, eeh_error *err);
/* The same from its parts (source = file name, "" = none; key_line as in
 * eeh_problem): for holders of a copy of the lines, e.g. eeh_study. */
void eeh_locate_error(const char *source, const int *key_line, const eeh_params *p, eeh_error *err);

#ifdef __cplusplus
}
#endif
#endif
