/* study_test.h: helpers shared by the study tests (header-only). */
#ifndef EEH_STUDY_TEST_H
#define EEH_STUDY_TEST_H

#include <check.h>
#include <math.h>
#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif
#include <jansson.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "eeh/study.h"
#include "io/io_testutil.h"
#include "util/util.h"

/* Write text to EEH_TEST_TMP/name and return the path (static buffer per call site). */
static inline const char *tmp_file(char *path, size_t n, const char *name, const char *text)
{
    mkdir(EEH_TEST_TMP, 0777);
    snprintf(path, n, "%s/%s", EEH_TEST_TMP, name);
    FILE *f = fopen(path, "w");
    ck_assert_ptr_nonnull(f);
    fputs(text, f);
    fclose(f);
    return path;
}

/* The whole file dir/name (io_testutil.h's read_text: malloc'd, free
 * it); fails the test if it cannot be read. */
static inline char *dir_text(const char *dir, const char *name)
{
    char path[600];
    snprintf(path, sizeof path, "%s/%s", dir, name);
    char *s = read_text(path);
    ck_assert_msg(s != NULL, "%s", path);
    return s;
}

static inline void tmp_dir(char *path, size_t n, const char *name)
{
    mkdir(EEH_TEST_TMP, 0777);
    snprintf(path, n, "%s/%s", EEH_TEST_TMP, name);
}

/* Load a study from problem text; fails the test on error. */
static inline void load_text(eeh_study *st, const char *name, const char *text)
{
    char path[512];
    tmp_file(path, sizeof path, name, text);
    eeh_error err = {0};
    ck_assert_msg(eeh_study_load(st, path, &err) == EEH_OK, "%s", err.msg);
}

/* Load expecting an error; returns the message. */
static inline const char *load_error(const char *name, const char *text, eeh_error *err)
{
    char path[512];
    tmp_file(path, sizeof path, name, text);
    eeh_study st;
    memset(err, 0, sizeof *err);
    ck_assert_msg(eeh_study_load(&st, path, err) != EEH_OK, "%s: accepted", name);
    ck_assert_msg(strchr(err->msg, '\n') == NULL, "not one line: %s", err->msg);
    return err->msg;
}

/* A study kind of the struct-level API: eeh_study_optimize, eeh_study_scan
 * or eeh_study_pareto. */
typedef eeh_status (*study_kind_fn)(const eeh_study *st, const eeh_study_options *o, eeh_study_result *r,
                                    eeh_error *err);

/* run_study: the scaffold of a study test. Runs kind on st quietly with the
 * options *o (NULL = none; copied, then quiet = 1 and out_dir set) into the
 * directory EEH_TEST_TMP/OUT (out NULL = no output directory: nothing is
 * written), and fails the test, with the library's message, unless kind
 * returns EEH_OK. dir (512 bytes, may be NULL) receives the directory's path
 * ("" without one). *r is the caller's to free (eeh_study_result_destroy). */
static inline void run_study(study_kind_fn kind, const eeh_study *st, const char *out, const eeh_study_options *o,
                             eeh_study_result *r, char *dir)
{
    char here[512] = "";
    if (out) tmp_dir(here, sizeof here, out);
    eeh_study_options opt = {0};
    if (o) opt = *o;
    opt.quiet = 1;
    opt.out_dir = out ? here : NULL;
    eeh_error err = {0};
    eeh_status rc = kind(st, &opt, r, &err);
    ck_assert_msg(rc == EEH_OK, "%s: %s (%s)", out ? out : st->path, err.msg, eeh_status_name(rc));
    if (dir) snprintf(dir, 512, "%s", here);
}

static inline json_t *load_json(const char *dir, const char *name)
{
    char path[600];
    snprintf(path, sizeof path, "%s/%s", dir, name);
    json_error_t je;
    json_t *j = json_load_file(path, 0, &je);
    ck_assert_msg(j != NULL, "%s: %s", path, je.text);
    return j;
}

/* The facts of one run in a report, dropped so that an interrupted and
 * resumed study can be compared with an uninterrupted one (issue 20, item
 * 9): wall and job times, the backend's busy share, cache hits, companion
 * runs, and the simulated / resumed split (their sum kept, as
 * "simulated_or_resumed"). */
static inline void study_drop_run_facts(json_t *j)
{
    if (json_is_array(j)) {
        size_t i;
        json_t *v;
        json_array_foreach(j, i, v) study_drop_run_facts(v);
        return;
    }
    if (!json_is_object(j)) return;
    static const char *const facts[] = {"wall_time", "job_time", "busy", "cache_hits", "companion_runs"};
    for (size_t k = 0; k < sizeof facts / sizeof *facts; k++) json_object_del(j, facts[k]);
    json_t *sim = json_object_get(j, "simulated"), *res = json_object_get(j, "resumed");
    if (json_is_integer(sim) && json_is_integer(res)) {
        json_object_set_new(j, "simulated_or_resumed", json_integer(json_integer_value(sim) + json_integer_value(res)));
        json_object_del(j, "simulated");
        json_object_del(j, "resumed");
    }
    const char *key;
    json_t *v;
    json_object_foreach(j, key, v) study_drop_run_facts(v);
}

/* DIR/report.json without the run's facts (study_drop_run_facts), as
 * sorted, indented text (malloc'd). */
static inline char *study_report_facts(const char *dir)
{
    json_t *j = load_json(dir, "report.json");
    study_drop_run_facts(j);
    char *s = json_dumps(j, JSON_SORT_KEYS | JSON_INDENT(1) | JSON_REAL_PRECISION(17));
    json_decref(j);
    return s;
}

/* a and b the same text, else a failure showing where they part. */
static inline void study_same_text(const char *what, const char *a, const char *b)
{
    if (!strcmp(a, b)) return;
    size_t i = 0;
    while (a[i] && a[i] == b[i]) i++;
    size_t from = i > 200 ? i - 200 : 0;
    ck_abort_msg("%s differs at byte %zu:\n--- uninterrupted\n%.400s\n--- resumed\n%.400s", what, i, a + from, b + from);
}

#endif
