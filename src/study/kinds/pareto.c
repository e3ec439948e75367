/* pareto.c: a front between the objective and [pareto] objective2 by the
 * epsilon-constraint method.
 *
 * The two ends are the single-objective optima. Between them, for
 * points - 2 levels eps evenly spaced in the second objective, the first
 * objective is optimised subject to (second objective) <= eps, on the
 * algorithms that take constraints (study_alg_constrained: ISRES /
 * ORIG_DIRECT global, COBYLA local). The
 * candidates are then filtered against every feasible design evaluated in
 * the study: a candidate dominated by any of them is removed and counted.
 * `eeh check` of its report re-evaluates the front (pareto_check). */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "study/core/backend.h"
#include "study/core/internal.h"
#include "study/core/kind.h"

static void forms(const eeh_study *st, const eeh_study_point *p, double *a, double *b)
{
    *a = study_F(st, p->f);
    *b = st->maximize2 ? -p->g[st->n_con] : p->g[st->n_con];
}

/* a dominates b (both in minimisation form) */
static int dominates(const eeh_study *st, const eeh_study_point *a, const eeh_study_point *b)
{
    double a1, a2, b1, b2;
    forms(st, a, &a1, &a2);
    forms(st, b, &b1, &b2);
    return a1 <= b1 && a2 <= b2 && (a1 < b1 || a2 < b2);
}

static int by_f1(const void *pa, const void *pb)
{
    const eeh_study_point *a = pa, *b = pb;
    return (a->f > b->f) - (a->f < b->f);
}

static eeh_status pareto_run(const eeh_study *st, const eeh_study_options *o, eeh_study_result *r, eeh_error *err);

eeh_status eeh_study_pareto(const eeh_study *st, const eeh_study_options *o, eeh_study_result *r, eeh_error *err)
{
    memset(r, 0, sizeof *r);
    const char *file = st->path[0] ? st->path : "(built-in problem)";
    if (!st->objective2[0])
        return eeh_fail(err, EEH_E_INPUT, "%s: missing [pareto] objective2 = FIGURE (the second objective)", file);
    if ((st->algorithm >= 0 && !study_alg_constrained(st->algorithm)) ||
        (st->local >= 0 && !study_alg_constrained(st->local))) {
        char g[256], l[256];
        study_alg_list(g, sizeof g, 0, 1, 1, " | ", " | ");
        study_alg_list(l, sizeof l, 1, 1, 1, " | ", " | ");
        return eeh_fail(err, EEH_E_INPUT,
                        "%s: [study] algorithm = %s, local = %s: pareto needs constrained algorithms: algorithm = "
                        "%s, local = %s",
                        file, study_alg_name(st->algorithm), study_alg_name(st->local), g, l);
    }

    return study_run_locked(st, o, r, err, pareto_run);
}

