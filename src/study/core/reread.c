/* reread.c: reading a report back for `eeh check`: the problem it came
 * from, found from any directory (study_report_problem), and the helpers
 * of the kinds' report readers. */
#define _XOPEN_SOURCE 700 /* realpath */
#include <errno.h>
#include <jansson.h>
#include <math.h>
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


/* ---- the parts every kind's check shares ---- */

eeh_status study_report_read_problem(const char *name, const json_t *root, study_report_ref *ref, eeh_error *err)
{
    json_t *pb = json_object_get(root, "problem");
    const char *path = json_string_value(json_object_get(pb, "path"));
    const char *hash = json_string_value(json_object_get(pb, "hash"));
    const char *rel = json_string_value(json_object_get(pb, "from_report"));
    const char *abs = json_string_value(json_object_get(pb, "absolute"));
    json_t *sets = json_object_get(pb, "set");
    eeh_status s = EEH_OK;
    if (!path || !hash)
        s = eeh_fail(err, EEH_E_INPUT, "%s: problem.%s is %s: expected a string", name, !path ? "path" : "hash",
                     study_json_kind(json_object_get(pb, !path ? "path" : "hash")));
    else if (strncmp(hash, "fnv1a64:", 8) || strlen(hash) != 24 || strspn(hash + 8, "0123456789abcdef") != 16)
        s = eeh_fail(err, EEH_E_INPUT, "%s: problem.hash = '%.40s': expected fnv1a64:<16 hex digits>", name, hash);
    else if (sets && !json_is_array(sets))
        s = eeh_fail(err, EEH_E_INPUT, "%s: problem.set is %s: expected an array of \"KEY=VALUE\" strings (the --set list)",
                     name, study_json_kind(sets));
    else if (json_array_size(sets) > STUDY_MAX_SETS)
        s = eeh_fail(err, EEH_E_INPUT, "%s: problem.set has %zu assignments; at most %d", name, json_array_size(sets),
                     STUDY_MAX_SETS);
    for (size_t k = 0; !s && k < json_array_size(sets); k++) {
        const char *a = json_string_value(json_array_get(sets, k));
        if (!a) s = eeh_fail(err, EEH_E_INPUT, "%s: problem.set[%zu] is %s: expected a \"KEY=VALUE\" string", name, k,
                             study_json_kind(json_array_get(sets, k)));
        else s = study_report_copy(ref->sets[ref->n_sets++], sizeof ref->sets[0], a, name, "an entry of problem.set", err);
    }
    if (!s) s = study_report_copy(ref->path, sizeof ref->path, path, name, "problem.path", err);
    if (!s) s = study_report_copy(ref->hash, sizeof ref->hash, hash, name, "problem.hash", err);
    if (!s && rel) s = study_report_copy(ref->from_report, sizeof ref->from_report, rel, name, "problem.from_report", err);
    if (!s && abs) s = study_report_copy(ref->absolute, sizeof ref->absolute, abs, name, "problem.absolute", err);
    return s;
}

eeh_status study_report_read_point(const char *name, const json_t *pt, const char *where, study_report_ref *ref,
                                   eeh_error *err)
{
    json_t *x = json_object_get(pt, "x");
    json_t *fo = json_object_get(pt, "objective");
    json_t *fig = json_object_get(fo, "figure"), *val = json_object_get(fo, "value");
    ref->n_x = 0;
    if (!json_is_object(pt))
        return eeh_fail(err, EEH_E_INPUT, "%s: %s is %s: expected an object (a design)", name, where, study_json_kind(pt));
    if (!json_is_object(x))
        return eeh_fail(err, EEH_E_INPUT, "%s: %s.x is %s: expected an object of the design variables' values", name,
                        where, study_json_kind(x));
    if (json_object_size(x) > EEH_STUDY_MAX_VARS)
        return eeh_fail(err, EEH_E_INPUT, "%s: %s.x has %zu variables; at most %d", name, where, json_object_size(x),
                        EEH_STUDY_MAX_VARS);
    if (!json_is_string(fig))
        return eeh_fail(err, EEH_E_INPUT, "%s: %s.objective.figure is %s: expected the objective figure's name", name,
                        where, study_json_kind(fig));
    if (val && !json_is_number(val) && !json_is_null(val))
        return eeh_fail(err, EEH_E_INPUT, "%s: %s.objective.value is %s: expected a number", name, where,
                        study_json_kind(val));
    char what[96];
    snprintf(what, sizeof what, "%s.objective.figure", where);
    eeh_status s = study_report_copy(ref->figure, sizeof ref->figure, json_string_value(fig), name, what, err);
    if (s) return s;
    ref->has_value = json_is_number(val);
    ref->value = ref->has_value ? json_number_value(val) : NAN;
    const char *key;
    json_t *v;
    json_object_foreach(x, key, v)
    {
        if (!json_is_number(v) || !isfinite(json_number_value(v)))
            return eeh_fail(err, EEH_E_INPUT, "%s: %s.x.%.64s is %s: expected a number", name, where, key,
                            study_json_kind(v));
        snprintf(what, sizeof what, "a key of %s.x", where);
        if ((s = study_report_copy(ref->x_key[ref->n_x], sizeof ref->x_key[0], key, name, what, err))) return s;
        ref->x[ref->n_x++] = json_number_value(v);
    }
    return EEH_OK;
}

