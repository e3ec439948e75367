/* scan.c: parameter studies (full grid or Latin hypercube): the designs
 * go to the engine as one list (study_eval_batch: chunks of the backend's
 * batches, journaled in design order); `eeh check` of its report. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "eeh/irregularity.h"
#include "study/core/backend.h"
#include "study/core/internal.h"
#include "study/core/kind.h"

/* Design points of the scan, row-major n x n_var. */
static eeh_status scan_points(const eeh_study *st, double **xs_out, size_t *n_out, eeh_error *err)
{
    size_t nv = st->n_var, n;
    if (st->scan_method == EEH_SCAN_GRID) {
        double total = pow((double)st->scan_points, (double)nv);
        if (total > 1e7)
            return eeh_fail(err, EEH_E_INPUT, "%s: [scan] points = %d over %zu variables is %.3g designs; allowed up to 1e7",
                            st->path[0] ? st->path : "(built-in problem)", st->scan_points, nv, total);
        n = (size_t)total;
    } else {
        n = (size_t)st->scan_samples;
    }
    double *xs = malloc(n * nv * sizeof *xs);
    if (!xs) return eeh_fail(err, EEH_E_NOMEM, "out of memory");
    if (st->scan_method == EEH_SCAN_GRID) {
        size_t P = (size_t)st->scan_points;
        for (size_t i = 0; i < n; i++) {
            size_t r = i;
            /* last variable fastest, so 2-D tables come out in gnuplot's block order */
            for (size_t v = nv; v-- > 0;) {
                size_t k = r % P;
                r /= P;
                xs[i * nv + v] = study_u_to_x(&st->var[v], (double)k / (double)(P - 1));
            }
        }
    } else {
        /* Latin hypercube: one sample per stratum of every variable, strata
         * shuffled independently (Fisher-Yates), position in the stratum random. */
        eeh_rng rng;
        eeh_rng_seed(&rng, st->seed);
        size_t *perm = malloc(n * sizeof *perm);
        if (!perm) {
            free(xs);
            return eeh_fail(err, EEH_E_NOMEM, "out of memory");
        }
        for (size_t v = 0; v < nv; v++) {
            for (size_t i = 0; i < n; i++) perm[i] = i;
            for (size_t i = n; i > 1; i--) {
                size_t k = (size_t)(eeh_rng_next(&rng) % i);
                size_t t = perm[i - 1];
                perm[i - 1] = perm[k], perm[k] = t;
            }
            for (size_t i = 0; i < n; i++)
                xs[i * nv + v] = study_u_to_x(&st->var[v], ((double)perm[i] + eeh_rng_uniform(&rng)) / (double)n);
        }
        free(perm);
    }
    *xs_out = xs;
    *n_out = n;
    return EEH_OK;
}

