/* pareto.c: a front between the objective and [pareto] objective2 by the
 * epsilon-constraint method.
 *
 * The two ends are the single-objective optima. Between them, for
 * points - 2 levels eps evenly spaced in the second objective, the first
 * objective is optimised subject to (second objective) <= eps, on the
 * algorithms that take constraints (study_alg_constrained: ISRES /
 * ORIG_DIRECT global, COBYLA local). The
 * candidates are then filtered against every feasible design evaluated in
 * the study: a candidate dominated by any of them is removed and counted. */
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
    .run = kind_run, .check = NULL};
