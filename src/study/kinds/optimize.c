/* optimize.c: the optimisation study: the two-way confirmation, the
 * nominal and robust forms and eeh_study_optimize. The search over the
 * study's designs (objective, constraints, the starts in lockstep) is
 * core/multistart.c's (study_search_run), shared with pareto; the
 * optimisers themselves are core/search.c's. */
#include <math.h>
#include <pthread.h>
#include <stdlib.h>
#include <string.h>

#include "eeh/irregularity.h"
#include "study/core/backend.h"
#include "study/core/internal.h"
#include "study/core/kind.h"
#include "study/core/scenario.h"
#include "study/core/search.h"


/* ---- eeh_study_optimize ---- */

/* The two-way confirmation ([study] confirm = two_way): the search above
 * ran on the one-way fast path (the problem's eeh.coupling = one_way); a
 * local polish in two-way coupling, started at the one-way optimum with a
 * first step of confirm_step of each range, then gives the optimum that is
 * reported. It has its own engine (cache and journal-confirm.tsv: a design
 * has another value two-way), so --resume covers it as well. */
static eeh_status confirm(const eeh_study *st, const eeh_study_options *o, eeh_study_result *r, eeh_error *err)
{
    eeh_study *two = malloc(sizeof *two);
    if (!two) return eeh_fail(err, EEH_E_NOMEM, "out of memory");
    *two = *st;
    eeh_status rs = eeh_params_set(&two->base, "eeh.coupling", "two_way", err);
    two->algorithm = -1;
    if (two->local < 0) two->local = study_alg_default(1);
    two->local_maxeval = st->confirm_maxeval;
    two->local_step = st->confirm_step;
    two->starts = 1; /* one polish: the backend's workers run the scenarios of each design */
    for (size_t i = 0; i < st->n_var; i++) two->var[i].initial = r->best.x[i];
    study_engine *e = NULL;
    if (rs == EEH_OK) rs = study_engine_create(&e, two, o, "confirm", NULL, st->confirm_maxeval, err);
    if (rs) {
        free(two);
        return rs;
    }
    study_search s = {two, two->algorithm, two->local, 0, 0, 0, 0};
    char text[1][96];
    eeh_study_point best;
    int any = 0;
    int code = 0;
    rs = study_search_run(e, &s, &best, &any, text, &code, err);
    if (rs == EEH_OK) rs = study_engine_error(e, err);
    if (rs == EEH_OK && any) {
        /* the two-way value at exactly the search optimum: the polish's
         * first point when that is x0, else (BOBYQA moves an x0 within its
         * first step of a bound away from it) evaluated now, after the
         * polish, so the journal of an x0 off the bounds is as it was */
        eeh_study_point *pts;
        size_t n;
        int have = 0;
        if ((pts = study_all_points(e, &n)))
            for (size_t i = 0; i < n && !have; i++)
                if (!memcmp(pts[i].x, r->best.x, st->n_var * sizeof *r->best.x)) r->confirm_start = pts[i], have = 1;
        free(pts);
        if (!have && !study_stopped(e)) {
            study_eval_one(e, r->best.x, &r->confirm_start);
            rs = study_engine_error(e, err);
            /* better than every point of the polish: it is the two-way optimum */
            if (rs == EEH_OK && r->confirm_start.ok > 0 && study_point_better(two, &r->confirm_start, &best))
                best = r->confirm_start;
        }
        r->status_code = code;
        r->search_best = r->best;
        r->best = best;
        r->confirmed = 1;
        if (rs == EEH_OK && st->n_scen) rs = study_scenarios_new(e, st, best.x, &r->scen_best, err);
    }
    r->confirm_counts = study_counts(e);
    r->confirm_time = study_elapsed(e);
    r->counts.simulated += r->confirm_counts.simulated;
    r->counts.resumed += r->confirm_counts.resumed;
    r->counts.cache_hits += r->confirm_counts.cache_hits;
    r->counts.failed += r->confirm_counts.failed;
    r->counts.journal_bad += r->confirm_counts.journal_bad;
    r->wall_time += r->confirm_time;
    if (study_stopped(e)) r->interrupted = 1;
    study_engine_destroy(e);
    free(two);
    return rs;
}

