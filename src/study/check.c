/* check.c: `eeh check` of the reports of optimize and calibrate: read a
 * report back, find the problem it came from, re-run it and compare. */
#define _XOPEN_SOURCE 700 /* realpath */
#include <errno.h>
#include <jansson.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "study/internal.h"


/* ---- eeh check ---- */

/* optimum.x.KEY as text for a message: "missing", "a string", ... */
static const char *jkind(const json_t *v)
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

static eeh_status copy_str(char *dst, size_t n, const char *src, const char *name, const char *what, eeh_error *err)
{
    if (strlen(src) >= n) return eeh_fail(err, EEH_E_INPUT, "%s: %s is longer than %zu bytes", name, what, n - 1);
    memcpy(dst, src, strlen(src) + 1);
    return EEH_OK;
}

eeh_status study_report_read(const char *name, const char *buf, size_t len, study_report_ref *ref, eeh_error *err)
{
    memset(ref, 0, sizeof *ref);
    json_error_t je;
    json_t *root = json_loadb(buf, len, 0, &je);
    if (!root)
        return eeh_fail(err, EEH_E_INPUT, "%s:%d: cannot read report: not JSON: %s (column %d)", name, je.line, je.text,
                        je.column);
    eeh_status s = EEH_OK;
    const char *cmd = json_string_value(json_object_get(root, "command"));
    json_t *pb = json_object_get(root, "problem");
    const char *path = json_string_value(json_object_get(pb, "path"));
    const char *hash = json_string_value(json_object_get(pb, "hash"));
    const char *rel = json_string_value(json_object_get(pb, "from_report"));
    const char *abs = json_string_value(json_object_get(pb, "absolute"));
    json_t *found = json_object_get(root, "found");
    json_t *opt = json_object_get(root, "optimum");
    json_t *x = json_object_get(opt, "x");
    json_t *fo = json_object_get(opt, "objective");
    json_t *fig = json_object_get(fo, "figure"), *val = json_object_get(fo, "value");
    if (!json_is_object(root) || !cmd || strcmp(cmd, "optimize"))
        s = eeh_fail(err, EEH_E_INPUT,
                     "%s: not an `eeh optimize` report (its \"command\" is %s%s%s); `eeh check` checks the reports of "
                     "`eeh optimize` (report.json) and `eeh calibrate` (calibration.json) only",
                     name, cmd ? "'" : "", cmd ? cmd : jkind(json_object_get(root, "command")), cmd ? "'" : "");
    else if (!path || !hash)
        s = eeh_fail(err, EEH_E_INPUT, "%s: problem.%s is %s: expected a string", name, !path ? "path" : "hash",
                     jkind(json_object_get(pb, !path ? "path" : "hash")));
    else if (strncmp(hash, "fnv1a64:", 8) || strlen(hash) != 24 || strspn(hash + 8, "0123456789abcdef") != 16)
        s = eeh_fail(err, EEH_E_INPUT, "%s: problem.hash = '%.40s': expected fnv1a64:<16 hex digits>", name, hash);
    else if (found && !json_is_true(found))
        s = eeh_fail(err, EEH_E_INPUT, "%s: the report has no optimum (found = %s): nothing to check", name, jkind(found));
    else if (!json_is_object(x))
        s = eeh_fail(err, EEH_E_INPUT, "%s: optimum.x is %s: expected an object of the design variables' values", name,
                     jkind(x));
    else if (json_object_size(x) > EEH_STUDY_MAX_VARS)
        s = eeh_fail(err, EEH_E_INPUT, "%s: optimum.x has %zu variables; at most %d", name, json_object_size(x),
                     EEH_STUDY_MAX_VARS);
    else if (!json_is_string(fig))
        s = eeh_fail(err, EEH_E_INPUT, "%s: optimum.objective.figure is %s: expected the objective figure's name", name,
                     jkind(fig));
    else if (val && !json_is_number(val) && !json_is_null(val))
        s = eeh_fail(err, EEH_E_INPUT, "%s: optimum.objective.value is %s: expected a number", name, jkind(val));
    json_t *sets = json_object_get(pb, "set");
    if (!s && sets && !json_is_array(sets))
        s = eeh_fail(err, EEH_E_INPUT, "%s: problem.set is %s: expected an array of \"KEY=VALUE\" strings (the --set list)",
                     name, jkind(sets));
    if (!s && json_array_size(sets) > STUDY_MAX_SETS)
        s = eeh_fail(err, EEH_E_INPUT, "%s: problem.set has %zu assignments; at most %d", name, json_array_size(sets),
                     STUDY_MAX_SETS);
    for (size_t k = 0; !s && k < json_array_size(sets); k++) {
        const char *a = json_string_value(json_array_get(sets, k));
        if (!a) s = eeh_fail(err, EEH_E_INPUT, "%s: problem.set[%zu] is %s: expected a \"KEY=VALUE\" string", name, k,
                             jkind(json_array_get(sets, k)));
        else s = copy_str(ref->sets[ref->n_sets++], sizeof ref->sets[0], a, name, "an entry of problem.set", err);
    }
    if (!s) s = copy_str(ref->path, sizeof ref->path, path, name, "problem.path", err);
    if (!s) s = copy_str(ref->hash, sizeof ref->hash, hash, name, "problem.hash", err);
    if (!s && rel) s = copy_str(ref->from_report, sizeof ref->from_report, rel, name, "problem.from_report", err);
    if (!s && abs) s = copy_str(ref->absolute, sizeof ref->absolute, abs, name, "problem.absolute", err);
    if (!s) s = copy_str(ref->figure, sizeof ref->figure, json_string_value(fig), name, "optimum.objective.figure", err);
    if (!s) {
        ref->has_value = json_is_number(val);
        ref->value = ref->has_value ? json_number_value(val) : NAN;
        const char *key;
        json_t *v;
        json_object_foreach(x, key, v)
        {
            if (!json_is_number(v) || !isfinite(json_number_value(v))) {
                s = eeh_fail(err, EEH_E_INPUT, "%s: optimum.x.%.64s is %s: expected a number", name, key, jkind(v));
                break;
            }
            if ((s = copy_str(ref->x_key[ref->n_x], sizeof ref->x_key[0], key, name, "a key of optimum.x", err))) break;
            ref->x[ref->n_x++] = json_number_value(v);
        }
    }
    json_decref(root);
    return s;
}

