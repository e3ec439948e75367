/* check.c: `eeh check` of an optimize report (report.json): read it back,
 * find the problem it came from, re-run it and compare. */
#define _XOPEN_SOURCE 700 /* realpath */
#include <errno.h>
#include <jansson.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "study/core/internal.h"


/* ---- eeh check ---- */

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
                     name, cmd ? "'" : "", cmd ? cmd : study_json_kind(json_object_get(root, "command")), cmd ? "'" : "");
    else if (!path || !hash)
        s = eeh_fail(err, EEH_E_INPUT, "%s: problem.%s is %s: expected a string", name, !path ? "path" : "hash",
                     study_json_kind(json_object_get(pb, !path ? "path" : "hash")));
    else if (strncmp(hash, "fnv1a64:", 8) || strlen(hash) != 24 || strspn(hash + 8, "0123456789abcdef") != 16)
        s = eeh_fail(err, EEH_E_INPUT, "%s: problem.hash = '%.40s': expected fnv1a64:<16 hex digits>", name, hash);
    else if (found && !json_is_true(found))
        s = eeh_fail(err, EEH_E_INPUT, "%s: the report has no optimum (found = %s): nothing to check", name, study_json_kind(found));
    else if (!json_is_object(x))
        s = eeh_fail(err, EEH_E_INPUT, "%s: optimum.x is %s: expected an object of the design variables' values", name,
                     study_json_kind(x));
    else if (json_object_size(x) > EEH_STUDY_MAX_VARS)
        s = eeh_fail(err, EEH_E_INPUT, "%s: optimum.x has %zu variables; at most %d", name, json_object_size(x),
                     EEH_STUDY_MAX_VARS);
    else if (!json_is_string(fig))
        s = eeh_fail(err, EEH_E_INPUT, "%s: optimum.objective.figure is %s: expected the objective figure's name", name,
                     study_json_kind(fig));
    else if (val && !json_is_number(val) && !json_is_null(val))
        s = eeh_fail(err, EEH_E_INPUT, "%s: optimum.objective.value is %s: expected a number", name, study_json_kind(val));
    json_t *sets = json_object_get(pb, "set");
    if (!s && sets && !json_is_array(sets))
        s = eeh_fail(err, EEH_E_INPUT, "%s: problem.set is %s: expected an array of \"KEY=VALUE\" strings (the --set list)",
                     name, study_json_kind(sets));
    if (!s && json_array_size(sets) > STUDY_MAX_SETS)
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
    if (!s) s = study_report_copy(ref->figure, sizeof ref->figure, json_string_value(fig), name, "optimum.objective.figure", err);
    if (!s) {
        ref->has_value = json_is_number(val);
        ref->value = ref->has_value ? json_number_value(val) : NAN;
        const char *key;
        json_t *v;
        json_object_foreach(x, key, v)
        {
            if (!json_is_number(v) || !isfinite(json_number_value(v))) {
                s = eeh_fail(err, EEH_E_INPUT, "%s: optimum.x.%.64s is %s: expected a number", name, key, study_json_kind(v));
                break;
            }
            if ((s = study_report_copy(ref->x_key[ref->n_x], sizeof ref->x_key[0], key, name, "a key of optimum.x", err))) break;
            ref->x[ref->n_x++] = json_number_value(v);
        }
    }
    json_decref(root);
    return s;
}

static int row(FILE *out, const char *what, double expected, double got, double tol)
{
    int ok = isfinite(got) && isfinite(expected) && fabs(got - expected) <= tol;
    if (out) fprintf(out, "  %-28s %-20.10g %-20.10g %-12.3g %s\n", what, expected, got, tol, ok ? "ok" : "FAIL");
    return ok;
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
    if ((s = study_report_problem(report_json, &ref, "optimize", path, sizeof path, err))) return s;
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
        eeh_study_result_destroy(&r);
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
    eeh_study_result_destroy(&r);
    return EEH_OK;
}
