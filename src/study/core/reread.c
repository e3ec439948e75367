/* reread.c: reading a report back for `eeh check`: the problem it came
 * from, found from any directory (study_report_problem), and the helpers
 * of the kinds' report readers. */
#define _XOPEN_SOURCE 700 /* realpath */
#include <errno.h>
#include <jansson.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "study/core/internal.h"

/* optimum.x.KEY as text for a message: "missing", "a string", ... */
const char *study_json_kind(const json_t *v)
{
    if (!v) return "missing";
    switch (json_typeof(v)) {
    case JSON_OBJECT: return "an object";
    case JSON_ARRAY: return "an array";
    case JSON_STRING: return "a string";
    case JSON_TRUE:
    case JSON_FALSE: return "a boolean";
    case JSON_NULL: return "null";
    default: return "a number";
    }
}

eeh_status study_report_copy(char *dst, size_t n, const char *src, const char *name, const char *what, eeh_error *err)
{
    if (strlen(src) >= n) return eeh_fail(err, EEH_E_INPUT, "%s: %s is longer than %zu bytes", name, what, n - 1);
    memcpy(dst, src, strlen(src) + 1);
    return EEH_OK;
}

/* study_problem_hash of a candidate problem file's bytes (its parameter
 * set read from the text; a text that does not parse hashes as its bytes) */
static uint64_t candidate_hash(const char *source, const char *data, size_t len)
{
    eeh_problem *pb = malloc(sizeof *pb);
    char set[sizeof pb->parameter_set] = "";
    if (pb) {
        eeh_problem_create(pb);
        eeh_error e2 = {0};
        if (eeh_problem_parse(pb, source, data, len, &e2) == EEH_OK) snprintf(set, sizeof set, "%s", pb->parameter_set);
        eeh_problem_destroy(pb);
        free(pb);
    }
    return study_problem_hash(data, len, set);
}

/* dirname of a path into out ("." if none) */
static void dir_of(const char *path, char *out, size_t n)
{
    const char *sl = strrchr(path, '/');
    if (!sl) snprintf(out, n, ".");
    else if (sl == path) snprintf(out, n, "/");
    else snprintf(out, n, "%.*s", (int)(sl - path), path);
}

/* The problem a report came from, found from any directory: relative to
 * the report (from_report), its absolute path, the path as recorded
 * (relative to where the study ran), and, for reports without the first
 * two (older ones), that path relative to each folder above the report.
 * The first candidate whose bytes have the report's hash wins; one that
 * exists with another hash is "changed"; none is "not found". */
eeh_status study_report_problem(const char *report, const study_report_ref *ref, const char *command, char *found,
                                size_t n, eeh_error *err)
{
    if (!ref->path[0]) {
        found[0] = '\0'; /* the built-in problem */
        return EEH_OK;
    }
    char dir[EEH_PATH_LEN], cand[8 + 64][EEH_PATH_LEN * 2];
    size_t nc = 0;
    dir_of(report, dir, sizeof dir);
    if (ref->from_report[0]) {
        if (ref->from_report[0] == '/') snprintf(cand[nc++], sizeof cand[0], "%s", ref->from_report);
        else snprintf(cand[nc++], sizeof cand[0], "%s/%s", dir, ref->from_report);
    }
    if (ref->absolute[0]) snprintf(cand[nc++], sizeof cand[0], "%s", ref->absolute);
    snprintf(cand[nc++], sizeof cand[0], "%s", ref->path);
    if (ref->path[0] != '/') {
        char *up = realpath(dir, NULL);
        for (char *e = up; e && nc < sizeof cand / sizeof cand[0];) {
            snprintf(cand[nc++], sizeof cand[0], "%s/%s", e[1] ? e : "", ref->path);
            char *sl = strrchr(e, '/');
            if (!sl || sl == e) {
                if (e[1]) snprintf(cand[nc++], sizeof cand[0], "/%s", ref->path);
                break;
            }
            *sl = '\0';
        }
        free(up);
    }
    const char *changed = NULL;
    char now[40] = "";
    for (size_t i = 0; i < nc; i++) {
        char *data = NULL;
        size_t len = 0;
        eeh_error e2 = {0};
        if (study_read_file(cand[i], &data, &len, &e2)) continue;
        char h[40];
        uint64_t hv = candidate_hash(cand[i], data, len);
        for (size_t k = 0; k < ref->n_sets; k++) hv = eeh_fnv1a64(ref->sets[k], strlen(ref->sets[k]) + 1, hv); /* as eeh_study_set */
        snprintf(h, sizeof h, "fnv1a64:%016llx", (unsigned long long)hv);
        free(data);
        if (!strcmp(h, ref->hash)) {
            if (strlen(cand[i]) >= n) return eeh_fail(err, EEH_E_INPUT, "%s: problem path too long", report);
            memcpy(found, cand[i], strlen(cand[i]) + 1);
            return EEH_OK;
        }
        if (!changed) changed = cand[i], snprintf(now, sizeof now, "%s", h);
    }
    if (changed)
        return eeh_fail(err, EEH_E_INPUT, "%s: problem %s changed since the report (hash %s, report %s); re-run `eeh %s`",
                        report, changed, now, ref->hash, command);
    return eeh_fail(err, EEH_E_INPUT, "%s: problem file '%s' not found (looked relative to the report, at its absolute path, "
                    "and from here)", report, ref->from_report[0] ? ref->from_report : ref->path);
}