static eeh_status pareto_run(const eeh_study *st, const eeh_study_options *o, eeh_study_result *r, eeh_error *err)
{
    const char *file = st->path[0] ? st->path : "(built-in problem)";
    study_engine *e;
    int P = st->pareto_points;
    double budget = (double)P * st->starts * (st->maxeval + (st->local >= 0 ? st->local_maxeval : 0));
    eeh_status rs = study_engine_create(&e, st, o, "pareto", st->objective2, budget, err);
    if (rs) return rs;

    eeh_study_point *cand = calloc((size_t)P, sizeof *cand);
    int *have = calloc((size_t)P, sizeof *have);
    if (!cand || !have) {
        free(cand), free(have);
        study_engine_destroy(e);
        return eeh_fail(err, EEH_E_NOMEM, "out of memory");
    }
    /* the two ends together, then every epsilon level together: each
     * search's starts are drivers of one lockstep gang (optimize.c) */
    study_search ends[2] = {{st, st->algorithm, st->local, 0, 0, 0, st->maximize2},
                            {st, st->algorithm, st->local, 1, 0, 0, st->maximize2}};
    eeh_study_point endp[2];
    int anye[2] = {0, 0};
    rs = study_search_run_many(e, ends, 2, endp, anye, NULL, NULL, err);
    int any1 = anye[0], any2 = anye[1];
    if (any1) r->end1 = endp[0];
    if (any2) r->end2 = endp[1];
    if (!rs && (!any1 || !any2 || !r->end1.feasible || !r->end2.feasible) && !study_stopped(e))
        rs = eeh_fail(err, EEH_E_SOLVER, "%s: pareto: no feasible optimum of %s", file,
                      !any1 || !r->end1.feasible ? st->objective : st->objective2);
    if (!rs && !study_stopped(e)) {
        cand[0] = r->end1, have[0] = 1;
        cand[P - 1] = r->end2, have[P - 1] = 1;
        double d, a, b;
        forms(st, &r->end1, &d, &a);
        forms(st, &r->end2, &d, &b);
        int nl = P - 2;
        study_search *lv = nl > 0 ? calloc((size_t)nl, sizeof *lv) : NULL;
        int *anyl = nl > 0 ? calloc((size_t)nl, sizeof *anyl) : NULL;
        if (nl > 0 && (!lv || !anyl)) rs = eeh_fail(err, EEH_E_NOMEM, "out of memory");
        if (!rs && nl > 0 && !study_stopped(e)) {
            for (int k = 1; k < P - 1; k++) {
                study_search sk = {st, st->algorithm, st->local, 0, 1, a + (b - a) * k / (P - 1), st->maximize2};
                lv[k - 1] = sk;
            }
            rs = study_search_run_many(e, lv, nl, cand + 1, anyl, NULL, NULL, err);
            /* keep only candidates that satisfy their own eps level (the filter below does the rest) */
            for (int k = 1; !rs && k < P - 1; k++) have[k] = anyl[k - 1] && cand[k].feasible;
        }
        free(lv), free(anyl);
    }
    if (!rs) rs = study_engine_error(e, err);
    r->interrupted = study_stopped(e);
    r->counts = study_counts(e);
    r->all = study_all_points(e, &r->n_all);
    r->wall_time = study_elapsed(e);
    study_engine_destroy(e);

    r->points = calloc((size_t)P, sizeof *r->points);
    if (!rs && !r->points) rs = eeh_fail(err, EEH_E_NOMEM, "out of memory");
    for (int k = 0; !rs && k < P; k++) {
        if (!have[k]) continue;
        int dom = 0;
        for (size_t i = 0; i < r->n_all && !dom; i++)
            if (r->all[i].feasible && dominates(st, &r->all[i], &cand[k])) dom = 1;
        for (size_t i = 0; i < r->n_points && !dom; i++)
            if (!memcmp(r->points[i].x, cand[k].x, st->n_var * sizeof(double))) dom = -1; /* duplicate */
        if (dom > 0) r->pareto_dominated++;
        if (dom == 0) r->points[r->n_points++] = cand[k];
    }
    if (r->points) qsort(r->points, r->n_points, sizeof *r->points, by_f1);
    r->found = r->n_points > 0;
    r->status_code = r->interrupted ? SEARCH_FORCED_STOP : SEARCH_SUCCESS;
    if (r->found) r->best = r->end1;
    free(cand), free(have);
    if (rs == EEH_OK && o && o->out_dir) rs = study_report_pareto(st, o, r, err);
    return rs;
}

/* ---- eeh check of a pareto report (pareto.json) ----
 *
 * Every point of the front is evaluated again from the report's problem:
 * its objective within the [check] f tolerance (f_tol_rel, f_tol_abs) of
 * the report's, its objective2 within f_tol_rel of the report's (f_tol_abs
 * is in the objective's unit, not objective2's), feasible; and no point of
 * the re-evaluated front may dominate another by more than those
 * tolerances (a front is non-dominated). */
