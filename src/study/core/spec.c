/* spec.c: the study sections of a problem file -> eeh_study.
 *
 * Every rule of docs/study-format.md is checked here, before any
 * evaluation, and every error is one line naming FILE:LINE, the section,
 * the key and what is allowed. */
#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "study/core/internal.h"
#include "study/core/scenario.h"

/* ---- error helpers ---- */

typedef struct ctx {
    const eeh_problem *pb;
    const char *file;
    eeh_error *err;
} ctx;

static eeh_status bad(ctx *c, const eeh_problem_entry *en, const char *fmt, ...)
    __attribute__((format(printf, 3, 4)));
static eeh_status bad(ctx *c, const eeh_problem_entry *en, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    eeh_status s = study_entry_vfail(c->file, en, c->err, fmt, ap);
    va_end(ap);
    return s;
}

eeh_status study_entry_vfail(const char *file, const eeh_problem_entry *en, eeh_error *err, const char *fmt,
                             va_list ap)
{
    char what[400];
    vsnprintf(what, sizeof what, fmt, ap);
    if (en)
        return eeh_fail(err, EEH_E_INPUT, "%s:%d: [%s] %s = '%s': %s", file, en->line, en->section, en->key,
                        en->value, what);
    return eeh_fail(err, EEH_E_INPUT, "%s: %s", file, what);
}

eeh_status study_entry_fail(const char *file, const eeh_problem_entry *en, eeh_error *err, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    eeh_status s = study_entry_vfail(file, en, err, fmt, ap);
    va_end(ap);
    return s;
}

static eeh_status num(ctx *c, const eeh_problem_entry *en, double *v)
{
    if (!eeh_parse_number(en->value, v, NULL))
        return bad(c, en, "not a number (a finite decimal number within the doubles' range)");
    return EEH_OK;
}

static eeh_status num_range(ctx *c, const eeh_problem_entry *en, double lo, int lo_open, double hi, double *v)
{
    eeh_status s = num(c, en, v);
    if (s) return s;
    if ((lo_open ? !(*v > lo) : !(*v >= lo)) || !(*v <= hi))
        return bad(c, en, "allowed %c%g, %g]", lo_open ? '(' : '[', lo, hi);
    return EEH_OK;
}

static eeh_status integer(ctx *c, const eeh_problem_entry *en, double lo, double hi, int *out)
{
    double v;
    eeh_status s = num(c, en, &v);
    if (s) return s;
    if (v != floor(v) || v < lo || v > hi) return bad(c, en, "allowed an integer in [%.0f, %.0f]", lo, hi);
    *out = (int)v;
    return EEH_OK;
}

static eeh_status figure(ctx *c, const eeh_problem_entry *en, const char *name, char *out)
{
    double v;
    eeh_summary s;
    memset(&s, 0, sizeof s);
    if (eeh_summary_get(&s, name, &v, NULL) != EEH_OK)
        return bad(c, en, "unknown summary figure '%s' (the figures are listed in docs/study-format.md)", name);
    snprintf(out, EEH_STUDY_NAME_LEN, "%.*s", EEH_STUDY_NAME_LEN - 1, name);
    return EEH_OK;
}

static eeh_status algorithm(ctx *c, const eeh_problem_entry *en, int local, int *out)
{
    char why[512];
    if (study_alg_parse(en->value, local, out, why, sizeof why)) return bad(c, en, "%s", why);
    return EEH_OK;
}

static int parse_bool_sense(const char *v, int *maximize)
{
    if (strcmp(v, "maximize") == 0 || strcmp(v, "max") == 0) return *maximize = 1, 1;
    if (strcmp(v, "minimize") == 0 || strcmp(v, "min") == 0) return *maximize = 0, 1;
    return 0;
}

/* ---- sections ---- */

static const char *const study_keys =
    "algorithm, local, maxeval, maxtime, xtol_rel, ftol_rel, seed, starts, local_maxeval, local_step, threads, "
    "penalty, slice_points, confirm, confirm_maxeval, confirm_step, invalid";