eeh_status study_check_study(const char *report_json, const study_report_ref *ref, const char *command, eeh_study *st,
                             char *path, size_t n, eeh_error *err)
{
    eeh_status s = study_report_problem(report_json, ref, command, path, n, err);
    if (s) return s;
    s = eeh_study_load(st, path[0] ? path : NULL, err);
    for (size_t k = 0; !s && k < ref->n_sets; k++) s = eeh_study_set(st, ref->sets[k], err); /* the report's --set list */
    if (!s && ref->n_sets) s = eeh_study_check_base(st, err);
    if (s) eeh_error_prefix(err, "%s: problem of the report: ", report_json);
    return s;
}

eeh_status study_check_x(const char *report_json, const eeh_study *st, const study_report_ref *ref, const char *where,
                         int expected, double *want, eeh_error *err)
{
    for (size_t i = 0; i < st->n_var; i++) {
        size_t k = 0;
        while (k < ref->n_x && strcmp(ref->x_key[k], st->var[i].key)) k++;
        if (expected && st->has_expected_x[i]) want[i] = st->expected_x[i];
        else if (k < ref->n_x) want[i] = ref->x[k];
        else
            return eeh_fail(err, EEH_E_INPUT, "%s: %s.x has no '%s' (a design variable of %s)", report_json, where,
                            st->var[i].key, st->path[0] ? st->path : "the built-in problem");
    }
    if (strcmp(ref->figure, st->objective))
        return eeh_fail(err, EEH_E_INPUT, "%s: %s.objective.figure = '%s', but the objective of %s is '%s'", report_json,
                        where, ref->figure, st->path[0] ? st->path : "the built-in problem", st->objective);
    return EEH_OK;
}

eeh_status study_check_eval(const eeh_study *st, const char *command, const char *figure2, const double *xs, size_t n,
                            eeh_study_point *pts, eeh_error *err)
{
    eeh_study_options o = {0};
    o.quiet = 1; /* no out_dir: nothing journaled, nothing written */
    study_engine *e;
    eeh_status s = study_engine_create(&e, st, &o, command, figure2, (double)n, err);
    if (s) return s;
    study_eval_batch(e, xs, n, pts);
    s = study_engine_error(e, err);
    study_engine_destroy(e);
    return s;
}

void study_check_head(FILE *out)
{
    if (out) fprintf(out, "  %-28s %-20s %-20s %-12s %s\n", "figure", "expected", "got", "tolerance", "");
}

int study_check_row(FILE *out, const char *what, double expected, double got, double tol, int side)
{
    int fin = isfinite(got) && isfinite(expected);
    int ok = fin && (side > 0 ? got <= expected + tol : side < 0 ? got >= expected - tol : fabs(got - expected) <= tol);
    if (out) {
        char e[40];
        snprintf(e, sizeof e, "%s%.10g", side > 0 ? "<= " : side < 0 ? ">= " : "", expected);
        fprintf(out, "  %-28s %-20s %-20.10g %-12.3g %s\n", what, e, got, tol, ok ? "ok" : "FAIL");
    }
    return ok;
}
