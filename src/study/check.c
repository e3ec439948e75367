/* check.c: loading a study (problem file or the built-in default) and
 * `eeh check`: re-run the problem a report came from and compare. */
#include <errno.h>
#include <jansson.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "study/internal.h"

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

eeh_status eeh_study_load(eeh_study *st, const char *path, eeh_error *err)
{
    eeh_problem pb;
    eeh_problem_init(&pb);
    eeh_status s = EEH_OK;
    uint64_t h = 0;
    if (path) {
        char *data = NULL;
        size_t n = 0;
        if ((s = study_read_file(path, &data, &n, err))) return s;
        h = eeh_fnv1a64(data, n, 0);
        free(data);
        s = eeh_problem_read(&pb, path, err);
    } else {
        h = eeh_fnv1a64(eeh_default_problem, sizeof eeh_default_problem, 0);
        s = eeh_problem_parse(&pb, "(built-in problems/fig10b_ei_peak.ini)", (const char *)eeh_default_problem,
                              sizeof eeh_default_problem, err);
    }
    if (s == EEH_OK) s = eeh_study_from_problem(st, &pb, err);
    if (s == EEH_OK) st->problem_hash = h;
    eeh_problem_free(&pb);
    return s;
}

/* ---- eeh check ---- */

static double jnum(json_t *v) { return json_is_number(v) ? json_number_value(v) : NAN; }

static int row(FILE *out, const char *what, double expected, double got, double tol)
{
    int ok = isfinite(got) && isfinite(expected) && fabs(got - expected) <= tol;
    if (out) fprintf(out, "  %-28s %-20.10g %-20.10g %-12.3g %s\n", what, expected, got, tol, ok ? "ok" : "FAIL");
    return ok;
}

eeh_status eeh_study_check(const char *report_json, FILE *out, int *pass, eeh_error *err)
{
    *pass = 0;
    json_error_t je;
    json_t *root = json_load_file(report_json, 0, &je);
    if (!root) return eeh_fail(err, EEH_E_IO, "%s:%d: cannot read report: %s", report_json, je.line, je.text);
    eeh_status s = EEH_OK;
    const char *cmd = json_string_value(json_object_get(root, "command"));
    json_t *pb = json_object_get(root, "problem");
    const char *path = json_string_value(json_object_get(pb, "path"));
    const char *hash = json_string_value(json_object_get(pb, "hash"));
    json_t *opt = json_object_get(root, "optimum");
    if (!cmd || strcmp(cmd, "optimize") || !path || !hash || !json_is_object(opt)) {
        json_decref(root);
        return eeh_fail(err, EEH_E_INPUT, "%s: not an `eeh optimize` report (needs command, problem.path, problem.hash, optimum)",
                        report_json);
    }
    eeh_study st;
    if ((s = eeh_study_load(&st, path[0] ? path : NULL, err))) {
        eeh_error_prefix(err, "%s: problem of the report: ", report_json);
        json_decref(root);
        return s;
    }
    char now[40];
    snprintf(now, sizeof now, "fnv1a64:%016llx", (unsigned long long)st.problem_hash);
    if (strcmp(now, hash)) {
        s = eeh_fail(err, EEH_E_INPUT, "%s: problem %s changed since the report (hash %s, report %s); re-run `eeh optimize`",
                     report_json, path[0] ? path : "(built-in)", now, hash);
        json_decref(root);
        return s;
    }
    eeh_study_options o = {0};
    o.quiet = 1;
    eeh_study_result r;
    if ((s = eeh_study_optimize(&st, &o, &r, err))) {
        json_decref(root);
        return s;
    }
    if (out) {
        fprintf(out, "%s: re-ran %s (%ld evaluations)\n", report_json, path[0] ? path : "the built-in problem",
                r.counts.simulated);
        fprintf(out, "  %-28s %-20s %-20s %-12s %s\n", "figure", "expected", "got", "tolerance", "");
    }
    int all = r.found;
    json_t *x = json_object_get(opt, "x");
    for (size_t i = 0; i < st.n_var; i++) {
        double e = st.has_expected_x[i] ? st.expected_x[i] : jnum(json_object_get(x, st.var[i].key));
        all &= row(out, st.var[i].key, e, r.best.x[i], fmax(st.x_tol_rel * fabs(e), st.x_tol_abs));
    }
    json_t *fo = json_object_get(opt, "objective");
    const char *fig = json_string_value(json_object_get(fo, "figure"));
    double e = st.has_expected_f ? st.expected_f : jnum(json_object_get(fo, "value"));
    if (fig && strcmp(fig, st.objective)) e = NAN; /* objective changed: cannot hold */
    all &= row(out, st.objective, e, r.best.f, fmax(st.f_tol_rel * fabs(e), st.f_tol_abs));
    if (!r.best.feasible) {
        if (out) fprintf(out, "  optimum violates a constraint: FAIL\n");
        all = 0;
    }
    if (out) fprintf(out, "%s: %s\n", report_json, all ? "pass" : "FAIL");
    *pass = all;
    eeh_study_result_free(&r);
    json_decref(root);
    return EEH_OK;
}