static eeh_status study_entry(ctx *c, eeh_study *st, const eeh_problem_entry *en)
{
    const char *k = en->key;
    if (!strcmp(k, "algorithm")) return algorithm(c, en, 0, &st->algorithm);
    if (!strcmp(k, "local")) return algorithm(c, en, 1, &st->local);
    if (!strcmp(k, "maxeval")) return integer(c, en, 1, 1e8, &st->maxeval);
    if (!strcmp(k, "local_maxeval")) return integer(c, en, 1, 1e8, &st->local_maxeval);
    if (!strcmp(k, "maxtime")) return num_range(c, en, 0, 0, 1e9, &st->maxtime);
    if (!strcmp(k, "xtol_rel")) return num_range(c, en, 0, 0, 1, &st->xtol_rel);
    if (!strcmp(k, "ftol_rel")) return num_range(c, en, 0, 0, 1, &st->ftol_rel);
    if (!strcmp(k, "local_step")) return num_range(c, en, 0, 1, 1, &st->local_step);
    if (!strcmp(k, "penalty")) return num_range(c, en, 0, 1, 1e30, &st->penalty);
    if (!strcmp(k, "starts")) return integer(c, en, 1, 10000, &st->starts);
    if (!strcmp(k, "threads")) return integer(c, en, 1, 64, &st->threads);
    if (!strcmp(k, "slice_points")) return integer(c, en, 0, 64, &st->slice_points);
    if (!strcmp(k, "confirm")) {
        if (!strcmp(en->value, "two_way")) return st->confirm = 1, EEH_OK;
        if (!strcmp(en->value, "none")) return st->confirm = 0, EEH_OK;
        return bad(c, en, "allowed two_way or none");
    }
    if (!strcmp(k, "confirm_maxeval")) return integer(c, en, 1, 1e8, &st->confirm_maxeval);
    if (!strcmp(k, "confirm_step")) return num_range(c, en, 0, 1, 1, &st->confirm_step);
    if (!strcmp(k, "invalid")) {
        static const char *const rule[] = {"infeasible", "accept", "fail"};
        for (int i = 0; i < 3; i++)
            if (!strcmp(en->value, rule[i])) return st->invalid = i, EEH_OK;
        return bad(c, en, "allowed infeasible, accept or fail");
    }
    if (!strcmp(k, "seed")) {
        int s = 0;
        eeh_status r = integer(c, en, 0, 2147483647.0, &s);
        st->seed = (uint64_t)s;
        return r;
    }
    return bad(c, en, "unknown key; allowed %s", study_keys);
}

static eeh_status variable_entry(ctx *c, eeh_study_var *v, const eeh_problem_entry *en, int *seen)
{
    const char *k = en->key;
    double d;
    eeh_status s;
    if (!strcmp(k, "lower") || !strcmp(k, "upper") || !strcmp(k, "initial") || !strcmp(k, "step")) {
        if ((s = num(c, en, &d))) return s;
        if (!strcmp(k, "lower")) v->lower = d, seen[0] = en->line;
        else if (!strcmp(k, "upper")) v->upper = d, seen[1] = en->line;
        else if (!strcmp(k, "initial")) v->initial = d, seen[2] = en->line;
        else {
            if (!(d > 0)) return bad(c, en, "allowed a step > 0");
            v->step = d, seen[3] = en->line;
        }
        return EEH_OK;
    }
    if (!strcmp(k, "scale")) {
        if (!strcmp(en->value, "linear")) v->log_scale = 0;
        else if (!strcmp(en->value, "log")) v->log_scale = 1;
        else return bad(c, en, "allowed linear or log");
        seen[4] = en->line;
        return EEH_OK;
    }
    if (!strcmp(k, "values")) {
        /* a discrete variable: space-separated numbers, strictly increasing */
        const char *p = en->value;
        v->n_values = 0;
        while (*p) {
            while (*p == ' ' || *p == '\t') p++;
            if (!*p) break;
            char *end;
            errno = 0;
            double x = strtod(p, &end);
            if (end == p || (*end && *end != ' ' && *end != '\t') || !isfinite(x))
                return bad(c, en, "allowed numbers separated by spaces (e.g. values = 1 2 4 8)");
            if (v->n_values == EEH_STUDY_MAX_VALUES) return bad(c, en, "allowed at most %d values", EEH_STUDY_MAX_VALUES);
            if (v->n_values && !(x > v->values[v->n_values - 1]))
                return bad(c, en, "allowed strictly increasing values (%g after %g)", x, v->values[v->n_values - 1]);
            v->values[v->n_values++] = x;
            p = end;
        }
        if (v->n_values < 2) return bad(c, en, "allowed at least 2 values (one value: set the key instead)");
        seen[5] = en->line;
        return EEH_OK;
    }
    return bad(c, en, "unknown key; allowed lower, upper, scale, step, initial, values");
}

