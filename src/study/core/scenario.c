/* scenario.c: scenarios, their aggregates and the [traffic] figures
 * (study/core/scenario.h; format: docs/study-format.md, "Designing for
 * service").
 *
 * Sections:
 *   [scenario NAME]  set = KEY=VALUE, ...   (study/core/overrides.h)
 *                    weight = W             (> 0, default 1)
 *                    trains_per_day = N     (1/day, > 0: this scenario's trains; then the weight is N)
 *   [scenarios]      vary = KEY: v1 v2 ...; KEY: v1 v2 ...   (cross product, at most 4 keys)
 *                    weights = uniform | KEY: w1 w2 ...; KEY: ...   (grid point weight = product)
 *                    nominal = yes | no     (optimize: also the base problem alone, compared)
 *   [traffic]        trains_per_day = N     (1/day, all scenarios together)
 * On these lines the problem reader keeps ';' in the value (only " #"
 * starts a comment there: src/io/problem.c, list_key). */
#include <float.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "observe/harvest.h"
#include "study/core/internal.h"
#include "study/core/scenario.h"

#define SECONDS_PER_DAY 86400.0

int study_scen_section(const char *section)
{
    return !strncmp(section, "scenario ", 9) || !strcmp(section, "scenarios") || !strcmp(section, "traffic");
}

static int number(const char *s, double *v)
{
    return eeh_parse_number(s, v, NULL);
}

/* ---- aggregates ---- */

eeh_status study_aggregate_parse(const char *file, const eeh_problem_entry *en, int constraint, int *agg, double *p,
                                 eeh_error *err)
{
    const char *v = en->value;
    const char *allowed = constraint ? "allowed worst, mean, min, max, quantile:P (0 <= P <= 1) or cvar:A (0 < A <= 1)"
                                     : "allowed mean, min, max, quantile:P (0 <= P <= 1) or cvar:A (0 < A <= 1)";
    *p = 0;
    if (!strcmp(v, "mean")) return *agg = EEH_AGG_MEAN, EEH_OK;
    if (!strcmp(v, "min")) return *agg = EEH_AGG_MIN, EEH_OK;
    if (!strcmp(v, "max")) return *agg = EEH_AGG_MAX, EEH_OK;
    if (constraint && !strcmp(v, "worst")) return *agg = EEH_AGG_WORST, EEH_OK;
    if (!strncmp(v, "quantile:", 9)) {
        if (!number(v + 9, p) || *p < 0 || *p > 1) return study_entry_fail(file, en, err, "%s", allowed);
        return *agg = EEH_AGG_QUANTILE, EEH_OK;
    }
    if (!strncmp(v, "cvar:", 5)) {
        if (!number(v + 5, p) || !(*p > 0) || *p > 1) return study_entry_fail(file, en, err, "%s", allowed);
        return *agg = EEH_AGG_CVAR, EEH_OK;
    }
    return study_entry_fail(file, en, err, "%s", allowed);
}

void study_aggregate_text(int agg, double p, char *buf, size_t n)
{
    switch (agg) {
    case EEH_AGG_MIN: snprintf(buf, n, "min"); break;
    case EEH_AGG_MAX: snprintf(buf, n, "max"); break;
    case EEH_AGG_QUANTILE: snprintf(buf, n, "quantile:%g", p); break;
    case EEH_AGG_CVAR: snprintf(buf, n, "cvar:%g", p); break;
    case EEH_AGG_WORST: snprintf(buf, n, "worst"); break;
    default: snprintf(buf, n, "mean"); break;
    }
}

typedef struct vw {
    double v, w;
} vw;

static int by_v(const void *a, const void *b)
{
    double x = ((const vw *)a)->v, y = ((const vw *)b)->v;
    return (x > y) - (x < y);
}