static eeh_status nominal(const eeh_study *st, const eeh_study_options *o, eeh_study_result *r, eeh_error *err);

/* t0: the backend's tally when the study command began (its counts: what
 * every engine of the study did since, the confirmation and nominal
 * comparison included) */
static eeh_status optimize_one(const eeh_study *st, const eeh_study_options *o, const study_backend_tally *t0,
                               eeh_study_result *r, eeh_error *err)
{
    study_engine *e;
    double budget = (double)st->starts * (st->maxeval + (st->local >= 0 ? st->local_maxeval : 0));
    eeh_status rs = study_engine_create(&e, st, o, "optimize", NULL, budget, err);
    if (rs) return rs;
    study_search s = {st, st->algorithm, st->local, 0, 0, 0, 0};
    char(*text)[96] = calloc((size_t)st->starts, sizeof *text);
    if (!text) {
        study_engine_destroy(e);
        return eeh_fail(err, EEH_E_NOMEM, "out of memory");
    }
    rs = study_search_run(e, &s, &r->best, &r->found, text, &r->status_code, err);
    r->search_evals = study_engine_seq_asked(e); /* not the journal's last seq: on --resume it may be a slice's */

    /* objective along each variable through the optimum over the whole
     * search range (report plots): slice_points evenly in the search space
     * (log10 for log variables) plus the optimum itself; evaluations after
     * search_evals, so the convergence plot leaves them out */
    study_slice slices[EEH_STUDY_MAX_VARS];
    memset(slices, 0, sizeof slices);
    if (rs == EEH_OK && r->found && st->slice_points > 1 && !study_stopped(e)) {
        /* every variable's slice in one batch (variable by variable, in order) */
        size_t np = (size_t)st->slice_points, nv = st->n_var, per = np + 1;
        double *xs = malloc(nv * per * nv * sizeof *xs);
        eeh_study_point *pts = malloc(nv * per * sizeof *pts);
        if (!xs || !pts) rs = eeh_fail(err, EEH_E_NOMEM, "out of memory");
        size_t m = 0;
        for (size_t i = 0; i < nv && rs == EEH_OK; i++) {
            double uc = study_x_to_u(&st->var[i], r->best.x[i]);
            size_t m0 = m;
            for (size_t j = 0; j < np; j++) {
                double u = (double)j / (double)(np - 1);
                if (m - m0 == j && uc < u) { /* the optimum, in order */
                    memcpy(xs + m * nv, r->best.x, nv * sizeof *xs);
                    m++;
                }
                memcpy(xs + m * nv, r->best.x, nv * sizeof *xs);
                xs[m * nv + i] = study_u_to_x(&st->var[i], u);
                m++;
            }
            if (m - m0 == np) memcpy(xs + m++ * nv, r->best.x, nv * sizeof *xs);
            slices[i].n = m - m0;
        }
        if (rs == EEH_OK) study_eval_batch(e, xs, m, pts); /* a stop leaves "stopped" points */
        for (size_t i = 0, k = 0; i < nv && rs == EEH_OK; i++)
            for (size_t j = 0; j < slices[i].n; j++, k++) {
                slices[i].x[j] = xs[k * nv + i];
                slices[i].f[j] = pts[k].ok ? pts[k].f : NAN;
            }
        free(xs), free(pts);
    }
    if (rs == EEH_OK) rs = study_engine_error(e, err);
    r->interrupted = study_stopped(e);
    r->counts = study_counts(e);
    r->wall_time = study_elapsed(e);
    r->all = study_all_points(e, &r->n_all);
    int do_confirm = rs == EEH_OK && st->confirm && r->found && !r->interrupted;
    if (rs == EEH_OK && st->n_scen && r->found && !do_confirm) rs = study_scenarios_new(e, st, r->best.x, &r->scen_best, err);
    study_engine_destroy(e);
    if (do_confirm) rs = confirm(st, o, r, err);
    if (r->interrupted) r->status_code = SEARCH_FORCED_STOP;
    if (rs == EEH_OK && !r->found && !r->interrupted) rs = study_no_success(st, r, err);
    if (rs == EEH_OK && st->n_scen && st->nominal && r->found && !r->interrupted) {
        double tn = study_now(); /* the comparison is part of the study's time (and its jobs of job_time) */
        rs = nominal(st, o, r, err);
        r->wall_time += study_now() - tn;
        if (r->interrupted) r->status_code = SEARCH_FORCED_STOP; /* stopped in the nominal comparison */
    }
    study_backend_count(o->backend, t0, &r->counts);
    if (rs == EEH_OK && o && o->out_dir && r->found) {
        const char *tp[EEH_STUDY_MAX_VARS + 1];
        (void)tp;
        char **lines = malloc(((size_t)st->starts + 1) * sizeof *lines);
        if (lines) {
            for (int k = 0; k < st->starts; k++) lines[k] = text[k];
            lines[st->starts] = NULL;
            rs = study_report_optimize(st, o, r, st->slice_points > 1 ? slices : NULL, (const char *const *)lines, err);
            free(lines);
        }
    }
    free(text);
    return rs;
}