/* Finish one variable: bounds present, ordered, inside the key's range. */
static eeh_status variable_done(ctx *c, eeh_study *st, eeh_study_var *v, const int *seen,
                                const eeh_problem_entry *hdr)
{
    const eeh_problem_entry *at = hdr;
    const eeh_param_info *info = eeh_param_find(v->key);
    char r[200];
    if (seen[5]) {
        /* discrete: values only; each one inside the key's range (an integer for an integer key) */
        int other = seen[0] ? seen[0] : seen[1] ? seen[1] : seen[2] ? seen[2] : seen[3] ? seen[3] : seen[4];
        if (other)
            return eeh_fail(c->err, EEH_E_INPUT, "%s:%d: [variable %s]: give values = ... or lower/upper (step, scale, "
                            "initial), not both (values at line %d)", c->file, other, v->key, seen[5]);
        for (int i = 0; i < v->n_values; i++) {
            eeh_params tmp = st->base;
            eeh_error e2;
            if (info->type == EEH_PT_INT && v->values[i] != floor(v->values[i]))
                return eeh_fail(c->err, EEH_E_INPUT, "%s:%d: [variable %s] values: %g is not an integer (an integer key)",
                                c->file, seen[5], v->key, v->values[i]);
            if (eeh_params_set_number(&tmp, v->key, v->values[i], &e2) != EEH_OK) {
                eeh_param_range_text(info, r, sizeof r);
                return eeh_fail(c->err, EEH_E_INPUT, "%s:%d: [variable %s] values: %g is outside the key's range %s %s",
                                c->file, seen[5], v->key, v->values[i], r, info->unit);
            }
        }
        v->lower = v->values[0], v->upper = v->values[v->n_values - 1], v->step = 0, v->log_scale = 0;
        v->initial = v->values[0];
        return EEH_OK;
    }
    if (!seen[0] || !seen[1])
        return eeh_fail(c->err, EEH_E_INPUT, "%s:%d: [variable %s]: needs both lower and upper bounds", c->file,
                        hdr->line, v->key);
    if (!(v->lower < v->upper))
        return eeh_fail(c->err, EEH_E_INPUT, "%s:%d: [variable %s] lower = %g, upper = %g: allowed lower < upper",
                        c->file, seen[0], v->key, v->lower, v->upper);
    eeh_params tmp = st->base;
    eeh_error e2;
    if (eeh_params_set_number(&tmp, v->key, v->lower, &e2) != EEH_OK ||
        eeh_params_set_number(&tmp, v->key, v->upper, &e2) != EEH_OK) {
        eeh_param_range_text(info, r, sizeof r);
        return eeh_fail(c->err, EEH_E_INPUT, "%s:%d: [variable %s] bounds [%g, %g]: outside the key's range %s %s",
                        c->file, seen[0], v->key, v->lower, v->upper, r, info->unit);
    }
    if (v->log_scale && !(v->lower > 0))
        return eeh_fail(c->err, EEH_E_INPUT, "%s:%d: [variable %s] scale = log: allowed only with lower > 0",
                        c->file, seen[4], v->key);
    if (info->type == EEH_PT_INT) {
        if (!seen[3]) v->step = 1;
        if (v->step != floor(v->step) || v->lower != floor(v->lower))
            return eeh_fail(c->err, EEH_E_INPUT,
                            "%s:%d: [variable %s]: an integer key needs an integer lower bound and step", c->file,
                            seen[3] ? seen[3] : seen[0], v->key);
    }
    if (v->step > 0 && v->step > v->upper - v->lower)
        return eeh_fail(c->err, EEH_E_INPUT, "%s:%d: [variable %s] step = %g: allowed at most upper - lower = %g",
                        c->file, seen[3], v->key, v->step, v->upper - v->lower);
    if (seen[2]) {
        if (!(v->initial >= v->lower && v->initial <= v->upper))
            return eeh_fail(c->err, EEH_E_INPUT, "%s:%d: [variable %s] initial = %g: allowed [%g, %g]", c->file,
                            seen[2], v->key, v->initial, v->lower, v->upper);
    } else {
        double cur;
        eeh_params_get_number(&st->base, v->key, &cur, NULL);
        if (cur >= v->lower && cur <= v->upper)
            v->initial = cur;
        else
            v->initial = v->log_scale ? sqrt(v->lower * v->upper) : 0.5 * (v->lower + v->upper);
    }
    v->initial = study_u_to_x(v, study_x_to_u(v, v->initial));
    (void)at;
    return EEH_OK;
}