double study_aggregate(int agg, double p, int worst_high, const double *v, const double *w, size_t n)
{
    if (n == 0) return NAN;
    for (size_t j = 0; j < n; j++)
        if (!isfinite(v[j])) return NAN; /* a figure missing in one scenario has no aggregate */
    if (agg == EEH_AGG_MIN || agg == EEH_AGG_MAX || (agg == EEH_AGG_WORST)) {
        int hi = agg == EEH_AGG_MAX || (agg == EEH_AGG_WORST && worst_high);
        double r = v[0];
        for (size_t j = 1; j < n; j++) r = hi ? fmax(r, v[j]) : fmin(r, v[j]);
        return r;
    }
    if (agg == EEH_AGG_MEAN) {
        double s = 0;
        for (size_t j = 0; j < n; j++) s += w[j] * v[j];
        return s;
    }
    vw *a = malloc(n * sizeof *a);
    if (!a) return NAN;
    for (size_t j = 0; j < n; j++) a[j].v = v[j], a[j].w = w[j];
    qsort(a, n, sizeof *a, by_v); /* ascending; ties keep no order but have equal v */
    double r = NAN;
    if (agg == EEH_AGG_QUANTILE) {
        double cum = 0;
        r = a[n - 1].v;
        for (size_t k = 0; k < n; k++) {
            cum += a[k].w;
            if (cum >= p - 1e-12) {
                r = a[k].v;
                break;
            }
        }
    } else { /* CVaR: mean over the worst fraction p of the weight */
        double left = p, s = 0;
        for (size_t i = 0; i < n && left > 0; i++) {
            const vw *x = &a[worst_high ? n - 1 - i : i];
            double take = fmin(x->w, left);
            s += take * x->v;
            left -= take;
        }
        r = s / (p - fmax(left, 0.0));
    }
    free(a);
    return r;
}

void study_scen_weights(const eeh_study *st, double *w)
{
    size_t n = st->n_scen;
    double big = 0, sum = 0;
    for (size_t j = 0; j < n; j++) big = fmax(big, st->scen[j].weight);
    for (size_t j = 0; j < n; j++) sum += (w[j] = st->scen[j].weight / big); /* each in (0, 1], sum in [1, n] */
    for (size_t j = 0; j < n; j++) w[j] /= sum;
}

/* ---- building the scenarios ---- */

typedef struct list {
    char key[EEH_STUDY_NAME_LEN];
    size_t n;
    char val[64][STUDY_OVERRIDE_VALUE_LEN];
} list;

/* "KEY: v1 v2 ...; KEY: ..." -> lists; values separated by blanks or commas. */
static eeh_status parse_lists(const char *file, const eeh_problem_entry *en, list *ls, size_t *nls, size_t max,
                              eeh_error *err)
{
    char buf[sizeof en->value];
    snprintf(buf, sizeof buf, "%s", en->value);
    *nls = 0;
    char *save = NULL;
    for (char *part = strtok_r(buf, ";", &save); part; part = strtok_r(NULL, ";", &save)) {
        char *colon = strchr(part, ':');
        if (!colon) return study_entry_fail(file, en, err, "'%s' is not KEY: v1 v2 ... (lists separated by ';')", part);
        *colon = '\0';
        char *k = part;
        while (*k == ' ' || *k == '\t') k++;
        char *ke = k + strlen(k);
        while (ke > k && (ke[-1] == ' ' || ke[-1] == '\t')) *--ke = '\0';
        if (*nls == max) return study_entry_fail(file, en, err, "at most %zu lists", max);
        list *l = &ls[*nls];
        memset(l, 0, sizeof *l);
        if (!k[0] || strlen(k) >= sizeof l->key) return study_entry_fail(file, en, err, "a list without its KEY");
        for (size_t i = 0; i < *nls; i++)
            if (!strcmp(ls[i].key, k) || eeh_param_same(ls[i].key, k))
                return study_entry_fail(file, en, err, "key '%s' listed twice%s%s", k, strcmp(ls[i].key, k) ? " (as " : "",
                                        strcmp(ls[i].key, k) ? ls[i].key : "");
        snprintf(l->key, sizeof l->key, "%s", k);
        char *s2 = NULL;
        for (char *t = strtok_r(colon + 1, " \t,", &s2); t; t = strtok_r(NULL, " \t,", &s2)) {
            if (l->n == sizeof l->val / sizeof l->val[0])
                return study_entry_fail(file, en, err, "at most %zu values for '%s'", sizeof l->val / sizeof l->val[0], k);
            if (strlen(t) >= sizeof l->val[0]) return study_entry_fail(file, en, err, "value '%.20s...' too long", t);
            snprintf(l->val[l->n++], sizeof l->val[0], "%s", t);
        }
        if (l->n == 0) return study_entry_fail(file, en, err, "empty list for '%s'; allowed one or more values", k);
        (*nls)++;
    }
    if (*nls == 0) return study_entry_fail(file, en, err, "empty; allowed KEY: v1 v2 ...; KEY: v1 v2 ...");
    return EEH_OK;
}