/* A copy of st without scenarios: the base problem alone. */
static eeh_study *base_study(const eeh_study *st, int two_way, eeh_error *err)
{
    eeh_study *b = malloc(sizeof *b);
    if (!b) {
        eeh_fail(err, EEH_E_NOMEM, "out of memory");
        return NULL;
    }
    *b = *st;
    b->n_scen = 0;
    b->n_vary = 0;
    if (two_way) {
        b->base.coupling = EEH_COUPLING_TWO_WAY;
        b->confirm = 0;
    }
    return b;
}

/* The nominal comparison of a study with scenarios ([scenarios] nominal):
 * the same search on the base problem alone (reported in OUT/nominal/),
 * then the nominal optimum over the scenarios and the robust optimum on the
 * base problem, both in the coupling of the reported optimum. Every run
 * shares the study's companion store. */
static eeh_status nominal(const eeh_study *st, const eeh_study_options *o, eeh_study_result *r, eeh_error *err)
{
    eeh_study *b = base_study(st, 0, err);
    if (!b) return EEH_E_NOMEM;
    eeh_study_options on = *o;
    char dir[EEH_PATH_LEN + 16];
    if (o->out_dir) {
        snprintf(dir, sizeof dir, "%s/nominal", o->out_dir);
        on.out_dir = dir;
    }
    eeh_study_result rn;
    eeh_status rs = eeh_study_optimize(b, &on, &rn, err);
    if (rs == EEH_OK && rn.interrupted) r->interrupted = 1; /* a stop in it stops the study: --resume goes on */
    if (rs == EEH_OK && !rn.found && !rn.interrupted)
        rs = eeh_fail(err, EEH_E_DIVERGED, "nominal optimisation: no evaluation succeeded");
    if (rs == EEH_OK && !rn.interrupted) {
        r->nominal = rn.best;
        r->has_nominal = 1;
    }
    /* its evaluations, split as its own engine counted them (on --resume
     * some come from OUT/nominal's journal: nfev the same as uninterrupted) */
    long extra = rs == EEH_OK ? rn.counts.simulated : 0;
    if (rs == EEH_OK) r->counts.resumed += rn.counts.resumed;
    eeh_study_result_destroy(&rn);
    free(b);
    if (rs) return rs;
    if (r->interrupted) { /* no nominal optimum yet: nothing to compare */
        r->counts.simulated += extra;
        return EEH_OK;
    }

    /* cross evaluations, in the reported optimum's coupling */
    eeh_study *sc = malloc(sizeof *sc), *b2 = base_study(st, r->confirmed, err);
    if (!sc || !b2) {
        free(sc), free(b2);
        return eeh_fail(err, EEH_E_NOMEM, "out of memory");
    }
    *sc = *st;
    if (r->confirmed) {
        sc->base.coupling = EEH_COUPLING_TWO_WAY;
        sc->confirm = 0;
    }
    eeh_study_options ox = *o;
    ox.out_dir = NULL;
    ox.resume = 0;
    study_engine *e = NULL;
    rs = study_engine_create(&e, sc, &ox, "nominal", NULL, 1, err);
    if (rs == EEH_OK) {
        if (study_eval_one(e, r->nominal.x, &r->nominal_agg)) r->interrupted = 1;
        rs = study_engine_error(e, err);
        if (rs == EEH_OK) rs = study_scenarios_new(e, sc, r->nominal.x, &r->scen_nominal, err);
        extra += study_counts(e).simulated;
        study_engine_destroy(e);
    }
    if (rs == EEH_OK) rs = study_engine_create(&e, b2, &ox, "nominal", NULL, 1, err);
    if (rs == EEH_OK) {
        if (study_eval_one(e, r->best.x, &r->best_at_base)) r->interrupted = 1;
        rs = study_engine_error(e, err);
        extra += study_counts(e).simulated;
        study_engine_destroy(e);
    }
    r->counts.simulated += extra;
    free(sc), free(b2);
    return rs;
}