static void defaults(eeh_study *st)
{
    memset(st, 0, sizeof *st);
    st->algorithm = study_alg_default(0);
    st->local = study_alg_default(1);
    st->maxeval = 200;
    st->local_maxeval = 100;
    st->maxtime = 0;
    st->xtol_rel = 1e-6;
    st->ftol_rel = 1e-10;
    st->local_step = 0.01;
    st->penalty = 1e3;
    st->seed = 1;
    st->starts = 1;
    st->threads = 2;
    st->slice_points = 11;
    st->confirm = 0;
    st->confirm_maxeval = 12;
    st->confirm_step = 0.1;
    st->invalid = EEH_INVALID_INFEASIBLE;
    st->scan_method = EEH_SCAN_GRID;
    st->scan_points = 21;
    st->scan_samples = 100;
    st->pareto_points = 11;
    st->x_tol_rel = 1e-3;
    st->f_tol_rel = 1e-3;
}

eeh_status eeh_study_from_problem(eeh_study *st, const eeh_problem *pb, eeh_error *err)
{
    ctx c = {pb, pb->path[0] ? pb->path : "(built-in problem)", err};
    defaults(st);
    st->base = pb->params;
    memcpy(st->key_line, pb->key_line, sizeof st->key_line);
    snprintf(st->path, sizeof st->path, "%s", pb->path);
    snprintf(st->name, sizeof st->name, "%s", pb->name[0] ? pb->name : "default");

    int seen_var[EEH_STUDY_MAX_VARS][6];
    memset(seen_var, 0, sizeof seen_var);
    const eeh_problem_entry *var_hdr[EEH_STUDY_MAX_VARS] = {0};
    const eeh_problem_entry *obj_entry = NULL, *scan_method = NULL, *scan_ref_label = NULL;
    int con_seen[EEH_STUDY_MAX_CONS][2];
    memset(con_seen, 0, sizeof con_seen);
    eeh_status s;

    for (size_t i = 0; i < pb->n_extra; i++) {
        const eeh_problem_entry *en = &pb->extra[i];
        /* a key given twice in one section is a mistake, not an override */
        for (size_t j = 0; j < i; j++)
            if (!strcmp(pb->extra[j].section, en->section) && !strcmp(pb->extra[j].key, en->key))
                return bad(&c, en, "given twice in this section (first at line %d)", pb->extra[j].line);
        const char *sec = en->section;
        if (!strcmp(sec, "study")) {
            if ((s = study_entry(&c, st, en))) return s;
        } else if (!strncmp(sec, "variable ", 9)) {
            const char *key = sec + 9;
            size_t k;
            for (k = 0; k < st->n_var; k++)
                if (!strcmp(st->var[k].key, key)) break;
            for (size_t j = 0; j < st->n_var && k == st->n_var; j++)
                if (eeh_param_same(st->var[j].key, key))
                    return eeh_fail(err, EEH_E_INPUT,
                                    "%s:%d: [variable %s]: the same parameter as [variable %s] at line %d (an alias of "
                                    "it); one design variable per parameter",
                                    c.file, en->line, key, st->var[j].key, st->var[j].line);
            if (k == st->n_var) {
                const eeh_param_info *info = eeh_param_find(key);
                if (!info)
                    return eeh_fail(err, EEH_E_INPUT, "%s:%d: [variable %s]: unknown key '%s' (run `eeh keys` for the list)",
                                    c.file, en->line, key, key);
                if (info->type != EEH_PT_REAL && info->type != EEH_PT_INT)
                    return eeh_fail(err, EEH_E_INPUT,
                                    "%s:%d: [variable %s]: '%s' is %s, not a number; allowed a real or integer key",
                                    c.file, en->line, key, key,
                                    info->type == EEH_PT_ENUM ? "a choice" : "a file path");
                if (st->n_var == EEH_STUDY_MAX_VARS)
                    return eeh_fail(err, EEH_E_INPUT, "%s:%d: [variable %s]: allowed at most %d variables", c.file,
                                    en->line, key, EEH_STUDY_MAX_VARS);
                snprintf(st->var[k].key, sizeof st->var[k].key, "%s", key);
                st->var[k].line = en->line;
                var_hdr[k] = en;
                st->n_var++;
            }
            if ((s = variable_entry(&c, &st->var[k], en, seen_var[k]))) return s;
        } else if (!strcmp(sec, "objective")) {
            if (!strcmp(en->key, "aggregate")) {
                if ((s = study_aggregate_parse(c.file, en, 0, &st->aggregate, &st->aggregate_p, err))) return s;
                continue;
            }
            if (strcmp(en->key, "maximize") && strcmp(en->key, "minimize"))
                return bad(&c, en, "unknown key; allowed maximize = FIGURE, minimize = FIGURE, aggregate");
            if (obj_entry)
                return bad(&c, en, "one objective only (already %s at line %d)", obj_entry->key, obj_entry->line);
            if ((s = figure(&c, en, en->value, st->objective))) return s;
            st->maximize = !strcmp(en->key, "maximize");
            st->has_objective = 1;
            obj_entry = en;
        } else if (!strncmp(sec, "constraint ", 11)) {
            const char *fig = sec + 11;
            size_t k;
            for (k = 0; k < st->n_con; k++)
                if (!strcmp(st->con[k].figure, fig)) break;
            if (k == st->n_con) {
                if (st->n_con == EEH_STUDY_MAX_CONS)
                    return bad(&c, en, "allowed at most %d constraints", EEH_STUDY_MAX_CONS);
                if ((s = figure(&c, en, fig, st->con[k].figure))) return s;
                st->con[k].line = en->line;
                st->con[k].aggregate = EEH_AGG_WORST;
                st->n_con++;
            }
            double d;
            if (!strcmp(en->key, "max") || !strcmp(en->key, "min")) {
                if ((s = num(&c, en, &d))) return s;
                if (en->key[1] == 'a') st->con[k].max = d, st->con[k].has_max = 1, con_seen[k][1] = en->line;
                else st->con[k].min = d, st->con[k].has_min = 1, con_seen[k][0] = en->line;
            } else if (!strcmp(en->key, "aggregate")) {
                if ((s = study_aggregate_parse(c.file, en, 1, &st->con[k].aggregate, &st->con[k].aggregate_p, err)))
                    return s;
            } else {
                return bad(&c, en, "unknown key; allowed min, max, aggregate");
            }
        } else if (!strcmp(sec, "scan")) {
            st->has_scan = 1;
            if (!strcmp(en->key, "method")) {
                if (!strcmp(en->value, "grid")) st->scan_method = EEH_SCAN_GRID;
                else if (!strcmp(en->value, "lhs")) st->scan_method = EEH_SCAN_LHS;
                else return bad(&c, en, "allowed grid or lhs");
                scan_method = en;
            } else if (!strcmp(en->key, "points")) {
                if ((s = integer(&c, en, 2, 100000, &st->scan_points))) return s;
            } else if (!strcmp(en->key, "samples")) {
                if ((s = integer(&c, en, 1, 10000000, &st->scan_samples))) return s;
            } else if (!strcmp(en->key, "reference")) {
                if ((s = num(&c, en, &st->scan_ref))) return s;
                st->has_scan_ref = 1;
            } else if (!strcmp(en->key, "reference_label")) {
                if (!en->value[0] || strlen(en->value) >= sizeof st->scan_ref_label)
                    return bad(&c, en, "allowed a text of 1 to %zu characters", sizeof st->scan_ref_label - 1);
                snprintf(st->scan_ref_label, sizeof st->scan_ref_label, "%s", en->value);
                scan_ref_label = en;
            } else {
                return bad(&c, en, "unknown key; allowed method, points, samples, reference, reference_label");
            }
        } else if (!strcmp(sec, "pareto")) {
            if (!strcmp(en->key, "objective2")) {
                if ((s = figure(&c, en, en->value, st->objective2))) return s;
            } else if (!strcmp(en->key, "sense")) {
                if (!parse_bool_sense(en->value, &st->maximize2)) return bad(&c, en, "allowed maximize or minimize");
            } else if (!strcmp(en->key, "points")) {
                if ((s = integer(&c, en, 2, 1000, &st->pareto_points))) return s;
            } else {
                return bad(&c, en, "unknown key; allowed objective2, sense, points");
            }
        } else if (!strcmp(sec, "check")) {
            const char *k = en->key;
            if (!strcmp(k, "x_tol_rel")) s = num_range(&c, en, 0, 0, 1e9, &st->x_tol_rel);
            else if (!strcmp(k, "x_tol_abs")) s = num_range(&c, en, 0, 0, 1e300, &st->x_tol_abs);
            else if (!strcmp(k, "f_tol_rel")) s = num_range(&c, en, 0, 0, 1e9, &st->f_tol_rel);
            else if (!strcmp(k, "f_tol_abs")) s = num_range(&c, en, 0, 0, 1e300, &st->f_tol_abs);
            else if (!strcmp(k, "expected_f")) {
                s = num(&c, en, &st->expected_f);
                st->has_expected_f = 1;
            } else if (!strncmp(k, "expected.", 9)) {
                /* resolved against the variables after the loop */
                s = EEH_OK;
            } else
                return bad(&c, en, "unknown key; allowed x_tol_rel, x_tol_abs, f_tol_rel, f_tol_abs, expected_f, "
                                   "expected.KEY (KEY a variable)");
            if (s) return s;
        } else if (!strncmp(sec, "target ", 7) || !strcmp(sec, "calibrate")) {
            /* read by the calibration (calibrate.c) */
            if (!strncmp(sec, "target ", 7) && (i == 0 || strcmp(pb->extra[i - 1].section, sec))) st->n_targets++;
        } else if (study_scen_section(sec)) {
            continue; /* study_scen_build, below */
        } else {
            return eeh_fail(err, EEH_E_INPUT,
                            "%s:%d: [%s]: unknown section; allowed study, variable KEY, objective, constraint FIGURE, "
                            "scan, pareto, check, scenario NAME, scenarios, traffic, target NAME, calibrate",
                            c.file, en->line, sec);
        }
    }

    for (size_t k = 0; k < st->n_var; k++)
        if ((s = variable_done(&c, st, &st->var[k], seen_var[k], var_hdr[k]))) return s;
    for (size_t k = 0; k < st->n_con; k++) {
        eeh_study_con *cn = &st->con[k];
        if (!cn->has_min && !cn->has_max)
            return eeh_fail(err, EEH_E_INPUT, "%s:%d: [constraint %s]: needs min and/or max", c.file, cn->line,
                            cn->figure);
        if (cn->has_min && cn->has_max && !(cn->min <= cn->max))
            return eeh_fail(err, EEH_E_INPUT, "%s:%d: [constraint %s] min = %g, max = %g: allowed min <= max", c.file,
                            con_seen[k][0], cn->figure, cn->min, cn->max);
    }
    for (size_t i = 0; i < pb->n_extra; i++) {
        const eeh_problem_entry *en = &pb->extra[i];
        if (strcmp(en->section, "check") || strncmp(en->key, "expected.", 9)) continue;
        size_t k;
        for (k = 0; k < st->n_var; k++)
            if (!strcmp(st->var[k].key, en->key + 9)) break;
        if (k == st->n_var) return bad(&c, en, "'%s' is not a variable of this study", en->key + 9);
        if ((s = num(&c, en, &st->expected_x[k]))) return s;
        st->has_expected_x[k] = 1;
    }

    if (st->n_var == 0)
        return eeh_fail(err, EEH_E_INPUT, "%s: no design variable; add a [variable KEY] section with lower and upper",
                        c.file);
    for (size_t k = 0; k < st->n_var && !st->n_targets; k++)
        if (st->var[k].n_values)
            return eeh_fail(err, EEH_E_INPUT,
                            "%s:%d: [variable %s] values = ...: a discrete variable is for `eeh calibrate` (one fit per "
                            "value); for optimize, scan and pareto give lower, upper and step",
                            c.file, seen_var[k][5], st->var[k].key);
    if (st->n_targets && st->has_objective && obj_entry)
        return bad(&c, obj_entry, "a calibration ([target NAME] sections) has no objective: its objective is the "
                                  "sum of squared target residuals; remove [objective] or the targets");
    if (!st->has_objective && !st->n_targets)
        return eeh_fail(err, EEH_E_INPUT,
                        "%s: missing objective; add [objective] with maximize = FIGURE or minimize = FIGURE", c.file);
    if (st->algorithm < 0 && st->local < 0) {
        for (size_t i = 0; i < pb->n_extra; i++)
            if (!strcmp(pb->extra[i].section, "study") && !strcmp(pb->extra[i].key, "local"))
                return bad(&c, &pb->extra[i], "algorithm and local cannot both be none");
        return eeh_fail(err, EEH_E_INPUT, "%s: [study] algorithm and local cannot both be none", c.file);
    }
    if (study_alg_needs_local(st->algorithm) && st->local < 0) {
        for (size_t i = 0; i < pb->n_extra; i++)
            if (!strcmp(pb->extra[i].section, "study") && !strcmp(pb->extra[i].key, "algorithm"))
                return bad(&c, &pb->extra[i], "MLSL needs a local optimiser: set [study] local = LN_BOBYQA (or another LN_ algorithm)");
    }
    if (st->objective2[0] && !strcmp(st->objective2, st->objective) && st->maximize2 == st->maximize)
        return eeh_fail(err, EEH_E_INPUT, "%s: [pareto] objective2 = %s: allowed a figure or sense different from the objective",
                        c.file, st->objective2);
    if (st->confirm && st->base.coupling != EEH_COUPLING_ONE_WAY) {
        for (size_t i = 0; i < pb->n_extra; i++)
            if (!strcmp(pb->extra[i].section, "study") && !strcmp(pb->extra[i].key, "confirm"))
                return bad(&c, &pb->extra[i], "a two-way confirmation needs a one-way search: set [eeh] coupling = one_way");
    }
    if ((s = study_scen_build(st, pb, c.file, err))) return s;
    /* the day figures exist only with trains per day: without them every
     * design would fail at run time ("no value"), so say it now */
    if (!isfinite(st->trains_per_day)) {
        static const char *const day[] = {"energy_per_day", "power_day_mean"};
        for (int d = 0; d < 2; d++) {
            const char *why = "needs trains per day: add [traffic] trains_per_day = N (or trains_per_day to every "
                              "[scenario NAME]); it is [traffic] trains_per_day x energy";
            if (st->has_objective && !strcmp(st->objective, day[d]) && obj_entry)
                return bad(&c, obj_entry, "the figure %s %s", day[d], why);
            if (st->objective2[0] && !strcmp(st->objective2, day[d]))
                return eeh_fail(err, EEH_E_INPUT, "%s: [pareto] objective2 = %s %s", c.file, day[d], why);
            for (size_t k = 0; k < st->n_con; k++)
                if (!strcmp(st->con[k].figure, day[d]))
                    return eeh_fail(err, EEH_E_INPUT, "%s:%d: [constraint %s] %s", c.file, st->con[k].line, day[d], why);
        }
    }
    if (scan_ref_label && !st->has_scan_ref)
        return bad(&c, scan_ref_label, "a label needs its line: add reference = VALUE (objective's unit) to [scan]");
    (void)scan_method;
    return EEH_OK;
}

