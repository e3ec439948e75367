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

static inline json_t *load_json(const char *dir, const char *name)
{
    char path[600];
    snprintf(path, sizeof path, "%s/%s", dir, name);
    json_error_t je;
    json_t *j = json_load_file(path, 0, &je);
    ck_assert_msg(j != NULL, "%s: %s", path, je.text);
    return j;
}

#endif
