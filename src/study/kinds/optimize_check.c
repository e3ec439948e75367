/* optimize_check.c: `eeh check` of an optimize report (report.json): read
 * it back, find the problem it came from, re-run it and compare (the parts
 * every kind's check shares: core/reread.c). */
#include <jansson.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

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
    json_t *found = json_object_get(root, "found");
    if (!json_is_object(root) || !cmd || strcmp(cmd, "optimize"))
        s = eeh_fail(err, EEH_E_INPUT,
                     "%s: not an `eeh optimize` report (its \"command\" is %s%s%s); `eeh check` checks the reports of "
                     "`eeh optimize` (report.json), `eeh scan` (scan.json), `eeh pareto` (pareto.json) and `eeh "
                     "calibrate` (calibration.json) only",
                     name, cmd ? "'" : "", cmd ? cmd : study_json_kind(json_object_get(root, "command")), cmd ? "'" : "");
    if (!s) s = study_report_read_problem(name, root, ref, err);
    if (!s && found && !json_is_true(found))
        s = eeh_fail(err, EEH_E_INPUT, "%s: the report has no optimum (found = %s): nothing to check", name, study_json_kind(found));
    if (!s) s = study_report_read_point(name, json_object_get(root, "optimum"), "optimum", ref, err);
    json_decref(root);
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
    eeh_study st;
    if ((s = study_check_study(report_json, &ref, "optimize", &st, path, sizeof path, err))) return s;
    /* the report must hold what is compared: every variable, the objective */
    double want_x[EEH_STUDY_MAX_VARS];
    if ((s = study_check_x(report_json, &st, &ref, "optimum", 1, want_x, err))) return s;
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
    }
    study_check_head(out);
    int all = r.found;
    for (size_t i = 0; i < st.n_var; i++)
        all &= study_check_row(out, st.var[i].key, want_x[i], r.best.x[i], fmax(st.x_tol_rel * fabs(want_x[i]), st.x_tol_abs), 0);
    all &= study_check_row(out, st.objective, want_f, r.best.f, fmax(st.f_tol_rel * fabs(want_f), st.f_tol_abs), 0);
    if (!r.best.feasible) {
        if (out) fprintf(out, "  optimum violates a constraint: FAIL\n");
        all = 0;
    }
    if (out) fprintf(out, "%s: %s\n", report_json, all ? "pass" : "FAIL");
    *pass = all;
    eeh_study_result_destroy(&r);
    return EEH_OK;
}