static const eeh_problem_entry *find_entry(const eeh_problem *pb, const char *section, const char *key)
{
    for (size_t i = 0; i < pb->n_extra; i++)
        if (!strcmp(pb->extra[i].section, section) && !strcmp(pb->extra[i].key, key)) return &pb->extra[i];
    return NULL;
}

/* The design variable key sets (itself or through an alias), or NULL. */
static const char *is_var(const eeh_study *st, const char *key)
{
    for (size_t i = 0; i < st->n_var; i++)
        if (eeh_param_same(st->var[i].key, key)) return st->var[i].key;
    return NULL;
}

/* Parse a set text for validation; refuse design variables in it. */
static eeh_status check_set(const eeh_study *st, const char *file, const eeh_problem_entry *en, const char *text,
                            eeh_error *err)
{
    study_overrides ov;
    eeh_status s = study_overrides_parse(&ov, file, en, text, &st->base, err);
    if (s) return s;
    for (size_t i = 0; i < ov.n; i++) {
        const char *var = is_var(st, ov.key[i]);
        if (var && !strcmp(var, ov.key[i]))
            return study_entry_fail(file, en, err, "'%s' is a design variable of this study; a scenario may not set it", ov.key[i]);
        if (var)
            return study_entry_fail(file, en, err, "'%s' sets %s, a design variable of this study ([variable %s]); a "
                                    "scenario may not set it", ov.key[i], var, var);
    }
    return EEH_OK;
}

static eeh_status positive(const char *file, const eeh_problem_entry *en, double *v, eeh_error *err)
{
    if (!number(en->value, v)) return study_entry_fail(file, en, err, "not a number");
    if (!(*v > 0)) return study_entry_fail(file, en, err, "allowed a number > 0");
    return EEH_OK;
}

static eeh_status named(eeh_study *st, const eeh_problem *pb, const char *file, int *any_trains, int *all_trains,
                        eeh_error *err)
{
    eeh_status s;
    for (size_t i = 0; i < pb->n_extra; i++) {
        const eeh_problem_entry *en = &pb->extra[i];
        if (strncmp(en->section, "scenario ", 9)) continue;
        const char *name = en->section + 9;
        size_t j;
        for (j = 0; j < st->n_scen; j++)
            if (!strcmp(st->scen[j].name, name)) break;
        if (j == st->n_scen) {
            if (st->n_scen == EEH_STUDY_MAX_SCENARIOS)
                return study_entry_fail(file, en, err, "at most %d scenarios", EEH_STUDY_MAX_SCENARIOS);
            if (!name[0] || strlen(name) >= EEH_STUDY_NAME_LEN)
                return study_entry_fail(file, en, err, "a scenario needs a name of 1 to %d characters", EEH_STUDY_NAME_LEN - 1);
            eeh_study_scenario *sc = &st->scen[st->n_scen++];
            memset(sc, 0, sizeof *sc);
            snprintf(sc->name, sizeof sc->name, "%s", name);
            sc->weight = 1;
            sc->trains_per_day = NAN;
            for (int k = 0; k < 4; k++) sc->vary_value[k] = NAN;
            sc->line = en->line;
        }
        eeh_study_scenario *sc = &st->scen[j];
        if (!strcmp(en->key, "set")) {
            if (strlen(en->value) >= sizeof sc->set) return study_entry_fail(file, en, err, "longer than %zu characters", sizeof sc->set - 1);
            if ((s = check_set(st, file, en, en->value, err))) return s;
            snprintf(sc->set, sizeof sc->set, "%s", en->value);
            sc->line = en->line;
        } else if (!strcmp(en->key, "weight")) {
            if ((s = positive(file, en, &sc->weight, err))) return s;
        } else if (!strcmp(en->key, "trains_per_day")) {
            if ((s = positive(file, en, &sc->trains_per_day, err))) return s;
            const eeh_problem_entry *w = find_entry(pb, en->section, "weight");
            if (w) return study_entry_fail(file, w, err, "give weight or trains_per_day, not both (the trains are the weight)");
            sc->weight = sc->trains_per_day;
        } else {
            return study_entry_fail(file, en, err, "unknown key; allowed set, weight, trains_per_day");
        }
    }
    *any_trains = 0, *all_trains = 1;
    for (size_t j = 0; j < st->n_scen; j++) {
        if (isfinite(st->scen[j].trains_per_day)) *any_trains = 1;
        else *all_trains = 0;
    }
    return EEH_OK;
}