static eeh_status scan_run(const eeh_study *st, const eeh_study_options *o, eeh_study_result *r, eeh_error *err)
{
    double *xs = NULL;
    size_t n = 0;
    eeh_status rs = scan_points(st, &xs, &n, err);
    if (rs) return rs;
    study_engine *e;
    if ((rs = study_engine_create(&e, st, o, "scan", NULL, (double)n, err))) {
        free(xs);
        return rs;
    }
    study_engine_planned(e); /* the n designs, all known now */
    r->points = calloc(n, sizeof *r->points);
    if (!r->points) rs = eeh_fail(err, EEH_E_NOMEM, "out of memory");
    size_t first = 0;
    if (!rs && !st->has_scan && !(o && o->quiet)) {
        /* No [scan] section: the defaults decide the design, so say what is
         * about to run, time the first design and estimate the rest. */
        const char *file = st->path[0] ? st->path : "the built-in problem";
        if (st->scan_method == EEH_SCAN_GRID)
            fprintf(stderr, "eeh scan: %s has no [scan] section: the default full grid of %d points per variable over "
                            "%zu variable%s = %zu designs (%s%d thread%s)\n",
                    file, st->scan_points, st->n_var, st->n_var > 1 ? "s" : "", n,
                    st->base.run_kind != EEH_RUN_TRACK || st->base.mount == EEH_MOUNT_NONE ? ""
                    : st->base.coupling == EEH_COUPLING_ONE_WAY                          ? "one-way coupling, "
                                                                                         : "two-way coupling, ",
                    st->threads, st->threads > 1 ? "s" : "");
        else
            fprintf(stderr, "eeh scan: %s has no [scan] section: %zu Latin hypercube designs (%d thread%s)\n", file, n,
                    st->threads, st->threads > 1 ? "s" : "");
        double t0 = study_now();
        study_eval_batch(e, xs, 1, r->points);
        first = 1;
        double t1 = study_now() - t0;
        eeh_study_counts c = study_counts(e);
        double left = (double)(n - 1) - (double)c.resumed;
        if (left < 0) left = 0;
        if (!rs && !study_stopped(e))
            fprintf(stderr, "eeh scan: the first design took %.2f s: about %.0f s for the other %zu (set [scan] points "
                            "or samples to change the design; Ctrl-C stops, --resume continues)\n",
                    t1, t1 * left / (st->threads > 0 ? st->threads : 1), n - 1);
    }
    if (!rs && n > first) study_eval_batch(e, xs + first * st->n_var, n - first, r->points + first);
    free(xs);
    r->n_points = r->points ? n : 0;
    for (size_t i = 0; i < r->n_points; i++)
        if (r->points[i].ok > 0 && (!r->found || study_point_better(st, &r->points[i], &r->best))) {
            r->best = r->points[i];
            r->found = 1;
        }
    if (!rs) rs = study_engine_error(e, err);
    r->interrupted = study_stopped(e);
    r->planned = (long)n;
    r->status_code = r->interrupted ? SEARCH_FORCED_STOP : SEARCH_SUCCESS;
    r->wall_time = study_elapsed(e);
    r->all = study_all_points(e, &r->n_all);
    if (rs == EEH_OK && st->n_scen && r->found) rs = study_scenarios_new(e, st, r->best.x, &r->scen_best, err);
    r->counts = study_counts(e); /* after the best design's scenarios: their companion runs count */
    study_engine_destroy(e);
    if (rs == EEH_OK && !r->found && !r->interrupted) rs = study_no_success(st, r, err);
    if (rs == EEH_OK && o && o->out_dir && r->found) rs = study_report_scan(st, o, r, err);
    return rs;
}

eeh_status eeh_study_scan(const eeh_study *st, const eeh_study_options *o, eeh_study_result *r, eeh_error *err)
{
    memset(r, 0, sizeof *r);
    return study_run_locked(st, o, r, err, scan_run);
}

/* ---- eeh check of a scan report (scan.json) ----
 *
 * The designs of the scan are regenerated from the report's problem (the
 * grid, or the Latin hypercube of its seed: deterministic), the report's
 * best must be one of them (every variable within the [check] x tolerance),
 * and a sample of them is evaluated again: the best (its objective within
 * the [check] f tolerance of the report's) and up to 4 designs spread over
 * the scan (first, quarter, middle, three quarters, last), none of which
 * may beat the report's best by more than the f tolerance when feasible. */