static eeh_status pareto_check(const char *report_json, const char *data, size_t len, json_t *root, FILE *out,
                               int *pass, eeh_error *err)
{
    (void)data, (void)len;
    *pass = 0;
    json_t *front = json_object_get(root, "front");
    size_t n = json_array_size(front);
    study_report_ref *ref = calloc(1, sizeof *ref);
    double *want = calloc(n ? n : 1, (EEH_STUDY_MAX_VARS + 2) * sizeof *want); /* per point: x, f, f2 */
    if (!ref || !want) {
        free(ref), free(want);
        return eeh_fail(err, EEH_E_NOMEM, "out of memory");
    }
    eeh_status s = study_report_read_problem(report_json, root, ref, err);
    if (!s && (!json_is_array(front) || !n))
        s = eeh_fail(err, EEH_E_INPUT, "%s: front is %s: expected an array of the front's designs (none: nothing to check)",
                     report_json, json_is_array(front) ? "empty" : study_json_kind(front));
    char path[EEH_PATH_LEN * 2];
    eeh_study st;
    if (!s) s = study_check_study(report_json, ref, "pareto", &st, path, sizeof path, err);
    const size_t w = EEH_STUDY_MAX_VARS + 2;
    for (size_t k = 0; !s && k < n; k++) {
        char where[32];
        snprintf(where, sizeof where, "front[%zu]", k);
        json_t *p = json_array_get(front, k), *f2 = json_object_get(p, "objective2");
        s = study_report_read_point(report_json, p, where, ref, err);
        if (!s) s = study_check_x(report_json, &st, ref, where, 0, want + k * w, err);
        if (!s && (!ref->has_value || !isfinite(ref->value) || !json_is_number(f2) || !isfinite(json_number_value(f2))))
            s = eeh_fail(err, EEH_E_INPUT, "%s: %s.%s is %s: expected a finite number", report_json, where,
                         ref->has_value && isfinite(ref->value) ? "objective2" : "objective.value",
                         ref->has_value && isfinite(ref->value) ? study_json_kind(f2) : "not a finite number");
        if (!s) want[k * w + EEH_STUDY_MAX_VARS] = ref->value, want[k * w + EEH_STUDY_MAX_VARS + 1] = json_number_value(f2);
    }
    free(ref);
    double *xs = s ? NULL : malloc(n * st.n_var * sizeof *xs);
    eeh_study_point *pts = s ? NULL : calloc(n, sizeof *pts);
    if (!s && (!xs || !pts)) s = eeh_fail(err, EEH_E_NOMEM, "out of memory");
    for (size_t k = 0; !s && k < n; k++) memcpy(xs + k * st.n_var, want + k * w, st.n_var * sizeof *xs);
    if (!s) s = study_check_eval(&st, "pareto", st.objective2, xs, n, pts, err);
    free(xs);
    if (s) {
        free(want), free(pts);
        return s;
    }
    if (out) fprintf(out, "%s: re-ran the %zu points of the front of %s\n", report_json, n, path[0] ? path : "the built-in problem");
    study_check_head(out);
    int all = 1;
    for (size_t k = 0; k < n; k++) {
        const double f = want[k * w + EEH_STUDY_MAX_VARS], f2 = want[k * w + EEH_STUDY_MAX_VARS + 1];
        char what[128];
        int ok = pts[k].ok > 0;
        snprintf(what, sizeof what, "front[%zu] %s", k, st.objective);
        all &= study_check_row(out, what, f, ok ? pts[k].f : NAN, fmax(st.f_tol_rel * fabs(f), st.f_tol_abs), 0);
        snprintf(what, sizeof what, "front[%zu] %s (objective2)", k, st.objective2);
        all &= study_check_row(out, what, f2, ok ? pts[k].g[st.n_con] : NAN, st.f_tol_rel * fabs(f2), 0);
        if (ok && !pts[k].feasible) {
            if (out) fprintf(out, "  front[%zu] violates a constraint: FAIL\n", k);
            all = 0;
        }
        all &= ok;
    }
    /* non-dominated: a point better in both objectives by more than the tolerances breaks the front */
    for (size_t a = 0; a < n; a++)
        for (size_t b = 0; b < n; b++) {
            if (a == b || pts[a].ok <= 0 || pts[b].ok <= 0) continue;
            double a1, a2, b1, b2;
            forms(&st, &pts[a], &a1, &a2);
            forms(&st, &pts[b], &b1, &b2);
            if (a1 < b1 - fmax(st.f_tol_rel * fabs(b1), st.f_tol_abs) && a2 < b2 - st.f_tol_rel * fabs(b2)) {
                if (out) fprintf(out, "  front[%zu] dominates front[%zu]: FAIL\n", a, b);
                all = 0;
            }
        }
    if (out) fprintf(out, "%s: %s\n", report_json, all ? "pass" : "FAIL");
    *pass = all;
    free(want), free(pts);
    return EEH_OK;
}

/* ---- the kind (study/core/kind.h) ---- */

static eeh_status kind_run(const study_problem *pb, const eeh_study_options *o, FILE *out, study_outcome *oc,
                           eeh_error *err)
{
    eeh_study_result r;
    const eeh_study *st = pb->st;
    eeh_status s = eeh_study_pareto(st, o, &r, err);
    if (s) return s;
    /* a front is reported even without a point on it */
    oc->found = r.found, oc->interrupted = r.interrupted, oc->wrote = 1;
    if (out && !o->quiet)
        fprintf(out, "front: %zu non-dominated points (%ld dominated removed) between %s and %s\n", r.n_points,
                r.pareto_dominated, st->objective, st->objective2);
    if (out) study_say_counts("pareto", o, &r, oc->wrote, out);
    eeh_study_result_destroy(&r);
    return EEH_OK;
}

const eeh_study_kind study_kind_pareto = {
    .name = "pareto", .report = "pareto.json", .sections = "[variable] [objective] [pareto]", .builtin = 0,
    .locate = 1, .parse = study_problem_parse_study, .release = study_problem_release_study, .jobs = NULL,
    .run = kind_run, .check = pareto_check};