static eeh_status grid(eeh_study *st, const eeh_problem *pb, const char *file, eeh_error *err)
{
    const eeh_problem_entry *vary = find_entry(pb, "scenarios", "vary");
    const eeh_problem_entry *wts = find_entry(pb, "scenarios", "weights");
    for (size_t i = 0; i < pb->n_extra; i++) {
        const eeh_problem_entry *en = &pb->extra[i];
        if (strcmp(en->section, "scenarios")) continue;
        if (strcmp(en->key, "vary") && strcmp(en->key, "weights") && strcmp(en->key, "nominal"))
            return study_entry_fail(file, en, err, "unknown key; allowed vary, weights, nominal");
        if (!strcmp(en->key, "nominal")) {
            if (!strcmp(en->value, "yes")) st->nominal = 1;
            else if (!strcmp(en->value, "no")) st->nominal = 0;
            else return study_entry_fail(file, en, err, "allowed yes or no");
        }
    }
    if (!vary) {
        if (wts) return study_entry_fail(file, wts, err, "weights need a grid: add vary = KEY: v1 v2 ... to [scenarios]");
        return EEH_OK;
    }
    list *ls = calloc(4, sizeof *ls), *wl = calloc(4, sizeof *wl);
    eeh_status s = EEH_OK;
    size_t nl = 0, nw = 0;
    double (*w)[64] = calloc(4, sizeof *w);
    if (!ls || !wl || !w) {
        s = eeh_fail(err, EEH_E_NOMEM, "out of memory");
        goto done;
    }
    if ((s = parse_lists(file, vary, ls, &nl, 4, err))) goto done;
    size_t total = 1;
    for (size_t k = 0; k < nl; k++) {
        char one[STUDY_OVERRIDE_KEY_LEN + STUDY_OVERRIDE_VALUE_LEN + 2];
        for (size_t v = 0; v < ls[k].n; v++) {
            snprintf(one, sizeof one, "%s=%s", ls[k].key, ls[k].val[v]);
            if ((s = check_set(st, file, vary, one, err))) goto done;
            w[k][v] = 1.0;
        }
        total *= ls[k].n;
        if (total + st->n_scen > EEH_STUDY_MAX_SCENARIOS) {
            s = study_entry_fail(file, vary, err, "more than %d scenarios in all", EEH_STUDY_MAX_SCENARIOS);
            goto done;
        }
        snprintf(st->vary_key[k], sizeof st->vary_key[k], "%s", ls[k].key);
    }
    st->n_vary = nl;
    if (wts && strcmp(wts->value, "uniform")) {
        if ((s = parse_lists(file, wts, wl, &nw, 4, err))) goto done;
        for (size_t q = 0; q < nw; q++) {
            size_t k;
            for (k = 0; k < nl; k++)
                if (!strcmp(ls[k].key, wl[q].key)) break;
            if (k == nl) {
                s = study_entry_fail(file, wts, err, "'%s' is not a key of vary", wl[q].key);
                goto done;
            }
            if (wl[q].n != ls[k].n) {
                s = study_entry_fail(file, wts, err, "%zu weights for '%s', which varies over %zu values", wl[q].n, wl[q].key,
                        ls[k].n);
                goto done;
            }
            for (size_t v = 0; v < wl[q].n; v++)
                if (!number(wl[q].val[v], &w[k][v]) || !(w[k][v] > 0)) {
                    s = study_entry_fail(file, wts, err, "weight '%s' of '%s': allowed a number > 0", wl[q].val[v], wl[q].key);
                    goto done;
                }
        }
    }
    /* the cross product, first key slowest */
    for (size_t g = 0; g < total; g++) {
        eeh_study_scenario *sc = &st->scen[st->n_scen];
        memset(sc, 0, sizeof *sc);
        snprintf(sc->name, sizeof sc->name, "g%zu", g + 1);
        sc->weight = 1;
        sc->trains_per_day = NAN;
        sc->line = vary->line;
        for (int k = 0; k < 4; k++) sc->vary_value[k] = NAN;
        size_t rem = g, used = 0;
        size_t idx[4];
        for (size_t k = nl; k-- > 0;) {
            idx[k] = rem % ls[k].n;
            rem /= ls[k].n;
        }
        for (size_t k = 0; k < nl; k++) {
            int wr = snprintf(sc->set + used, sizeof sc->set - used, "%s%s=%s", k ? ", " : "", ls[k].key,
                              ls[k].val[idx[k]]);
            if (wr < 0 || (size_t)wr >= sizeof sc->set - used) {
                s = study_entry_fail(file, vary, err, "a grid point's list is longer than %zu characters", sizeof sc->set - 1);
                goto done;
            }
            used += (size_t)wr;
            sc->weight *= w[k][idx[k]];
            double x;
            if (number(ls[k].val[idx[k]], &x)) sc->vary_value[k] = x;
        }
        if (!(sc->weight >= DBL_MIN && sc->weight <= DBL_MAX)) {
            /* a product of per-value weights beyond the doubles (1e-200 x
             * 1e-200): only ratios matter, so say how to scale them */
            s = study_entry_fail(file, wts ? wts : vary, err,
                                 "the weight of grid point %s (%s), the product of its per-value weights, is %g: outside "
                                 "the doubles' range [%g, %g]; only the ratios of weights matter: scale each list so its "
                                 "largest weight is 1",
                                 sc->name, sc->set, sc->weight, DBL_MIN, DBL_MAX);
            goto done;
        }
        /* the combination passes the cross-key checks */
        if ((s = check_set(st, file, vary, sc->set, err))) goto done;
        st->n_scen++;
    }
done:
    free(ls), free(wl), free(w);
    return s;
}