eeh_status eeh_study_set(eeh_study *st, const char *assignment, eeh_error *err)
{
    eeh_problem *pb = malloc(sizeof *pb);
    if (!pb) return eeh_fail(err, EEH_E_NOMEM, "out of memory");
    eeh_problem_create(pb);
    pb->params = st->base;
    memcpy(pb->key_line, st->key_line, sizeof pb->key_line);
    eeh_status s = eeh_problem_set(pb, assignment, err);
    if (s == EEH_OK) {
        size_t n;
        const eeh_param_info *t = eeh_param_table(&n);
        for (size_t k = 0; k < st->n_var; k++) {
            const eeh_param_info *info = eeh_param_find(st->var[k].key);
            if (info && pb->key_line[info - t] == EEH_KEY_FROM_SET && st->key_line[info - t] != EEH_KEY_FROM_SET) {
                s = eeh_fail(err, EEH_E_INPUT,
                             "--set %s: %s is a design variable of this study ([variable %s], line %d); allowed "
                             "only other keys (change the variable's bounds in the problem file)",
                             assignment, st->var[k].key, st->var[k].key, st->var[k].line);
                break;
            }
        }
    }
    if (s == EEH_OK) {
        st->base = pb->params;
        memcpy(st->key_line, pb->key_line, sizeof st->key_line);
        /* the problem is the file plus its overrides (the same hash as
         * the library's eeh_case_set assignments, src/api/api.c) */
        st->problem_hash = eeh_fnv1a64(assignment, strlen(assignment) + 1, st->problem_hash);
    }
    eeh_problem_destroy(pb);
    free(pb);
    return s;
}