/* study_problem_hash of a candidate problem file's bytes (its parameter
 * set read from the text; a text that does not parse hashes as its bytes) */
static uint64_t candidate_hash(const char *source, const char *data, size_t len)
{
    eeh_problem *pb = malloc(sizeof *pb);
    char set[sizeof pb->parameter_set] = "";
    if (pb) {
        eeh_problem_init(pb);
        eeh_error e2 = {0};
        if (eeh_problem_parse(pb, source, data, len, &e2) == EEH_OK) snprintf(set, sizeof set, "%s", pb->parameter_set);
        eeh_problem_free(pb);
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
static eeh_status find_problem(const char *report, const study_report_ref *ref, const char *command, char *found,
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

/* The problem reference of a calibration report (problem.path, hash,
 * from_report, absolute, set); the rest is calibrate.c's to check. */
static eeh_status calibration_ref(const char *name, json_t *root, study_report_ref *ref, eeh_error *err)
{
    json_t *pb = json_object_get(root, "problem");
    const char *path = json_string_value(json_object_get(pb, "path"));
    const char *hash = json_string_value(json_object_get(pb, "hash"));
    const char *rel = json_string_value(json_object_get(pb, "from_report"));
    const char *abs = json_string_value(json_object_get(pb, "absolute"));
    json_t *sets = json_object_get(pb, "set");
    eeh_status s = EEH_OK;
    if (!path || !path[0] || !hash)
        s = eeh_fail(err, EEH_E_INPUT, "%s: not an `eeh calibrate` report (needs problem.path, problem.hash, parameters)",
                     name);
    else if (sets && !json_is_array(sets))
        s = eeh_fail(err, EEH_E_INPUT, "%s: problem.set: expected an array of \"KEY=VALUE\" strings (the --set list)", name);
    else if (json_array_size(sets) > STUDY_MAX_SETS)
        s = eeh_fail(err, EEH_E_INPUT, "%s: problem.set has %zu assignments; at most %d", name, json_array_size(sets),
                     STUDY_MAX_SETS);
    for (size_t k = 0; !s && k < json_array_size(sets); k++) {
        const char *a = json_string_value(json_array_get(sets, k));
        if (!a) s = eeh_fail(err, EEH_E_INPUT, "%s: problem.set[%zu]: expected a \"KEY=VALUE\" string", name, k);
        else s = copy_str(ref->sets[ref->n_sets++], sizeof ref->sets[0], a, name, "an entry of problem.set", err);
    }
    if (!s) s = copy_str(ref->path, sizeof ref->path, path, name, "problem.path", err);
    if (!s) s = copy_str(ref->hash, sizeof ref->hash, hash, name, "problem.hash", err);
    if (!s && rel) s = copy_str(ref->from_report, sizeof ref->from_report, rel, name, "problem.from_report", err);
    if (!s && abs) s = copy_str(ref->absolute, sizeof ref->absolute, abs, name, "problem.absolute", err);
    return s;
}

static int row(FILE *out, const char *what, double expected, double got, double tol)
{
    int ok = isfinite(got) && isfinite(expected) && fabs(got - expected) <= tol;
    if (out) fprintf(out, "  %-28s %-20.10g %-20.10g %-12.3g %s\n", what, expected, got, tol, ok ? "ok" : "FAIL");
    return ok;
}

eeh_status study_check_calibrate(const char *report_json, const char *data, size_t len, json_t *root, FILE *out,
                                 int *pass, eeh_error *err)
{
    (void)data, (void)len;
    *pass = 0;
    /* the problem found as for an optimize report (relative to the report,
     * its absolute path, as recorded): from any directory */
    study_report_ref *ref = calloc(1, sizeof *ref);
    char path[EEH_PATH_LEN * 2];
    eeh_status s = ref ? calibration_ref(report_json, root, ref, err) : eeh_fail(err, EEH_E_NOMEM, "out of memory");
    if (!s) s = find_problem(report_json, ref, "calibrate", path, sizeof path, err);
    free(ref);
    if (!s) s = study_calibration_check(root, report_json, path, out, pass, err);
    return s;
}

eeh_status study_check_optimize(const char *report_json, const char *data, size_t len, json_t *root, FILE *out,
                                int *pass, eeh_error *err)
{
    (void)root;
    *pass = 0;
    study_report_ref ref;
    eeh_status s = study_report_read(report_json, data, len, &ref, err);
    if (s) return s;
    char path[EEH_PATH_LEN * 2];
    if ((s = find_problem(report_json, &ref, "optimize", path, sizeof path, err))) return s;
    eeh_study st;
    s = eeh_study_load(&st, path[0] ? path : NULL, err);
    for (size_t k = 0; !s && k < ref.n_sets; k++) s = eeh_study_set(&st, ref.sets[k], err); /* the report's --set list */
    if (!s && ref.n_sets) s = eeh_study_check_base(&st, err);
    if (s) {
        eeh_error_prefix(err, "%s: problem of the report: ", report_json);
        return s;
    }
    /* the report must hold what is compared: every variable, the objective */
    double want_x[EEH_STUDY_MAX_VARS];
    for (size_t i = 0; i < st.n_var; i++) {
        size_t k = 0;
        while (k < ref.n_x && strcmp(ref.x_key[k], st.var[i].key)) k++;
        if (st.has_expected_x[i]) want_x[i] = st.expected_x[i];
        else if (k < ref.n_x) want_x[i] = ref.x[k];
        else
            return eeh_fail(err, EEH_E_INPUT, "%s: optimum.x has no '%s' (a design variable of %s)", report_json,
                            st.var[i].key, path[0] ? path : "the built-in problem");
    }
    if (strcmp(ref.figure, st.objective))
        return eeh_fail(err, EEH_E_INPUT, "%s: optimum.objective.figure = '%s', but the objective of %s is '%s'", report_json,
                        ref.figure, path[0] ? path : "the built-in problem", st.objective);
    double want_f = st.has_expected_f ? st.expected_f : ref.value;
    if (!isfinite(want_f))
        return eeh_fail(err, EEH_E_INPUT, "%s: optimum.objective.value is %s: expected a finite number (or [check] expected_f)",
                        report_json, ref.has_value ? "not finite" : "missing");
    eeh_study_options o = {0};
    o.quiet = 1;
    eeh_study_result r;
    if ((s = eeh_study_optimize(&st, &o, &r, err))) {
        eeh_study_result_free(&r);
        return s;
    }
    if (out) {
        fprintf(out, "%s: re-ran %s (%ld evaluations)\n", report_json, path[0] ? path : "the built-in problem",
                r.counts.simulated);
        fprintf(out, "  %-28s %-20s %-20s %-12s %s\n", "figure", "expected", "got", "tolerance", "");
    }
    int all = r.found;
    for (size_t i = 0; i < st.n_var; i++)
        all &= row(out, st.var[i].key, want_x[i], r.best.x[i], fmax(st.x_tol_rel * fabs(want_x[i]), st.x_tol_abs));
    all &= row(out, st.objective, want_f, r.best.f, fmax(st.f_tol_rel * fabs(want_f), st.f_tol_abs));
    if (!r.best.feasible) {
        if (out) fprintf(out, "  optimum violates a constraint: FAIL\n");
        all = 0;
    }
    if (out) fprintf(out, "%s: %s\n", report_json, all ? "pass" : "FAIL");
    *pass = all;
    eeh_study_result_free(&r);
    return EEH_OK;
}