eeh_status eeh_study_optimize(const eeh_study *st, const eeh_study_options *o, eeh_study_result *r, eeh_error *err)
{
    memset(r, 0, sizeof *r);
    study_lock lk;
    eeh_status rs = study_vars_effective(st, err);
    if (rs) return rs;
    rs = study_lock_out(&lk, o, err);
    if (rs) return rs;
    eeh_study_options oo = {0};
    if (o) oo = *o;
    eeh_companions *cc = NULL;
    if (!oo.companions && !oo.backend) rs = eeh_companions_create(&cc, study_companions_bound(st), err);
    study_backend_ref bref = {0};
    if (cc) oo.companions = cc;
    if (!rs) rs = study_backend_acquire(&bref, st, NULL, &oo, err); /* one pool for every engine of the study */
    if (!rs) {
        oo.backend = bref.b;
        study_backend_tally t0 = bref.b->tally;
        rs = optimize_one(st, &oo, &t0, r, err);
    }
    study_backend_release(&bref);
    eeh_companions_destroy(cc);
    study_unlock_out(&lk, rs);
    if (rs) eeh_study_result_destroy(r); /* on error nothing is left to free */
    return rs;
}

/* ---- the kind (study/core/kind.h) ---- */

static eeh_status kind_run(const study_problem *pb, const eeh_study_options *o, FILE *out, study_outcome *oc,
                           eeh_error *err)
{
    eeh_study_result r;
    eeh_status s = eeh_study_optimize(pb->st, o, &r, err);
    if (s) return s;
    oc->found = r.found, oc->interrupted = r.interrupted, oc->wrote = r.found;
    if (out && !o->quiet) {
        if (r.found) study_say_best(pb->st, &r.best, "optimum", out);
        else fprintf(out, "no successful evaluation before the interruption\n");
    }
    if (out) study_say_counts("optimize", o, &r, oc->wrote, out);
    eeh_study_result_destroy(&r);
    return EEH_OK;
}

const eeh_study_kind study_kind_optimize = {
    .name = "optimize", .report = "report.json", .sections = "[variable] [objective]", .builtin = 1, .locate = 1,
    .parse = study_problem_parse_study, .release = study_problem_release_study, .jobs = NULL, .run = kind_run,
    .check = study_check_optimize};