eeh_status study_vars_effective(const eeh_study *st, eeh_error *err)
{
    for (size_t j = 0; j < st->n_scen; j++) /* a scenario may change the array: judged per run */
        if (strstr(st->scen[j].set, "eeh.count") || strstr(st->scen[j].set, "eeh.positions")) return EEH_OK;
    const char *file = st->path[0] ? st->path : "(built-in problem)";
    for (size_t k = 0; k < st->n_var; k++) {
        if (!eeh_param_same(st->var[k].key, "eeh.pitch")) continue;
        if (st->base.eeh_positions[0])
            return eeh_fail(err, EEH_E_INPUT,
                            "%s:%d: [variable %s]: eeh.positions = '%s' gives the harvesters' places, so eeh.pitch "
                            "changes nothing; remove eeh.positions (then eeh.count harvesters at eeh.pitch)",
                            file, st->var[k].line, st->var[k].key, st->base.eeh_positions);
        if (st->base.eeh_count < 2)
            return eeh_fail(err, EEH_E_INPUT,
                            "%s:%d: [variable %s]: with one harvester (eeh.count = %d) eeh.pitch changes nothing; "
                            "allowed with eeh.count >= 2",
                            file, st->var[k].line, st->var[k].key, st->base.eeh_count);
    }
    return EEH_OK;
}

