/* load.c: loading a study's problem (a problem file, a problem's name or the
 * built-in default) with its hash, and reading a whole file. */
#define _XOPEN_SOURCE 700 /* access */
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "eeh/io.h"
#include "study/core/internal.h"
#include "study/core/kind.h"

/* The built-in default problem: the paper's resonance-peak search (Fig.
 * 10b): r_l = 10, C_l = 100 N s/m, EI over [1.2e4, 1.31e4] N m^2, maximise
 * PAF. It is the bytes of problems/fig10b_ei_peak.ini, embedded by
 * CMakeLists.txt, so its hash is that of the file. */
#include "default_problem.h"

eeh_status study_read_file(const char *path, char **data, size_t *n, eeh_error *err)
{
    FILE *f = fopen(path, "rb");
    if (!f) {
        int en = errno;
        eeh_fail(err, EEH_E_IO, "%s: cannot open: %s", path, strerror(en));
        errno = en;
        return EEH_E_IO;
    }
    size_t cap = 4096, len = 0;
    char *b = malloc(cap);
    size_t k;
    while (b && (k = fread(b + len, 1, cap - len, f)) > 0) {
        len += k;
        if (len == cap) {
            char *nb = realloc(b, cap *= 2);
            if (!nb) free(b);
            b = nb;
        }
    }
    int bad = ferror(f), en = errno;
    fclose(f);
    if (!b) return eeh_fail(err, EEH_E_NOMEM, "out of memory");
    if (bad) {
        free(b);
        eeh_fail(err, EEH_E_IO, "%s: cannot read: %s", path, strerror(en));
        errno = en;
        return EEH_E_IO;
    }
    *data = b, *n = len;
    return EEH_OK;
}

/* The problem hash: the file's bytes, then the text of the named parameter
 * set it selects ([problem] parameter_set), so that editing the set (a
 * rebuilt binary) is a changed problem like editing the file. */
uint64_t study_problem_hash(const void *data, size_t n, const char *parameter_set)
{
    uint64_t h = eeh_fnv1a64(data, n, 0);
    size_t len = 0;
    const char *text = parameter_set && parameter_set[0] ? eeh_parameter_set_text(parameter_set, &len) : NULL;
    return text ? eeh_fnv1a64(text, len, h) : h;
}

eeh_status eeh_study_load(eeh_study *st, const char *name, eeh_error *err)
{
    char found[EEH_PATH_LEN];
    const char *path = name;
    if (name && strlen(name) < sizeof found) { /* a name: problems/NAME.ini, the installed ones */
        eeh_problem_find(name, found, sizeof found);
        path = found;
    }
    eeh_problem pb;
    eeh_problem_create(&pb);
    /* not found: eeh_problem_read says so, as for the model commands */
    if (path && eeh_problem_is_name(name) && access(path, F_OK) != 0) return eeh_problem_read(&pb, name, err);
    eeh_status s = EEH_OK;
    uint64_t h = 0;
    if (path) {
        char *data = NULL;
        size_t n = 0;
        if ((s = study_read_file(path, &data, &n, err))) return s;
        s = eeh_problem_read(&pb, path, err);
        h = study_problem_hash(data, n, pb.parameter_set);
        free(data);
    } else {
        h = study_problem_hash(eeh_default_problem, sizeof eeh_default_problem, NULL);
        s = eeh_problem_parse(&pb, "(built-in problems/fig10b_ei_peak.ini)", (const char *)eeh_default_problem,
                              sizeof eeh_default_problem, err);
    }
    if (s == EEH_OK) s = eeh_study_from_problem(st, &pb, err);
    if (s == EEH_OK) st->problem_hash = h;
    eeh_problem_destroy(&pb);
    return s;
}

/* ---- the problem of a kind on an eeh_study (study/core/kind.h) ---- */

eeh_status study_problem_parse_study(study_problem *pb, const char *path, const char *const *sets, size_t n_sets,
                                     int jobs, eeh_error *err)
{
    eeh_study *st = malloc(sizeof *st);
    if (!st) return eeh_fail(err, EEH_E_NOMEM, "out of memory");
    eeh_status s = eeh_study_load(st, path, err);
    for (size_t k = 0; s == EEH_OK && k < n_sets; k++) s = eeh_study_set(st, sets[k], err);
    if (s == EEH_OK && n_sets) s = eeh_study_check_base(st, err);
    if (s == EEH_OK && jobs > 0) st->threads = jobs;
    if (s) {
        free(st);
        return s;
    }
    pb->st = st, pb->own = st;
    return EEH_OK;
}

void study_problem_release_study(study_problem *pb) { free(pb->own); }