eeh_status study_scen_build(eeh_study *st, const eeh_problem *pb, const char *file, eeh_error *err)
{
    eeh_status s;
    int any_trains = 0, all_trains = 1;
    st->trains_per_day = NAN;
    st->nominal = 1;
    if ((s = named(st, pb, file, &any_trains, &all_trains, err))) return s;
    size_t n_named = st->n_scen;
    if ((s = grid(st, pb, file, err))) return s;
    const eeh_problem_entry *tr = NULL;
    for (size_t i = 0; i < pb->n_extra; i++) {
        const eeh_problem_entry *en = &pb->extra[i];
        if (strcmp(en->section, "traffic")) continue;
        if (strcmp(en->key, "trains_per_day")) return study_entry_fail(file, en, err, "unknown key; allowed trains_per_day");
        if ((s = positive(file, en, &st->trains_per_day, err))) return s;
        tr = en;
    }
    if (any_trains) {
        const eeh_problem_entry *first = NULL;
        for (size_t i = 0; i < pb->n_extra && !first; i++)
            if (!strncmp(pb->extra[i].section, "scenario ", 9) && !strcmp(pb->extra[i].key, "trains_per_day"))
                first = &pb->extra[i];
        if (tr) return study_entry_fail(file, tr, err, "the scenarios give their trains_per_day; remove this total or theirs");
        if (!all_trains || st->n_scen != n_named)
            return study_entry_fail(file, first, err, "every scenario needs trains_per_day once one has it (grid points cannot: "
                                         "use [traffic] trains_per_day and weights)");
        st->trains_per_day = 0;
        for (size_t j = 0; j < st->n_scen; j++) st->trains_per_day += st->scen[j].trains_per_day;
    } else if (isfinite(st->trains_per_day) && st->n_scen) {
        double w[EEH_STUDY_MAX_SCENARIOS];
        study_scen_weights(st, w);
        for (size_t j = 0; j < st->n_scen; j++) st->scen[j].trains_per_day = st->trains_per_day * w[j];
    }
    /* one value per figure in the reduced summary: a constrained figure
     * that is also the objective (or the Pareto figure) needs one aggregate */
    for (size_t k = 0; k < st->n_con && st->n_scen; k++) {
        const eeh_study_con *c = &st->con[k];
        int same_obj = !strcmp(c->figure, st->objective) || (st->objective2[0] && !strcmp(c->figure, st->objective2));
        if (same_obj && !(c->aggregate == st->aggregate && c->aggregate_p == st->aggregate_p))
            return eeh_fail(err, EEH_E_INPUT,
                            "%s:%d: [constraint %s]: over scenarios a figure has one aggregate; give this constraint "
                            "aggregate = the objective's",
                            file, c->line, c->figure);
    }
    return EEH_OK;
}

/* ---- evaluation ---- */

struct study_scen {
    const eeh_study *st;
    eeh_study_eval_fn eval;
    void *user;
    size_t n;
    study_overrides *ov; /* n */
};