eeh_status eeh_study_check_base(const eeh_study *st, eeh_error *err)
{
    eeh_status s = eeh_params_check(&st->base, err);
    if (s) eeh_study_locate(st, err);
    return s;
}

void eeh_study_locate(const eeh_study *st, eeh_error *err)
{
    eeh_locate_error(st->path, st->key_line, &st->base, err);
}

/* ---- transforms ---- */

double study_u_to_x(const eeh_study_var *v, double u)
{
    if (u < 0) u = 0;
    if (u > 1) u = 1;
    double x;
    if (v->log_scale) {
        double a = log10(v->lower), b = log10(v->upper);
        x = pow(10.0, a + u * (b - a));
    } else {
        x = v->lower + u * (v->upper - v->lower);
    }
    if (v->step > 0) {
        double k = nearbyint((x - v->lower) / v->step);
        x = v->lower + k * v->step;
        while (x > v->upper + 1e-12 * fabs(v->upper)) x -= v->step;
    }
    if (u == 0 && v->step <= 0) x = v->lower;
    if (u == 1 && v->step <= 0) x = v->upper;
    if (x < v->lower) x = v->lower;
    if (x > v->upper) x = v->upper;
    return x;
}

double study_x_to_u(const eeh_study_var *v, double x)
{
    double u;
    if (v->log_scale)
        u = (log10(x) - log10(v->lower)) / (log10(v->upper) - log10(v->lower));
    else
        u = (x - v->lower) / (v->upper - v->lower);
    return u < 0 ? 0 : u > 1 ? 1 : u;
}

/* NLopt's name of a status code (eeh/study.h), next to the algorithms' names */
const char *eeh_study_status_name(int code)
{
    const char *n = search_code_name(code);
    return n ? n : "UNKNOWN";
}