static eeh_status scan_check(const char *report_json, const char *data, size_t len, json_t *root, FILE *out,
                             int *pass, eeh_error *err)
{
    (void)data, (void)len;
    *pass = 0;
    study_report_ref *ref = calloc(1, sizeof *ref);
    if (!ref) return eeh_fail(err, EEH_E_NOMEM, "out of memory");
    json_t *found = json_object_get(root, "found");
    eeh_status s = study_report_read_problem(report_json, root, ref, err);
    if (!s && !json_is_true(found))
        s = eeh_fail(err, EEH_E_INPUT, "%s: the report has no best design (found = %s): nothing to check", report_json,
                     study_json_kind(found));
    if (!s) s = study_report_read_point(report_json, json_object_get(root, "best"), "best", ref, err);
    char path[EEH_PATH_LEN * 2];
    eeh_study st;
    double want_x[EEH_STUDY_MAX_VARS];
    if (!s) s = study_check_study(report_json, ref, "scan", &st, path, sizeof path, err);
    if (!s) s = study_check_x(report_json, &st, ref, "best", 0, want_x, err);
    double want_f = ref->value;
    if (!s && !isfinite(want_f))
        s = eeh_fail(err, EEH_E_INPUT, "%s: best.objective.value is %s: expected a finite number", report_json,
                     ref->has_value ? "not finite" : "missing");
    free(ref);
    if (s) return s;
    double *xs = NULL;
    size_t n = 0;
    if ((s = scan_points(&st, &xs, &n, err))) return s;
    if (!n) {
        free(xs);
        return eeh_fail(err, EEH_E_INPUT, "%s: the scan of %s has no designs: nothing to check", report_json, path);
    }
    /* the design of the scan nearest the report's best, in tolerances */
    size_t b = 0;
    double bd = INFINITY;
    for (size_t j = 0; j < n; j++) {
        double d = 0;
        for (size_t i = 0; i < st.n_var; i++)
            d = fmax(d, fabs(xs[j * st.n_var + i] - want_x[i]) / fmax(st.x_tol_rel * fabs(want_x[i]), st.x_tol_abs));
        if (d < bd) bd = d, b = j;
    }
    size_t pick[6] = {b, 0, n / 4, n / 2, (3 * n) / 4, n - 1}, np = 0;
    double sx[6 * EEH_STUDY_MAX_VARS];
    for (size_t k = 0; k < 6; k++) {
        size_t q = 0;
        while (q < k && pick[q] != pick[k]) q++;
        if (q < k) continue; /* the same design twice */
        pick[np] = pick[k];
        memcpy(sx + np * st.n_var, xs + pick[k] * st.n_var, st.n_var * sizeof *sx);
        np++;
    }
    free(xs);
    eeh_study_point pts[6];
    if ((s = study_check_eval(&st, "scan", NULL, sx, np, pts, err))) return s;
    if (out) fprintf(out, "%s: re-ran %zu of the %zu designs of %s\n", report_json, np, n, path[0] ? path : "the built-in problem");
    study_check_head(out);
    int all = 1;
    for (size_t i = 0; i < st.n_var; i++)
        all &= study_check_row(out, st.var[i].key, want_x[i], sx[i], fmax(st.x_tol_rel * fabs(want_x[i]), st.x_tol_abs), 0);
    double ftol = fmax(st.f_tol_rel * fabs(want_f), st.f_tol_abs);
    all &= pts[0].ok > 0;
    all &= study_check_row(out, st.objective, want_f, pts[0].ok > 0 ? pts[0].f : NAN, ftol, 0);
    if (pts[0].ok > 0 && !pts[0].feasible) {
        if (out) fprintf(out, "  best violates a constraint: FAIL\n");
        all = 0;
    }
    for (size_t k = 1; k < np; k++) {
        char what[128];
        snprintf(what, sizeof what, "design %zu: %s", pick[k] + 1, st.objective);
        if (pts[k].ok <= 0 || !pts[k].feasible) {
            if (out) fprintf(out, "  %-28s %s: not compared\n", what, pts[k].ok > 0 ? "infeasible" : "failed");
            continue;
        }
        /* no better than the best (maximised: <= best + tol; minimised: >= best - tol) */
        all &= study_check_row(out, what, want_f, pts[k].f, ftol, st.maximize ? 1 : -1);
    }
    if (out) fprintf(out, "%s: %s\n", report_json, all ? "pass" : "FAIL");
    *pass = all;
    return EEH_OK;
}

/* ---- the kind (study/core/kind.h) ---- */

static eeh_status kind_run(const study_problem *pb, const eeh_study_options *o, FILE *out, study_outcome *oc,
                           eeh_error *err)
{
    eeh_study_result r;
    eeh_status s = eeh_study_scan(pb->st, o, &r, err);
    if (s) return s;
    oc->found = r.found, oc->interrupted = r.interrupted, oc->wrote = r.found;
    if (out && !o->quiet) {
        if (r.found) study_say_best(pb->st, &r.best, "best scanned design", out);
        else fprintf(out, "no successful evaluation before the interruption\n");
        long done = 0;
        for (size_t j = 0; j < r.n_points; j++) done += r.points[j].seq > 0;
        fprintf(out, "%ld of %ld designs evaluated%s\n", done, r.planned, r.interrupted ? " (interrupted)" : "");
    }
    if (out) study_say_counts("scan", o, &r, oc->wrote, out);
    eeh_study_result_destroy(&r);
    return EEH_OK;
}

const eeh_study_kind study_kind_scan = {
    .name = "scan", .report = "scan.json", .sections = "[variable] [objective] [scan]", .builtin = 0, .locate = 1,
    .parse = study_problem_parse_study, .release = study_problem_release_study, .jobs = NULL, .run = kind_run,
    .check = scan_check};