eeh_status study_scen_create(study_scen **out, const eeh_study *st, eeh_study_eval_fn eval,
                             void *user, eeh_error *err)
{
    study_scen *sc = calloc(1, sizeof *sc);
    if (!sc) return eeh_fail(err, EEH_E_NOMEM, "out of memory");
    sc->st = st, sc->eval = eval, sc->user = user, sc->n = st->n_scen;
    if (sc->n && !(sc->ov = calloc(sc->n, sizeof *sc->ov))) {
        free(sc);
        return eeh_fail(err, EEH_E_NOMEM, "out of memory");
    }
    for (size_t j = 0; j < sc->n; j++) {
        /* validated by study_scen_build; parsed again here (the public
         * eeh_study keeps the text) */
        eeh_status s = study_overrides_parse(&sc->ov[j], st->path[0] ? st->path : "(study)", NULL, st->scen[j].set,
                                             &st->base, err);
        if (s) {
            eeh_error_prefix(err, "scenario %s: ", st->scen[j].name);
            study_scen_destroy(sc);
            return s;
        }
    }
    *out = sc;
    return EEH_OK;
}

void study_scen_destroy(study_scen *sc)
{
    if (!sc) return;
    free(sc->ov);
    free(sc);
}

size_t study_scen_count(const study_scen *sc) { return sc->n; }

eeh_status study_scen_params(const study_scen *sc, size_t j, const eeh_params *p, eeh_params *out, eeh_error *err)
{
    *out = *p;
    eeh_status s = study_overrides_apply(&sc->ov[j], out, err);
    if (s == EEH_OK) s = eeh_params_check(out, err);
    return s;
}

void study_scen_traffic(const eeh_study *st, const eeh_params *p, eeh_summary *s)
{
    if (!isfinite(st->trains_per_day)) return;
    eeh_harv_traffic(st->trains_per_day, s);
    if (isfinite(s->energy)) {
        s->energy_per_day = st->trains_per_day * s->energy;
        s->power_day_mean = s->energy_per_day / SECONDS_PER_DAY;
    }
    eeh_harv_node(p, s);
}

eeh_status study_scen_job(const study_scen *sc, eeh_evaluator *ev, const eeh_params *p, eeh_summary *s, eeh_error *err)
{
    eeh_status r = sc->eval ? sc->eval(sc->user, p, s, err) : eeh_evaluate(ev, p, NULL, s, err);
    if (r == EEH_OK) study_scen_traffic(sc->st, p, s);
    return r;
}

void study_scen_reduce(const eeh_study *st, const eeh_summary *per, eeh_summary *s)
{
    size_t n = st->n_scen, nf;
    const eeh_summary_info *t = eeh_summary_table(&nf);
    double *v = malloc(2 * n * sizeof *v);
    eeh_summary_clear(s);
    if (!v) return;
    double *w = v + n;
    study_scen_weights(st, w);
    for (size_t f = 0; f < nf; f++) {
        for (size_t j = 0; j < n; j++) v[j] = *(const double *)((const char *)&per[j] + t[f].offset);
        int agg = st->aggregate, hi = !st->maximize;
        double ap = st->aggregate_p;
        for (size_t k = 0; k < st->n_con; k++)
            if (!strcmp(st->con[k].figure, t[f].name)) {
                const eeh_study_con *c = &st->con[k];
                agg = c->aggregate, ap = c->aggregate_p;
                hi = c->has_max; /* the high values are the bad ones for a max bound */
                if (agg == EEH_AGG_WORST && c->has_max && c->has_min) {
                    /* both bounds: the value with the largest normalised violation */
                    double best = -INFINITY, val = NAN;
                    for (size_t j = 0; j < n; j++) {
                        double sh = (v[j] - c->max) / (c->max != 0 ? fabs(c->max) : 1.0);
                        double sl = (c->min - v[j]) / (c->min != 0 ? fabs(c->min) : 1.0);
                        double g = fmax(sh, sl);
                        if (!isfinite(v[j])) val = NAN, j = n;
                        else if (g > best) best = g, val = v[j];
                    }
                    *(double *)((char *)s + t[f].offset) = val;
                    agg = -1;
                }
                break;
            }
        if (agg < 0) continue;
        *(double *)((char *)s + t[f].offset) = study_aggregate(agg, ap, hi, v, w, n);
    }
    /* the life follows from the aggregated damage (the mean: the traffic
     * mix's Miner sum), not from an aggregate of lives */
    s->life_years = eeh_harv_life_years(s->damage_per_day);
    /* the cost figures add up over the scenarios */
    s->steps = 0, s->wall_time = 0;
    for (size_t j = 0; j < n; j++) s->steps += per[j].steps, s->wall_time += per[j].wall_time;
    free(v);
}
