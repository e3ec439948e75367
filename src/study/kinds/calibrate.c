/* calibrate.c: `eeh calibrate`, a least-squares fit of the [variable KEY]
 * parameters to [target NAME] sections (docs/study-format.md, "Calibration").
 *
 * A design x is evaluated by evaluating every target at base + x + the
 * target's `set =` overrides (study/core/overrides.h):
 *   value target:      the figure there;
 *   argmax/argmin KEY: the KEY value in [lower, upper] where the figure is
 *                      largest/smallest (an inner 1-D search);
 *   max/min KEY:       the figure's largest/smallest value there.
 * Residual r = weight (fitted - value) / |value| (scale = relative) or
 * weight ln(fitted / value) (scale = log); cost = sum r^2.
 *
 * Inner search (robust on the flat, possibly multi-peaked curves of a
 * resonance): `points` grid values over the range (linear or log), the
 * best grid point and its two neighbours bracket the extremum, then Brent's
 * method (parabolic steps with golden-section safeguard) refines it to
 * `xtol` (a fraction of the range). Ties on the grid go to the first point.
 *
 * Parallel: the targets of one design are jobs of the study's backend
 * (study/core/backend.h, STUDY_JOB_TARGET: one target with its inner search per
 * job), run on its workers: the thread pool of [study] threads, whose
 * evaluators share one eeh_companions store, so every distinct companion
 * run (the no-EEH run a design's targets share, a target's own when it
 * sets e.g. the speed) is computed once, whichever worker asks first; or
 * the ranks of an MPI job. The starts of the search run one after the
 * other.
 *
 * Feasibility: a design is infeasible when a run of any target lost
 * wheel-rail contact in its window (eeh_summary_valid; [study] invalid =
 * infeasible, the default; accept ignores it, fail makes the design a failed
 * evaluation) or broke a [constraint FIGURE] (min/max on that figure of
 * every run). An infeasible design keeps its fitted values and residuals
 * but is the fit only while no feasible design exists; the optimiser gets
 * the "worse than anything seen" value of a failed design.
 *
 * Designs go through the study engine (engine.c, study_engine_create_cal):
 * its cache (never evaluated twice) and its v3 journal, one checksummed
 * record of fitted values per design, in OUT/journal-calibrate.tsv
 * (confirmation: journal-calibrate-confirm.tsv); --resume pre-fills the
 * cache from it; a write error stops the study.
 *
 * The fit is the best design evaluated (feasible first, then the cost):
 * when the sensitivity's differences find a better design than the
 * search's, the fit moves there and the differences are taken again (at
 * most SENS_ROUNDS times). Discrete variables ([variable KEY] values = ...)
 * come after the continuous ones; one whole calibration runs per choice of
 * their values (calibrate_choices, sub-folders OUT/KEY=VALUE/), the best
 * choice's is the fit. */
#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "eeh/io.h"
#include "eeh/irregularity.h"
#include "eeh/api.h"
#include "eeh/report.h"
#include "io/textline.h"
#include "model/lapack.h"
#include "report/json.h"
#include "study/core/backend.h"
#include "study/core/internal.h"
#include "study/core/kind.h"
#include "study/core/overrides.h"
#include "study/core/scenario.h"

enum { T_VALUE, T_ARGMAX, T_ARGMIN, T_MAX, T_MIN };
static const char *const kind_names[] = {"value", "argmax", "argmin", "max", "min"};

typedef struct cal_target {
    char name[EEH_STUDY_NAME_LEN];
    int kind;
    char figure[EEH_STUDY_NAME_LEN];
    double value;                /* target's unit */
    double weight;               /* 1 */
    int log_res;                 /* 1: residual ln(fitted/value) */
    study_overrides ov;
    eeh_study_var inner;         /* argmax/...: key, lower, upper, log_scale */
    int points;                  /* inner grid points */
    double xtol;                 /* inner tolerance, fraction of the range */
    int line;                    /* first line of the section */
    char source[400];            /* where value comes from ("given", or the trace) */
} cal_target;

struct eeh_calibration {
    eeh_study st;
    size_t n;
    cal_target t[EEH_CAL_MAX_TARGETS];
    double fd_step;        /* [calibrate] fd_step: finite-difference step, fraction of each range */
    double singular_ratio; /* [calibrate] singular_ratio: sv / sv_max below it = not determined */
    int sensitivity;       /* [calibrate] sensitivity = yes|no */
    /* discrete variables ([variable KEY] values = ...) come after the
     * continuous ones: the search runs over var[0..ns); a run of one choice
     * (has_choice) holds var[ns..n_var) at fixed[] */
    size_t ns;
    int has_choice;
    double fixed[EEH_STUDY_MAX_VARS]; /* variables' units; [ns..n_var) used */
};

const eeh_study *eeh_calibration_study(const eeh_calibration *c) { return &c->st; }
size_t eeh_calibration_n_targets(const eeh_calibration *c) { return c->n; }
const char *eeh_calibration_target_name(const eeh_calibration *c, size_t i) { return i < c->n ? c->t[i].name : NULL; }
double eeh_calibration_target_value(const eeh_calibration *c, size_t i) { return i < c->n ? c->t[i].value : NAN; }
double eeh_calibration_target_weight(const eeh_calibration *c, size_t i) { return i < c->n ? c->t[i].weight : NAN; }
void eeh_calibration_destroy(eeh_calibration *c) { free(c); }

eeh_status eeh_calibration_set(eeh_calibration *c, const char *assignment, eeh_error *err)
{
    char key[EEH_STUDY_NAME_LEN];
    size_t n = strcspn(assignment, "=");
    while (n && assignment[n - 1] == ' ') n--;
    snprintf(key, sizeof key, "%.*s", (int)(n < sizeof key ? n : sizeof key - 1), assignment);
    for (size_t k = 0; k < c->n; k++)
        if (c->t[k].kind != T_VALUE && !strcmp(c->t[k].inner.key, key))
            return eeh_fail(err, EEH_E_INPUT,
                            "--set %s: %s is searched by [target %s] (%s = %s, line %d); allowed only other keys",
                            assignment, key, c->t[k].name, kind_names[c->t[k].kind], key, c->t[k].line);
    return eeh_study_set(&c->st, assignment, err);
}

eeh_status eeh_calibration_check_base(const eeh_calibration *c, eeh_error *err)
{
    return eeh_study_check_base(&c->st, err);
}

void eeh_calibration_set_threads(eeh_calibration *c, int threads)
{
    if (threads > 0) c->st.threads = threads;
}

/* ---- parsing ---- */

static int parse_num(const char *s, double *v)
{
    return eeh_parse_number(s, v, NULL); /* the one number parser (params) */
}

static int known_figure(const char *name)
{
    eeh_summary s;
    double v;
    memset(&s, 0, sizeof s);
    return eeh_summary_get(&s, name, &v, NULL) == EEH_OK;
}

/* The next comma-separated field of *p (cut in place; NULL at the end). */
static char *next_field(char **p)
{
    char *s = *p;
    if (!s) return NULL;
    size_t n = strcspn(s, ",\r\n");
    if (s[n] == ',') *p = s + n + 1;
    else *p = NULL;
    s[n] = '\0';
    return s;
}

/* Limits of a measured trace (trace = CSV): characters in a line, bytes. */
#define CAL_TRACE_MAX_LINE 65536
#define CAL_TRACE_MAX_BYTES (1ul << 30)

/* The fields of a comma-separated line (cut in place). */
static size_t split_fields(char *line, char **f, size_t nmax)
{
    size_t k = 0;
    for (char *p = line, *tok; (tok = next_field(&p));) {
        if (k == nmax) return nmax + 1;
        f[k++] = tok;
    }
    return k;
}

/* A statistic of one column of a CSV trace: a header row of names ("name
 * [unit]" allowed), then rows of numbers with as many fields as the header;
 * '#' comment and blank lines; LF, CRLF or CR line ends. Read with the
 * line reader of every CSV input (io/textline.h: a NUL byte, an overlong
 * line are refused with FILE:LINE), and a ragged row is refused too. */
eeh_status study_cal_trace_stat(FILE *f, const char *path, const char *column, const char *stat, double *out, char *why,
                                size_t nwhy)
{
    enum { MAXF = 4096 };
    char *line = malloc(CAL_TRACE_MAX_LINE + 1);
    char **fld = malloc((MAXF + 1) * sizeof *fld);
    if (!line || !fld) {
        free(line), free(fld);
        return snprintf(why, nwhy, "out of memory"), EEH_E_NOMEM;
    }
    size_t lineno = 0, bytes = 0, nhead = 0, col = 0;
    int have_head = 0, got;
    double n = 0, sum = 0, sum2 = 0, mx = -INFINITY, mn = INFINITY, amx = 0;
    eeh_status rs = EEH_OK;
    eeh_error e = {0};
    flockfile(f);
    while (!rs && (got = eeh_text_line(f, path, ++lineno, "trace", line, CAL_TRACE_MAX_LINE, &bytes, CAL_TRACE_MAX_BYTES,
                                       "a trace", &e)) > 0) {
        if (line[0] == '\0' || line[0] == '#') continue;
        size_t nf = split_fields(line, fld, MAXF);
        if (nf > MAXF) {
            rs = EEH_E_INPUT, snprintf(why, nwhy, "%s:%zu: more than %d columns", path, lineno, MAXF);
            break;
        }
        if (!have_head) {
            have_head = 1, nhead = nf, col = nf;
            for (size_t k = 0; k < nf && col == nf; k++) {
                char *tok = fld[k];
                while (*tok == ' ') tok++;
                size_t len = strcspn(tok, "[");
                while (len && tok[len - 1] == ' ') len--;
                if (strlen(column) == len && !strncmp(tok, column, len)) col = k;
            }
            if (col == nf) rs = EEH_E_INPUT, snprintf(why, nwhy, "%s has no column '%s' in its header row", path, column);
            continue;
        }
        if (nf != nhead) {
            rs = EEH_E_INPUT;
            snprintf(why, nwhy, "%s:%zu: a row of %zu fields, the header has %zu (a ragged row)", path, lineno, nf, nhead);
            break;
        }
        double v;
        if (!parse_num(fld[col], &v)) {
            rs = EEH_E_INPUT, snprintf(why, nwhy, "%s:%zu: column '%s' is not a finite number", path, lineno, column);
            break;
        }
        n++, sum += v, sum2 += v * v;
        mx = fmax(mx, v), mn = fmin(mn, v), amx = fmax(amx, fabs(v));
    }
    funlockfile(f);
    free(line), free(fld);
    if (!rs && got < 0) rs = e.status ? e.status : EEH_E_INPUT, snprintf(why, nwhy, "%s", e.msg);
    if (rs) return rs;
    if (!have_head) return snprintf(why, nwhy, "%s has no column '%s' in its header row", path, column), EEH_E_INPUT;
    if (n < 1) return snprintf(why, nwhy, "%s: no data rows", path), EEH_E_INPUT;
    double mean = sum / n;
    if (!strcmp(stat, "rms")) *out = sqrt(sum2 / n);
    else if (!strcmp(stat, "mean")) *out = mean;
    else if (!strcmp(stat, "std")) *out = sqrt(fmax(0, sum2 / n - mean * mean));
    else if (!strcmp(stat, "max")) *out = mx;
    else if (!strcmp(stat, "min")) *out = mn;
    else if (!strcmp(stat, "absmax")) *out = amx;
    else return snprintf(why, nwhy, "unknown statistic"), EEH_E_INPUT;
    if (!isfinite(*out) || !isfinite(sum2))
        return snprintf(why, nwhy, "%s: the %s of column '%s' overflows (values too large)", path, stat, column), EEH_E_INPUT;
    return EEH_OK;
}

typedef struct tseen {
    const eeh_problem_entry *first, *set, *figure, *value, *weight, *scale, *search, *lower, *upper, *sscale,
        *points, *xtol, *trace, *column, *statistic;
} tseen;

static eeh_status target_done(eeh_calibration *c, cal_target *t, const tseen *s, const char *file, eeh_error *err)
{
    const eeh_study *st = &c->st;
    if (!s->figure)
        return eeh_fail(err, EEH_E_INPUT, "%s:%d: [%s]: needs figure = FIGURE (a summary figure)", file, s->first->line,
                        s->first->section);
    if (!s->value && !s->trace)
        return eeh_fail(err, EEH_E_INPUT, "%s:%d: [%s]: needs value = NUMBER or trace = CSV (with column, statistic)",
                        file, s->first->line, s->first->section);
    if (s->value && s->trace)
        return study_entry_fail(file, s->trace, err, "give value or trace, not both (value at line %d)", s->value->line);
    if ((s->column || s->statistic) && !s->trace)
        return study_entry_fail(file, s->column ? s->column : s->statistic, err, "needs trace = CSV in this section");
    if (s->trace) {
        if (!s->column) return study_entry_fail(file, s->trace, err, "a trace target needs column = NAME (a column of the CSV header)");
        if (t->kind != T_VALUE) return study_entry_fail(file, s->trace, err, "a trace target is a value target (no argmax/argmin/max/min)");
        char path[EEH_PATH_LEN + 300], why[1024];
        const char *slash = strrchr(file, '/');
        if (s->trace->value[0] == '/' || !slash)
            snprintf(path, sizeof path, "%s", s->trace->value);
        else
            snprintf(path, sizeof path, "%.*s/%s", (int)(slash - file), file, s->trace->value);
        const char *stat = s->statistic ? s->statistic->value : "rms";
        FILE *f = fopen(path, "rb");
        if (!f) return study_entry_fail(file, s->trace, err, "cannot open %s: %s", path, strerror(errno));
        eeh_status ts = study_cal_trace_stat(f, path, s->column->value, stat, &t->value, why, sizeof why);
        fclose(f);
        if (ts) return study_entry_fail(file, s->trace, err, "%s", why);
        snprintf(t->source, sizeof t->source, "%.8s of column %.60s of %.300s", stat, s->column->value, s->trace->value);
    } else {
        snprintf(t->source, sizeof t->source, "given");
    }
    if (!isfinite(st->trains_per_day) && (!strcmp(t->figure, "energy_per_day") || !strcmp(t->figure, "power_day_mean")))
        return study_entry_fail(file, s->figure, err, "%s needs [traffic] trains_per_day = N (trains per day over the "
                                "harvester); add it to the problem", t->figure);
    const eeh_problem_entry *ve = s->value ? s->value : s->trace;
    if (t->log_res && !(t->value > 0))
        return study_entry_fail(file, ve, err, "scale = log needs a target value > 0 (got %g)", t->value);
    if (!t->log_res && t->value == 0)
        return study_entry_fail(file, ve, err, "a relative residual needs a target value != 0; use a nonzero value");
    if (t->kind == T_VALUE) {
        const eeh_problem_entry *x = s->lower ? s->lower : s->upper ? s->upper : s->sscale ? s->sscale : s->points ? s->points : s->xtol;
        if (x) return study_entry_fail(file, x, err, "only for an argmax, argmin, max or min target");
    } else {
        const eeh_param_info *info = eeh_param_find(t->inner.key);
        if (!info) return study_entry_fail(file, s->search, err, "unknown key '%s' (run `eeh keys` for the list)", t->inner.key);
        if (info->type != EEH_PT_REAL && info->type != EEH_PT_INT)
            return study_entry_fail(file, s->search, err, "'%s' is not a number key; allowed a real or integer key", t->inner.key);
        for (size_t i = 0; i < st->n_var; i++)
            if (eeh_param_same(st->var[i].key, t->inner.key))
                return study_entry_fail(file, s->search, err,
                           "'%s' is a calibration variable ([variable %s] at line %d); the inner search would override it",
                           t->inner.key, t->inner.key, st->var[i].line);
        if (study_overrides_has(&t->ov, t->inner.key))
            return study_entry_fail(file, s->search, err, "'%s' is also in this target's set = list", t->inner.key);
        if (!s->lower || !s->upper)
            return eeh_fail(err, EEH_E_INPUT, "%s:%d: [%s]: %s = %s needs lower and upper (the search range)", file,
                            s->search->line, s->first->section, kind_names[t->kind], t->inner.key);
        if (!(t->inner.lower < t->inner.upper))
            return eeh_fail(err, EEH_E_INPUT, "%s:%d: [%s] lower = %g, upper = %g: allowed lower < upper (an empty range)",
                            file, s->lower->line, s->first->section, t->inner.lower, t->inner.upper);
        eeh_params tmp = st->base;
        eeh_error e2 = {0};
        if (eeh_params_set_number(&tmp, t->inner.key, t->inner.lower, &e2) ||
            eeh_params_set_number(&tmp, t->inner.key, t->inner.upper, &e2)) {
            char r[200];
            eeh_param_range_text(info, r, sizeof r);
            return eeh_fail(err, EEH_E_INPUT, "%s:%d: [%s] range [%g, %g]: outside the key's range %s %s", file,
                            s->lower->line, s->first->section, t->inner.lower, t->inner.upper, r, info->unit);
        }
        if (t->inner.log_scale && !(t->inner.lower > 0))
            return study_entry_fail(file, s->sscale, err, "allowed only with lower > 0");
        if (info->type == EEH_PT_INT) t->inner.step = 1;
    }
    for (size_t i = 0; i < t->ov.n; i++)
        for (size_t j = 0; j < st->n_var; j++)
            if (eeh_param_same(t->ov.key[i], st->var[j].key))
                return study_entry_fail(file, s->set, err, "'%s' is a calibration variable ([variable %s] at line %d); a target cannot fix it",
                           t->ov.key[i], t->ov.key[i], st->var[j].line);
    t->line = s->first->line;
    return EEH_OK;
}

static eeh_status target_entry(eeh_calibration *c, cal_target *t, tseen *s, const eeh_problem_entry *en,
                               const char *file, eeh_error *err)
{
    const char *k = en->key, *v = en->value;
    double d;
    if (!s->first) s->first = en;
    if (!strcmp(k, "set")) {
        s->set = en;
        return study_overrides_parse(&t->ov, file, en, v, &c->st.base, err);
    }
    if (!strcmp(k, "figure")) {
        if (!known_figure(v))
            return study_entry_fail(file, en, err, "unknown summary figure '%s' (the figures are listed in docs/study-format.md)", v);
        snprintf(t->figure, sizeof t->figure, "%.*s", (int)sizeof t->figure - 1, v);
        s->figure = en;
        return EEH_OK;
    }
    if (!strcmp(k, "value") || !strcmp(k, "weight") || !strcmp(k, "lower") || !strcmp(k, "upper") ||
        !strcmp(k, "xtol")) {
        if (!parse_num(v, &d)) return study_entry_fail(file, en, err, "not a finite number");
        if (!strcmp(k, "value")) t->value = d, s->value = en;
        else if (!strcmp(k, "weight")) {
            if (!(d >= 0)) return study_entry_fail(file, en, err, "allowed a weight >= 0 (0 = reported, not fitted)");
            t->weight = d, s->weight = en;
        } else if (!strcmp(k, "lower")) t->inner.lower = d, s->lower = en;
        else if (!strcmp(k, "upper")) t->inner.upper = d, s->upper = en;
        else {
            if (!(d > 0 && d <= 0.1)) return study_entry_fail(file, en, err, "allowed (0, 0.1] (a fraction of the range)");
            t->xtol = d, s->xtol = en;
        }
        return EEH_OK;
    }
    if (!strcmp(k, "points")) {
        if (!parse_num(v, &d) || d != floor(d) || d < 3 || d > 1000) return study_entry_fail(file, en, err, "allowed an integer in [3, 1000]");
        t->points = (int)d, s->points = en;
        return EEH_OK;
    }
    if (!strcmp(k, "scale")) {
        if (!strcmp(v, "relative")) t->log_res = 0;
        else if (!strcmp(v, "log")) t->log_res = 1;
        else return study_entry_fail(file, en, err, "allowed relative or log");
        s->scale = en;
        return EEH_OK;
    }
    if (!strcmp(k, "search_scale")) {
        if (!strcmp(v, "linear")) t->inner.log_scale = 0;
        else if (!strcmp(v, "log")) t->inner.log_scale = 1;
        else return study_entry_fail(file, en, err, "allowed linear or log");
        s->sscale = en;
        return EEH_OK;
    }
    for (int kind = T_ARGMAX; kind <= T_MIN; kind++)
        if (!strcmp(k, kind_names[kind])) {
            if (s->search) return study_entry_fail(file, en, err, "one of argmax, argmin, max, min only (already %s at line %d)", s->search->key, s->search->line);
            t->kind = kind;
            if (strlen(v) >= sizeof t->inner.key) return study_entry_fail(file, en, err, "key too long");
            snprintf(t->inner.key, sizeof t->inner.key, "%.*s", (int)sizeof t->inner.key - 1, v);
            s->search = en;
            return EEH_OK;
        }
    if (!strcmp(k, "trace")) return s->trace = en, EEH_OK;
    if (!strcmp(k, "column")) return s->column = en, EEH_OK;
    if (!strcmp(k, "statistic")) {
        static const char *const ok[] = {"rms", "mean", "std", "max", "min", "absmax", NULL};
        for (int i = 0; ok[i]; i++)
            if (!strcmp(v, ok[i])) return s->statistic = en, EEH_OK;
        return study_entry_fail(file, en, err, "allowed rms, mean, std, max, min, absmax");
    }
    return study_entry_fail(file, en, err, "unknown key; allowed set, figure, value, weight, scale, argmax, argmin, max, min, lower, "
                              "upper, search_scale, points, xtol, trace, column, statistic");
}

static eeh_status calibrate_entry(eeh_calibration *c, const eeh_problem_entry *en, const char *file, eeh_error *err)
{
    double d;
    if (!strcmp(en->key, "fd_step")) {
        if (!parse_num(en->value, &d) || !(d > 0 && d <= 0.25)) return study_entry_fail(file, en, err, "allowed (0, 0.25] (a fraction of each range)");
        c->fd_step = d;
    } else if (!strcmp(en->key, "singular_ratio")) {
        if (!parse_num(en->value, &d) || !(d > 0 && d < 1)) return study_entry_fail(file, en, err, "allowed (0, 1)");
        c->singular_ratio = d;
    } else if (!strcmp(en->key, "sensitivity")) {
        if (!strcmp(en->value, "yes")) c->sensitivity = 1;
        else if (!strcmp(en->value, "no")) c->sensitivity = 0;
        else return study_entry_fail(file, en, err, "allowed yes or no");
    } else {
        return study_entry_fail(file, en, err, "unknown key; allowed fd_step, singular_ratio, sensitivity");
    }
    return EEH_OK;
}

/* The discrete variables after the continuous ones (in file order within
 * each), so the search runs over var[0..ns); at least one continuous
 * variable; at most CAL_MAX_CHOICES combinations of the discrete values. */
enum { CAL_MAX_CHOICES = 64 };
static eeh_status discrete_order(eeh_calibration *c, const char *file, eeh_error *err)
{
    eeh_study *st = &c->st;
    eeh_study_var v[EEH_STUDY_MAX_VARS];
    double ex[EEH_STUDY_MAX_VARS];
    int has[EEH_STUDY_MAX_VARS];
    size_t k = 0, choices = 1;
    for (int pass = 0; pass < 2; pass++)
        for (size_t i = 0; i < st->n_var; i++)
            if ((st->var[i].n_values > 0) == pass) v[k] = st->var[i], ex[k] = st->expected_x[i], has[k++] = st->has_expected_x[i];
    c->ns = 0;
    for (size_t i = 0; i < st->n_var; i++) {
        st->var[i] = v[i], st->expected_x[i] = ex[i], st->has_expected_x[i] = has[i];
        if (!v[i].n_values) c->ns++;
        else choices *= (size_t)v[i].n_values;
        c->fixed[i] = v[i].initial;
    }
    if (c->ns == 0)
        return eeh_fail(err, EEH_E_INPUT, "%s:%d: [variable %s] values = ...: a calibration needs a continuous variable "
                        "(lower, upper) besides the discrete ones", file, st->var[0].line, st->var[0].key);
    if (choices > CAL_MAX_CHOICES)
        return eeh_fail(err, EEH_E_INPUT, "%s:%d: [variable %s] values = ...: %zu combinations of the discrete values; "
                        "allowed at most %d (one fit each)", file, st->var[st->n_var - 1].line, st->var[st->n_var - 1].key,
                        choices, CAL_MAX_CHOICES);
    return EEH_OK;
}

eeh_status eeh_calibration_create(eeh_calibration **out, const char *path, eeh_error *err)
{
    *out = NULL;
    if (!path) return eeh_fail(err, EEH_E_INPUT, "eeh calibrate needs a problem file");
    eeh_problem pb;
    eeh_problem_create(&pb);
    eeh_status s = eeh_problem_read(&pb, path, err);
    if (s) return s;
    int any = 0;
    for (size_t i = 0; i < pb.n_extra; i++) any |= !strncmp(pb.extra[i].section, "target ", 7);
    eeh_calibration *c = calloc(1, sizeof *c);
    if (!c) s = eeh_fail(err, EEH_E_NOMEM, "out of memory");
    else if (!any)
        s = eeh_fail(err, EEH_E_INPUT, "%s: no target; a calibration needs at least one [target NAME] section with "
                                       "figure and value (docs/study-format.md)", path);
    if (!s) s = eeh_study_load(&c->st, path, err);
    if (!s) {
        c->fd_step = 0.01;
        c->singular_ratio = 1e-2;
        c->sensitivity = 1;
    }
    const char *file = path;
    tseen seen[EEH_CAL_MAX_TARGETS];
    memset(seen, 0, sizeof seen);
    for (size_t i = 0; !s && i < pb.n_extra; i++) {
        const eeh_problem_entry *en = &pb.extra[i];
        /* what a calibration does not use is refused, never ignored:
         * scenarios (a target's set = list is its operating point; give
         * one target per scenario) and an objective (the cost is the sum
         * of squared residuals); [traffic] is used (energy_per_day) */
        if (!strncmp(en->section, "scenario ", 9) || !strcmp(en->section, "scenarios")) {
            s = study_entry_fail(file, en, err, "a calibration has no scenarios (a target's set = KEY=VALUE list is its "
                                 "operating point: give one [target NAME] per scenario); remove the section");
            break;
        }
        if (!strcmp(en->section, "objective")) {
            s = study_entry_fail(file, en, err, "a calibration ([target NAME] sections) has no objective: its cost is "
                                 "the sum of squared target residuals; remove [objective]");
            break;
        }
        if (!strcmp(en->section, "calibrate")) {
            s = calibrate_entry(c, en, file, err);
            continue;
        }
        if (strncmp(en->section, "target ", 7)) continue;
        const char *name = en->section + 7;
        size_t k;
        for (k = 0; k < c->n; k++)
            if (!strcmp(c->t[k].name, name)) break;
        if (k == c->n) {
            if (c->n == EEH_CAL_MAX_TARGETS) {
                s = eeh_fail(err, EEH_E_INPUT, "%s:%d: [%s]: allowed at most %d targets", file, en->line, en->section,
                             EEH_CAL_MAX_TARGETS);
                break;
            }
            if (strlen(name) >= sizeof c->t[k].name) {
                s = eeh_fail(err, EEH_E_INPUT, "%s:%d: [%s]: target name too long", file, en->line, en->section);
                break;
            }
            cal_target *t = &c->t[k];
            memset(t, 0, sizeof *t);
            snprintf(t->name, sizeof t->name, "%s", name);
            t->weight = 1;
            t->points = 9;
            t->xtol = 1e-4;
            c->n++;
        }
        s = target_entry(c, &c->t[k], &seen[k], en, file, err);
    }
    for (size_t k = 0; !s && k < c->n; k++) s = target_done(c, &c->t[k], &seen[k], file, err);
    int fitted = 0;
    for (size_t k = 0; k < c->n; k++) fitted += c->t[k].weight > 0;
    if (!s && !fitted)
        s = eeh_fail(err, EEH_E_INPUT, "%s: every target has weight 0: nothing to fit (give one a weight > 0)", file);
    if (!s && c->st.n_var == 0)
        s = eeh_fail(err, EEH_E_INPUT, "%s: no [variable KEY] section: nothing to calibrate", file);
    if (!s) s = discrete_order(c, file, err);
    eeh_problem_destroy(&pb);
    if (s) {
        free(c);
        return s;
    }
    *out = c;
    return EEH_OK;
}

/* ---- evaluating designs: the study engine (engine.c) ---- */

/* One engine of the calibration (the search's, or the two-way
 * confirmation's): the study engine with the targets as a design's jobs,
 * its cache and its v3 journal (OUT/journal-COMMAND.tsv, checksummed, read
 * back by --resume), plus the best design requested in this run
 * (deterministic on --resume: a design from the journal is requested
 * again by the same search). */
typedef struct cal_engine {
    const eeh_calibration *c;
    const eeh_study *st; /* the study whose base and coupling are evaluated (search or two-way copy) */
    study_engine *e;
    int stop;
    eeh_calibration_fit rbest;
    int have_rbest;
} cal_engine;

static void residuals(const eeh_calibration *c, eeh_calibration_fit *f)
{
    f->cost = 0;
    for (size_t k = 0; k < c->n; k++) {
        const cal_target *t = &c->t[k];
        double v = f->fitted[k], r;
        if (!isfinite(v)) r = NAN;
        else if (t->log_res) r = v > 0 ? t->weight * log(v / t->value) : NAN;
        else r = t->weight * (v - t->value) / fabs(t->value);
        /* weight 0: reported, not fitted; its residual is 0 (it adds
         * nothing), its miss is the relative error the reports show */
        f->residual[k] = r == 0 ? 0.0 : r;
        f->cost += r * r;
    }
    if (!isfinite(f->cost)) f->ok = 0;
}

/* the engine's cost of a design's fitted values */
static double cal_cost(const void *own, const double *fitted)
{
    const eeh_calibration *c = own;
    eeh_calibration_fit f;
    memset(&f, 0, sizeof f);
    f.ok = 1;
    memcpy(f.fitted, fitted, c->n * sizeof *fitted);
    residuals(c, &f);
    return f.ok ? f.cost : NAN;
}

/* a is a better fit than b (both ok): feasible first, then the cost */
static int fit_better(const eeh_calibration_fit *a, const eeh_calibration_fit *b)
{
    if (a->feasible != b->feasible) return a->feasible > b->feasible;
    return a->cost < b->cost;
}

/* The fit of an engine's point and its fitted values. */
static void fit_from(const eeh_calibration *c, const eeh_study_point *pt, const double *tv, eeh_calibration_fit *f)
{
    memset(f, 0, sizeof *f);
    memcpy(f->x, pt->x, sizeof f->x);
    f->seq = pt->seq;
    f->ok = pt->ok > 0;
    f->feasible = f->ok && pt->feasible;
    for (size_t k = 0; k < c->n; k++) f->fitted[k] = tv[k];
    if (f->ok) residuals(c, f);
    if (!f->ok) {
        for (size_t k = 0; k < c->n; k++) f->residual[k] = NAN;
        f->cost = NAN;
        f->feasible = 0;
    }
}

static void engine_destroy(cal_engine *e)
{
    if (!e) return;
    study_engine_destroy(e->e);
    free(e);
}

/* A calibration's own jobs (study/core/backend.h, STUDY_JOB_TARGET): its targets. */
static const eeh_study *jobs_study(const void *own) { return eeh_calibration_study(own); }
static size_t jobs_count(const void *own) { return eeh_calibration_n_targets(own); }
/* a few companion runs: a design's targets share them */
static size_t jobs_companions(const void *own) { return 4 + 2 * eeh_calibration_n_targets(own); }
static eeh_status target_run(const void *own, size_t k, eeh_evaluator *ev, eeh_study_eval_fn eval, void *user,
                             const eeh_params *p, study_result *res, eeh_error *err);
static const study_job_ops study_cal_job_ops = {jobs_study, jobs_count, jobs_companions, target_run};

eeh_status study_cal_engine(study_engine **out, const eeh_calibration *c, const eeh_study *st,
                            const eeh_study_options *o, const char *command, eeh_error *err)
{
    study_cal_spec cs;
    memset(&cs, 0, sizeof cs);
    cs.jobs.ops = &study_cal_job_ops, cs.jobs.own = c, cs.n = c->n, cs.cost = cal_cost;
    for (size_t k = 0; k < c->n; k++) cs.name[k] = c->t[k].name;
    eeh_study_options oo = {0};
    if (o) oo = *o;
    return study_engine_create_cal(out, st ? st : &c->st, &oo, command, &cs, err);
}

static eeh_status engine_create(cal_engine **out, const eeh_calibration *c, const eeh_study *st,
                                const eeh_study_options *o, const char *command, eeh_error *err)
{
    *out = NULL;
    cal_engine *e = calloc(1, sizeof *e);
    if (!e) return eeh_fail(err, EEH_E_NOMEM, "out of memory");
    e->c = c, e->st = st;
    eeh_status s = study_cal_engine(&e->e, c, st, o, command, err);
    if (s) {
        free(e);
        return s;
    }
    *out = e;
    return EEH_OK;
}

/* ---- one target ---- */

typedef struct tctx {
    eeh_evaluator *ev;      /* the worker's evaluator (NULL with eval) */
    eeh_study_eval_fn eval; /* the options' replacement of eeh_evaluate, or NULL */
    void *user;
    const eeh_study *st;    /* its [study] invalid and [constraint]s */
    const cal_target *t;
    eeh_params q; /* base + design + overrides */
    long runs;
    eeh_error err;
    char infeasible[200]; /* why a run makes the design infeasible ("" = none yet) */
    double sign;          /* an inner search: +1 maximises the figure (argmax, max), -1 minimises it */
} tctx;

/* A run's contact and [constraint] checks: the first reason to c->infeasible;
 * [study] invalid = fail makes an invalid run an error. */
static eeh_status run_feasibility(tctx *c, const eeh_summary *s)
{
    const eeh_study *st = c->st;
    if (!eeh_summary_valid(s) && st->invalid != EEH_INVALID_ACCEPT) {
        if (st->invalid == EEH_INVALID_FAIL)
            return eeh_fail(&c->err, EEH_E_INPUT, "invalid run ([study] invalid = fail): contact lost in the window");
        if (!c->infeasible[0])
            snprintf(c->infeasible, sizeof c->infeasible, "contact lost in the window (min wheel-rail force %.4g N)",
                     s->force_min);
    }
    for (size_t k = 0; k < st->n_con && !c->infeasible[0]; k++) {
        const eeh_study_con *cn = &st->con[k];
        double v = NAN;
        eeh_summary_get(s, cn->figure, &v, NULL);
        if (!isfinite(v) || (cn->has_max && v > cn->max) || (cn->has_min && v < cn->min))
            snprintf(c->infeasible, sizeof c->infeasible, "[constraint %.40s]: %.40s = %.6g, allowed %s%.6g%s%.6g",
                     cn->figure, cn->figure, v, cn->has_min ? ">= " : "", cn->has_min ? cn->min : 0,
                     cn->has_min && cn->has_max ? " and <= " : cn->has_max ? "<= " : "", cn->has_max ? cn->max : 0);
    }
    return EEH_OK;
}

static eeh_status figure_at(tctx *c, const eeh_params *p, double *v)
{
    eeh_summary s;
    memset(&s, 0, sizeof s);
    eeh_status rs;
    c->runs++;
    if (c->eval) rs = c->eval(c->user, p, &s, &c->err);
    else rs = eeh_evaluate(c->ev, p, NULL, &s, &c->err);
    if (!rs) study_scen_traffic(c->st, p, &s); /* [traffic]: energy_per_day, power_day_mean, damage_per_day, life_years */
    if (!rs) rs = run_feasibility(c, &s);
    if (rs) return rs;
    eeh_summary_get(&s, c->t->figure, v, NULL);
    if (!isfinite(*v)) return eeh_fail(&c->err, EEH_E_DIVERGED, "figure %s is not finite", c->t->figure);
    return EEH_OK;
}

/* sign * figure with the inner key at u (fraction of its range) */
static eeh_status inner_at(tctx *c, double u, double sign, double *g)
{
    eeh_params p = c->q;
    eeh_status rs = eeh_params_set_number(&p, c->t->inner.key, study_u_to_x(&c->t->inner, u), &c->err);
    if (!rs) rs = eeh_params_check(&p, &c->err);
    if (!rs) rs = figure_at(c, &p, g);
    if (!rs) *g *= sign;
    return rs;
}

/* the inner search's function: sign * figure at u (search_brent_max) */
static eeh_status inner_cb(void *user, double u, double *g)
{
    tctx *c = user;
    return inner_at(c, u, c->sign, g);
}

static eeh_status target_eval(tctx *c, double *fitted)
{
    const cal_target *t = c->t;
    if (t->kind == T_VALUE) return figure_at(c, &c->q, fitted);
    double sign = t->kind == T_ARGMAX || t->kind == T_MAX ? 1.0 : -1.0;
    int np = t->points;
    double gbest = -INFINITY;
    int ib = 0;
    for (int i = 0; i < np; i++) {
        double g;
        eeh_status rs = inner_at(c, (double)i / (np - 1), sign, &g);
        if (rs) return rs;
        if (g > gbest) gbest = g, ib = i;
    }
    double a = ib > 0 ? (double)(ib - 1) / (np - 1) : 0, b = ib < np - 1 ? (double)(ib + 1) / (np - 1) : 1;
    double ub, gb;
    c->sign = sign;
    eeh_status rs = search_brent_max(inner_cb, c, a, b, (double)ib / (np - 1), gbest, t->xtol, &ub, &gb);
    if (rs) return rs;
    if (t->kind == T_ARGMAX || t->kind == T_ARGMIN) *fitted = study_u_to_x(&t->inner, ub);
    else *fitted = sign * gb;
    return EEH_OK;
}

/* Target k of the calibration own at the design parameters p (base + x,
 * checked): res->value (the target's unit; NAN on failure), res->runs and
 * res->infeasible: why a run makes the design infeasible, "" if none. */
static eeh_status target_run(const void *own, size_t k, eeh_evaluator *ev, eeh_study_eval_fn eval, void *user,
                             const eeh_params *p, study_result *res, eeh_error *err)
{
    const eeh_calibration *cal = own;
    double *fitted = &res->value;
    long *runs = &res->runs;
    char *infeasible = res->infeasible;
    size_t n_infeasible = sizeof res->infeasible;
    tctx c;
    memset(&c, 0, sizeof c);
    c.ev = ev, c.eval = eval, c.user = user, c.st = &cal->st, c.t = &cal->t[k], c.q = *p;
    eeh_status rs = study_overrides_apply(&c.t->ov, &c.q, &c.err);
    if (!rs) rs = eeh_params_check(&c.q, &c.err);
    if (!rs) rs = target_eval(&c, fitted);
    if (rs) {
        *fitted = NAN;
        if (err) *err = c.err;
    }
    *runs = c.runs;
    if (infeasible && n_infeasible) snprintf(infeasible, n_infeasible, "%s", rs ? "" : c.infeasible);
    return rs;
}

/* Evaluate the designs xs[0..nd) (nd x n_var, variables' units, rounded)
 * into f[0..nd) on the study engine: a design in the cache (the journal's
 * included) or earlier in the list is not evaluated again; the new ones'
 * targets go to the backend as one batch, numbered and journaled in list
 * order. Returns 1 if the study must stop (a stop flag, stop_after, a
 * journal write error: designs not evaluated have ok = 0, seq 0; the
 * journal is a prefix of the uninterrupted run's, so --resume continues
 * it). */
static int design_eval_list(cal_engine *e, const double *xs, size_t nd, eeh_calibration_fit *f)
{
    size_t nt = e->c->n;
    eeh_study_point *pts = malloc(nd * sizeof *pts);
    double *tv = malloc(nd * nt * sizeof *tv);
    if (!pts || !tv) {
        free(pts), free(tv);
        memset(f, 0, nd * sizeof *f);
        e->stop = 1;
        return 1;
    }
    int stop = study_eval_fits(e->e, xs, nd, pts, tv);
    for (size_t d = 0; d < nd; d++) {
        fit_from(e->c, &pts[d], tv + d * nt, &f[d]);
        if (f[d].ok && (!e->have_rbest || fit_better(&f[d], &e->rbest))) e->rbest = f[d], e->have_rbest = 1;
    }
    free(pts), free(tv);
    if (stop) e->stop = 1;
    return stop;
}

static int design_eval(cal_engine *e, const double *x, eeh_calibration_fit *f) { return design_eval_list(e, x, 1, f); }

/* ---- the outer search ---- */

typedef struct octx {
    cal_engine *e;
    double worst;
    int have_worst, stopped;
    int timed;                /* the search: [study] maxtime ends it (a design is not begun after it) */
    eeh_calibration_fit best; /* best of the current start */
    int have_best;
} octx;

static double outer_cb(search_ctl *ctl, const double *u, void *data)
{
    octx *c = data;
    const eeh_study *st = c->e->st;
    unsigned n = (unsigned)c->e->c->ns;
    if (c->timed && st->maxtime > 0 && study_elapsed(c->e->e) >= st->maxtime) {
        /* as optimize: maxtime is the search's budget, not an interrupt */
        c->stopped = 1;
        search_ctl_stop(ctl);
        return HUGE_VAL;
    }
    double x[EEH_STUDY_MAX_VARS] = {0};
    memcpy(x, c->e->c->fixed, sizeof x); /* the discrete variables' choice, after the searched ones */
    for (unsigned i = 0; i < n; i++) x[i] = study_u_to_x(&c->e->st->var[i], u[i]);
    eeh_calibration_fit f;
    if (design_eval(c->e, x, &f)) {
        c->stopped = 1;
        search_ctl_stop(ctl);
    }
    if (!f.ok || !f.feasible) {
        if (f.ok && (!c->have_best || fit_better(&f, &c->best))) c->best = f, c->have_best = 1;
        return c->have_worst ? c->worst + fmax(1.0, fabs(c->worst)) : 1e10;
    }
    if (!c->have_best || fit_better(&f, &c->best)) c->best = f, c->have_best = 1;
    if (!c->have_worst || f.cost > c->worst) c->worst = f.cost, c->have_worst = 1;
    return f.cost;
}

static void best_u(const eeh_study *st, const octx *c, double *u)
{
    for (size_t i = 0; i < c->e->c->ns; i++)
        u[i] = study_x_to_u(&st->var[i], c->have_best ? c->best.x[i] : st->var[i].initial);
}

/* the search over the continuous variables (first; the tolerances by index) */
static search_fn outer_fn(octx *c) { return (search_fn){(unsigned)c->e->c->ns, outer_cb, 0, NULL, c}; }
static double outer_elapsed(void *data) { return study_elapsed(((octx *)data)->e->e); }

/* before a phase: each starts with its own worst value; the polish runs
 * unless the search was stopped */
static int outer_begin(void *data, const search_phase *ph, int polish)
{
    (void)ph;
    octx *c = data;
    if (polish && c->stopped) return 1;
    c->have_worst = 0;
    return 0;
}

/* after the global phase: polish from this start's best */
static void outer_between(void *data, double *u)
{
    octx *c = data;
    best_u(c->e->st, c, u);
}

static void search(cal_engine *e)
{
    const eeh_study *st = e->st;
    double u[EEH_STUDY_MAX_VARS];
    octx c;
    memset(&c, 0, sizeof c);
    c.e = e;
    c.timed = 1;
    search_start ss = {st, st->algorithm, st->local, outer_fn(&c), outer_elapsed, outer_begin, outer_between};
    for (int k = 0; k < st->starts && !c.stopped; k++) {
        search_seed(st, k);
        search_start_point(st, e->c->ns, k, u);
        c.have_best = 0;
        search_outcome out;
        search_start_run(&ss, u, &out);
    }
}

/* ---- sensitivity ---- */

/* Eigen-decomposition of the symmetric n x n matrix A by LAPACK dsyev:
 * A = V diag(w) V^T, V[i][k] = component i of eigenvector k. 0 on success. */
static int sym_eig(size_t n, double A[][EEH_STUDY_MAX_VARS], double *w, double V[][EEH_STUDY_MAX_VARS])
{
    double a[EEH_STUDY_MAX_VARS * EEH_STUDY_MAX_VARS], work[64 * EEH_STUDY_MAX_VARS];
    int nn = (int)n, lwork = (int)(sizeof work / sizeof *work), info = 0;
    for (size_t j = 0; j < n; j++)
        for (size_t i = 0; i < n; i++) a[j * n + i] = A[i][j]; /* column-major (symmetric: the same) */
    dsyev_("V", "U", &nn, a, &nn, w, work, &lwork, &info, 1, 1);
    for (size_t j = 0; j < n; j++)
        for (size_t i = 0; i < n; i++) V[i][j] = a[j * n + i];
    return info;
}

/* dx/du of variable v at x */
static double dxdu(const eeh_study_var *v, double x)
{
    return v->log_scale ? x * log(10.0) * (log10(v->upper) - log10(v->lower)) : v->upper - v->lower;
}

static void sensitivity(cal_engine *e, eeh_calibration_result *r)
{
    const eeh_calibration *c = e->c;
    const eeh_study *st = e->st;
    size_t n = c->ns, nv = st->n_var, m = c->n; /* differences in the continuous variables; rows of nv */
    const eeh_calibration_fit *b = &r->search_best;
    double h = c->fd_step;
    r->fd_step = h;
    /* the 2 n designs of the central differences, as one batch: row 2 j
     * below, row 2 j + 1 above the optimum in variable j */
    double *xs = calloc(2 * n * nv, sizeof *xs);
    eeh_calibration_fit *fs = malloc(2 * n * sizeof *fs);
    if (!xs || !fs) {
        free(xs), free(fs);
        return;
    }
    for (size_t j = 0; j < n; j++) {
        const eeh_study_var *v = &st->var[j];
        double u0 = study_x_to_u(v, b->x[j]), ua = fmax(0, u0 - h), ub = fmin(1, u0 + h);
        double *xa = xs + 2 * j * nv, *xb = xa + nv;
        memcpy(xa, b->x, nv * sizeof *xs), memcpy(xb, b->x, nv * sizeof *xs);
        xa[j] = study_u_to_x(v, ua), xb[j] = study_u_to_x(v, ub);
    }
    int stop = design_eval_list(e, xs, 2 * n, fs);
    for (size_t j = 0; j < n && !stop; j++) {
        const eeh_calibration_fit *fa = &fs[2 * j], *fb = &fs[2 * j + 1];
        if (!fa->ok || !fb->ok) stop = 1;
        double du = study_x_to_u(&st->var[j], xs[(2 * j + 1) * nv + j]) - study_x_to_u(&st->var[j], xs[2 * j * nv + j]);
        for (size_t i = 0; i < m && !stop; i++) r->jac[i][j] = du > 0 ? (fb->residual[i] - fa->residual[i]) / du : 0;
    }
    free(xs);
    free(fs);
    if (stop) return;
    double A[EEH_STUDY_MAX_VARS][EEH_STUDY_MAX_VARS], V[EEH_STUDY_MAX_VARS][EEH_STUDY_MAX_VARS], w[EEH_STUDY_MAX_VARS] = {0};
    for (size_t p = 0; p < n; p++)
        for (size_t q = 0; q < n; q++) {
            double s = 0;
            for (size_t i = 0; i < m; i++) s += r->jac[i][p] * r->jac[i][q];
            A[p][q] = s;
        }
    if (sym_eig(n, A, w, V)) return; /* no convergence (LAPACK info > 0): no sensitivity */
    size_t ord[EEH_STUDY_MAX_VARS] = {0};
    for (size_t k = 0; k < n; k++) ord[k] = k;
    for (size_t a = 0; a < n; a++)
        for (size_t bb = a + 1; bb < n; bb++)
            if (w[ord[bb]] > w[ord[a]]) {
                size_t t = ord[a];
                ord[a] = ord[bb], ord[bb] = t;
            }
    double lmax = fmax(w[ord[0]], 0);
    for (size_t k = 0; k < n; k++) {
        size_t kk = ord[k];
        r->sv[k] = sqrt(fmax(w[kk], 0));
        size_t big = 0;
        for (size_t j = 0; j < n; j++)
            if (fabs(V[j][kk]) > fabs(V[big][kk])) big = j;
        double sg = V[big][kk] < 0 ? -1 : 1;
        for (size_t j = 0; j < n; j++) r->vt[k][j] = sg * V[j][kk];
    }
    r->has_sensitivity = 1;
    r->sensitivity_at = b->seq;
    size_t mf = 0; /* fitted targets (weight > 0) */
    for (size_t i = 0; i < m; i++) mf += c->t[i].weight > 0;
    if (mf > n) {
        r->has_cov = 1;
        r->sigma2 = b->cost / (double)(mf - n);
        double cu[EEH_STUDY_MAX_VARS][EEH_STUDY_MAX_VARS];
        for (size_t p = 0; p < n; p++)
            for (size_t q = 0; q < n; q++) {
                double s = 0;
                int undetermined = 0;
                for (size_t k = 0; k < n; k++) {
                    double lam = r->sv[k] * r->sv[k];
                    if (lam <= 1e-14 * lmax || lam == 0) {
                        if (r->vt[k][p] != 0 || r->vt[k][q] != 0) undetermined = 1;
                        continue;
                    }
                    s += r->vt[k][p] * r->vt[k][q] / lam;
                }
                cu[p][q] = undetermined ? NAN : r->sigma2 * s;
            }
        for (size_t p = 0; p < n; p++)
            for (size_t q = 0; q < n; q++) {
                r->cov[p][q] = cu[p][q] * dxdu(&st->var[p], b->x[p]) * dxdu(&st->var[q], b->x[q]);
                r->corr[p][q] = cu[p][q] / sqrt(cu[p][p] * cu[q][q]);
            }
    }
}

/* ---- eeh_study_calibrate ---- */

void eeh_calibration_result_destroy(eeh_calibration_result *r)
{
    free(r->all);
    r->all = NULL;
    r->n_all = 0;
    free(r->choices);
    r->choices = NULL;
    r->n_choices = 0;
}

static void fit_of(const cal_engine *e, eeh_calibration_fit *f, int *found)
{
    *found = e->have_rbest;
    if (*found) *f = e->rbest;
}

/* What engine e did, added to r (counts, runs, infeasible designs). */
static void add_counts(cal_engine *e, eeh_calibration_result *r)
{
    eeh_study_counts c = study_counts(e->e);
    long runs, infeasible;
    study_engine_cal_counts(e->e, &runs, &infeasible);
    if (!r->counts.backend[0]) snprintf(r->counts.backend, sizeof r->counts.backend, "%s", c.backend), r->counts.workers = c.workers;
    r->counts.simulated += c.simulated, r->counts.resumed += c.resumed, r->counts.cache_hits += c.cache_hits;
    r->counts.failed += c.failed, r->counts.companion_runs += c.companion_runs, r->counts.job_time += c.job_time;
    r->counts.journal_bad += c.journal_bad;
    r->runs += runs, r->infeasible += infeasible;
}

/* The error of a calibration in which no design succeeded: the first
 * failure's reason (as optimize's study_no_success); no report. */
static eeh_status no_success(const eeh_calibration *c, const eeh_study_point *all, size_t n, long failed, eeh_error *err)
{
    const eeh_study_point *f = NULL;
    for (size_t i = 0; i < n && !f; i++)
        if (!all[i].ok) f = &all[i];
    if (!n && c->st.maxtime > 0)
        return eeh_fail(err, EEH_E_SOLVER, "%s: no successful evaluation (no design evaluated: [study] maxtime = %g s was "
                        "spent before the first); no report written", c->st.path[0] ? c->st.path : "(built-in problem)",
                        c->st.maxtime);
    return eeh_fail(err, EEH_E_SOLVER, "%s: no successful evaluation (%ld failed%s%.0ld%s%s); no report written",
                    c->st.path[0] ? c->st.path : "(built-in problem)", failed, f ? "; the first, evaluation " : "",
                    f ? f->seq : 0L, f ? ": " : "", f ? f->reason : "");
}

static eeh_status calibrate_run(const eeh_calibration *c, const eeh_study_options *o, int none_ok,
                                eeh_calibration_result *r, eeh_error *err);
static eeh_status report(const eeh_calibration *c, const eeh_study_options *o, const eeh_calibration_result *r,
                         eeh_error *err);

/* "KEY=VALUE[,KEY=VALUE]" of a choice's discrete values */
static void choice_name(const eeh_calibration *c, const double *x, char *buf, size_t n)
{
    size_t off = 0;
    buf[0] = '\0';
    for (size_t i = c->ns; i < c->st.n_var && off < n; i++)
        off += (size_t)snprintf(buf + off, n - off, "%s%s=%.10g", i > c->ns ? "," : "", c->st.var[i].key, x[i]);
}

/* Discrete variables: one calibration per choice of their values (the
 * last variable fastest), each with its journal and report in
 * OUT/KEY=VALUE/; the fit is the best choice's, reported in OUT/ with the
 * comparison of every choice. */
static eeh_status calibrate_choices(const eeh_calibration *c, const eeh_study_options *o, eeh_calibration_result *r,
                                    eeh_error *err)
{
    const eeh_study *st = &c->st;
    size_t total = 1;
    for (size_t i = c->ns; i < st->n_var; i++) total *= (size_t)st->var[i].n_values;
    eeh_calibration *ck = malloc(sizeof *ck);
    eeh_calibration_result *rk = malloc(sizeof *rk);
    eeh_calibration_choice *ch = calloc(total, sizeof *ch);
    if (!ck || !rk || !ch) {
        free(ck), free(rk), free(ch);
        return eeh_fail(err, EEH_E_NOMEM, "out of memory");
    }
    eeh_status rs = EEH_OK;
    eeh_study_counts sum = {0};
    long runs = 0, infeasible = 0, best = -1;
    double wall = 0;
    int interrupted = 0;
    size_t done = 0;
    for (size_t q = 0; q < total && !rs && !interrupted; q++) {
        *ck = *c;
        ck->has_choice = 1;
        for (size_t i = st->n_var, rem = q; i-- > c->ns;) {
            size_t nv = (size_t)st->var[i].n_values;
            ck->fixed[i] = st->var[i].values[rem % nv];
            rem /= nv;
        }
        eeh_calibration_choice *h = &ch[q];
        memcpy(h->x, ck->fixed, sizeof h->x);
        choice_name(ck, ck->fixed, h->folder, sizeof h->folder);
        eeh_study_options ok = {0};
        if (o) ok = *o;
        char sub[EEH_PATH_LEN + sizeof h->folder + 2];
        if (o && o->out_dir) {
            snprintf(sub, sizeof sub, "%s/%s", o->out_dir, h->folder);
            ok.out_dir = sub;
        }
        memset(rk, 0, sizeof *rk);
        rs = calibrate_run(ck, &ok, 1, rk, err);
        if (rs) break;
        done++;
        h->found = rk->found, h->interrupted = rk->interrupted;
        h->feasible = rk->found && rk->best.feasible;
        h->cost = rk->found ? rk->best.cost : NAN;
        h->designs = rk->counts.simulated + rk->counts.resumed - rk->confirm_designs;
        if (rk->found) memcpy(h->x, rk->best.x, sizeof h->x);
        if (!sum.backend[0]) snprintf(sum.backend, sizeof sum.backend, "%s", rk->counts.backend), sum.workers = rk->counts.workers;
        sum.simulated += rk->counts.simulated, sum.resumed += rk->counts.resumed, sum.cache_hits += rk->counts.cache_hits;
        sum.failed += rk->counts.failed, sum.companion_runs += rk->counts.companion_runs, sum.job_time += rk->counts.job_time;
        sum.journal_bad += rk->counts.journal_bad;
        runs += rk->runs, infeasible += rk->infeasible, wall += rk->wall_time;
        interrupted |= rk->interrupted;
        if (rk->found && (best < 0 || fit_better(&rk->best, &r->best))) {
            eeh_calibration_result_destroy(r);
            *r = *rk; /* the best so far: its fit, sensitivity and designs */
            best = (long)q;
        } else {
            eeh_calibration_result_destroy(rk);
        }
    }
    free(ck), free(rk);
    if (rs) {
        free(ch);
        return rs;
    }
    r->found = best >= 0;
    r->choices = ch, r->n_choices = done, r->choice = best;
    r->counts = sum, r->runs = runs, r->infeasible = infeasible, r->wall_time = wall;
    r->interrupted = interrupted;
    if (!r->found && !interrupted)
        return eeh_fail(err, EEH_E_SOLVER, "%s: no successful evaluation for any of the %zu choices of the discrete "
                        "variables (their journals are in the sub-folders); no report written",
                        st->path[0] ? st->path : "(built-in problem)", total);
    if (o && o->out_dir && r->found) rs = report(c, o, r, err);
    return rs;
}

/* 1: a target's set = or inner search changes the array (eeh.count,
 * eeh.positions), so whether eeh.pitch acts is judged per run */
static int targets_change_array(const eeh_calibration *c)
{
    static const char *const array_keys[] = {"eeh.count", "eeh.positions"};
    for (size_t i = 0; i < c->n; i++)
        for (size_t k = 0; k < 2; k++) {
            for (size_t j = 0; j < c->t[i].ov.n; j++)
                if (eeh_param_same(c->t[i].ov.key[j], array_keys[k])) return 1;
            if (c->t[i].kind != T_VALUE && c->t[i].inner.key[0] && eeh_param_same(c->t[i].inner.key, array_keys[k]))
                return 1;
        }
    return 0;
}

eeh_status eeh_study_calibrate(const eeh_calibration *c, const eeh_study_options *o, eeh_calibration_result *r,
                               eeh_error *err)
{
    memset(r, 0, sizeof *r);
    r->choice = -1;
    /* a variable that cannot change anything (eeh.pitch with one harvester)
     * is refused as for optimize, unless a target changes the array */
    eeh_status rs = targets_change_array(c) ? EEH_OK : study_vars_effective(&c->st, err);
    if (rs) return rs;
    study_lock lk; /* one study per output folder (engine.c) */
    rs = study_lock_out(&lk, o, err);
    if (rs) return rs;
    if (c->ns < c->st.n_var && !c->has_choice) rs = calibrate_choices(c, o, r, err);
    else rs = calibrate_run(c, o, 0, r, err);
    if (rs) eeh_calibration_result_destroy(r);
    study_unlock_out(&lk, rs);
    return rs;
}

/* at most this many sensitivity rounds (a round whose differences find a
 * better design moves the fit there and takes the differences again) */
enum { SENS_ROUNDS = 8 };

/* none_ok: nothing successful is not an error (one choice of several) */
static eeh_status calibrate_run(const eeh_calibration *c, const eeh_study_options *o, int none_ok,
                                eeh_calibration_result *r, eeh_error *err)
{
    const eeh_study *st = &c->st;
    cal_engine *e;
    eeh_status rs = engine_create(&e, c, st, o, "calibrate", err);
    if (rs) return rs;
    search(e);
    fit_of(e, &r->search_best, &r->found);
    /* the fit is the best design evaluated: when the sensitivity's
     * differences find a better one, it becomes the fit and the
     * differences are taken there again */
    for (int round = 0; r->found && c->sensitivity && !e->stop && round < SENS_ROUNDS; round++) {
        long at = r->search_best.seq;
        sensitivity(e, r);
        int any;
        fit_of(e, &r->search_best, &any);
        if (r->search_best.seq == at) break;
    }
    r->best = r->search_best;
    rs = study_engine_error(e->e, err);
    r->interrupted = e->stop || study_stopped(e->e);
    add_counts(e, r);
    eeh_study_point *pts = NULL;
    double *tv = NULL;
    size_t n = study_engine_cal_all(e->e, &pts, &tv);
    r->all = malloc((n ? n : 1) * sizeof *r->all);
    if (r->all) {
        for (size_t i = 0; i < n; i++) fit_from(c, &pts[i], tv + i * c->n, &r->all[i]);
        r->n_all = n;
    }
    if (!rs && !r->found && !r->interrupted && !none_ok) rs = no_success(c, pts, n, r->counts.failed, err);
    free(pts), free(tv);
    r->wall_time = study_elapsed(e->e);
    engine_destroy(e);

    if (!rs && st->confirm && r->found && !r->interrupted) {
        eeh_study *two = malloc(sizeof *two);
        if (!two) return eeh_fail(err, EEH_E_NOMEM, "out of memory");
        *two = *st;
        rs = eeh_params_set(&two->base, "eeh.coupling", "two_way", err);
        if (!rs) rs = engine_create(&e, c, two, o, "calibrate-confirm", err);
        if (rs) {
            free(two);
            return rs;
        }
        int stop = design_eval(e, r->search_best.x, &r->confirm_start);
        if (!stop && st->confirm_maxeval > 1 && r->confirm_start.ok) {
            octx oc;
            memset(&oc, 0, sizeof oc);
            oc.e = e;
            double u[EEH_STUDY_MAX_VARS], step[EEH_STUDY_MAX_VARS];
            oc.best = r->confirm_start, oc.have_best = 1;
            best_u(two, &oc, u);
            for (size_t i = 0; i < c->ns; i++) step[i] = st->confirm_step;
            two->local_maxeval = st->confirm_maxeval;
            search_phase ph = {st->local >= 0 ? st->local : study_alg_default(1), -1, st->confirm_maxeval, 0,
                               st->ftol_rel, 0.0, step};
            search_fn fn = outer_fn(&oc);
            search_phase_run(two, study_elapsed(e->e), &ph, &fn, u);
        }
        int any;
        eeh_calibration_fit best;
        fit_of(e, &best, &any);
        if (any) {
            r->best = best;
            r->confirmed = 1;
        }
        rs = study_engine_error(e->e, err);
        eeh_study_counts before = r->counts;
        add_counts(e, r);
        r->confirm_designs = (r->counts.simulated - before.simulated) + (r->counts.resumed - before.resumed);
        r->confirm_time = study_elapsed(e->e);
        r->wall_time += r->confirm_time;
        if (e->stop || study_stopped(e->e)) r->interrupted = 1;
        engine_destroy(e);
        free(two);
    }
    if (!rs && o && o->out_dir && r->found) rs = report(c, o, r, err);
    return rs;
}

/* ---- report: calibration.json, calibration.md, fit plot ---- */

static const char *unit_of_key(const char *key)
{
    const eeh_param_info *in = eeh_param_find(key);
    return in ? in->unit : "";
}

static const char *unit_of_target(const cal_target *t)
{
    if (t->kind == T_ARGMAX || t->kind == T_ARGMIN) return unit_of_key(t->inner.key);
    size_t n;
    const eeh_summary_info *tab = eeh_summary_table(&n);
    for (size_t i = 0; i < n; i++)
        if (!strcmp(tab[i].name, t->figure)) return tab[i].unit;
    return "";
}

static void target_what(const cal_target *t, char *buf, size_t n)
{
    char ov[600];
    study_overrides_format(&t->ov, ov, sizeof ov);
    if (t->kind == T_VALUE)
        snprintf(buf, n, "%s%s%s", t->figure, ov[0] ? " at " : "", ov);
    else
        snprintf(buf, n, "%s %s over %s in [%g, %g]%s%s", kind_names[t->kind], t->figure, t->inner.key, t->inner.lower,
                 t->inner.upper, ov[0] ? " at " : "", ov);
}

static json_t *fit_json(const eeh_calibration *c, const eeh_calibration_fit *f)
{
    json_t *o = json_object(), *p = json_object(), *ts = json_array();
    for (size_t i = 0; i < c->st.n_var; i++) json_object_set_new(p, c->st.var[i].key, json_real(f->x[i]));
    json_object_set_new(o, "parameters", p);
    for (size_t k = 0; k < c->n; k++) {
        json_t *t = json_object();
        json_object_set_new(t, "name", json_string(c->t[k].name));
        json_object_set_new(t, "value", json_real(c->t[k].value));
        json_object_set_new(t, "fitted", eeh_json_number(f->fitted[k]));
        json_object_set_new(t, "residual", eeh_json_number(f->residual[k]));
        json_array_append_new(ts, t);
    }
    json_object_set_new(o, "targets", ts);
    json_object_set_new(o, "cost", eeh_json_number(f->ok ? f->cost : NAN));
    json_object_set_new(o, "feasible", json_boolean(f->ok && f->feasible));
    json_object_set_new(o, "evaluation", json_integer(f->seq));
    return o;
}

static void combination(const eeh_study *st, const double *v, char *buf, size_t n)
{
    size_t used = 0;
    buf[0] = '\0';
    for (size_t j = 0; j < st->n_var && used + 1 < n; j++) {
        if (fabs(v[j]) < 0.2) continue;
        int w = snprintf(buf + used, n - used, "%s%+.2f %s", used ? " " : "", v[j], st->var[j].key);
        if (w < 0) break;
        used += (size_t)w;
        if (used >= n) used = n - 1;
    }
}

static int at_bound(const eeh_study_var *v, double x)
{
    double u = study_x_to_u(v, x);
    return u <= 1e-3 ? -1 : u >= 1 - 1e-3 ? 1 : 0;
}

static json_t *report_json(const eeh_calibration *c, const eeh_study_options *opt, const eeh_calibration_result *r)
{
    const eeh_study *st = &c->st;
    json_t *o = json_object();
    char hash[40];
    snprintf(hash, sizeof hash, "fnv1a64:%016llx", (unsigned long long)st->problem_hash);
    json_object_set_new(o, "tool", json_string("eeh"));
    json_object_set_new(o, "version", json_string(eeh_version()));
    json_object_set_new(o, "command", json_string("calibrate"));
    json_t *pb = json_object();
    json_object_set_new(pb, "path", json_string(st->path));
    json_object_set_new(pb, "name", json_string(st->name));
    json_object_set_new(pb, "hash", json_string(hash));
    study_json_sets(pb, opt);
    json_object_set_new(o, "problem", pb);
    json_object_set_new(o, "algorithm", json_string(study_alg_name(st->algorithm)));
    json_object_set_new(o, "local", json_string(study_alg_name(st->local)));
    json_object_set_new(o, "seed", json_integer((json_int_t)st->seed));
    json_object_set_new(o, "starts", json_integer(st->starts));
    json_object_set_new(o, "threads", json_integer(st->threads));
    json_object_set_new(o, "backend", study_backend_json(&r->counts, r->wall_time));
    json_object_set_new(o, "search_coupling", json_string(st->base.coupling == EEH_COUPLING_ONE_WAY ? "one_way" : "two_way"));
    json_t *vars = json_array();
    for (size_t i = 0; i < st->n_var; i++) {
        const eeh_study_var *v = &st->var[i];
        json_t *j = json_object();
        json_object_set_new(j, "key", json_string(v->key));
        json_object_set_new(j, "unit", json_string(unit_of_key(v->key)));
        json_object_set_new(j, "lower", json_real(v->lower));
        json_object_set_new(j, "upper", json_real(v->upper));
        json_object_set_new(j, "scale", json_string(v->n_values ? "discrete" : v->log_scale ? "log" : "linear"));
        if (v->n_values) {
            json_t *vals = json_array();
            for (int k = 0; k < v->n_values; k++) json_array_append_new(vals, json_real(v->values[k]));
            json_object_set_new(j, "values", vals);
        }
        json_object_set_new(j, "fitted", json_real(r->best.x[i]));
        int bnd = at_bound(v, r->best.x[i]);
        json_object_set_new(j, "at_bound", json_string(v->n_values ? "discrete" : bnd < 0 ? "lower" : bnd > 0 ? "upper" : "no"));
        json_object_set_new(j, "std_error", r->has_cov && i < c->ns ? eeh_json_number(sqrt(r->cov[i][i])) : json_null());
        json_array_append_new(vars, j);
    }
    json_object_set_new(o, "variables", vars);
    json_t *params = json_object();
    for (size_t i = 0; i < st->n_var; i++) json_object_set_new(params, st->var[i].key, json_real(r->best.x[i]));
    json_object_set_new(o, "parameters", params);
    json_t *ts = json_array();
    for (size_t k = 0; k < c->n; k++) {
        const cal_target *t = &c->t[k];
        json_t *j = json_object();
        char what[800], ov[600];
        target_what(t, what, sizeof what);
        study_overrides_format(&t->ov, ov, sizeof ov);
        json_object_set_new(j, "name", json_string(t->name));
        json_object_set_new(j, "kind", json_string(kind_names[t->kind]));
        json_object_set_new(j, "figure", json_string(t->figure));
        json_object_set_new(j, "what", json_string(what));
        json_object_set_new(j, "set", json_string(ov));
        if (t->kind != T_VALUE) {
            json_object_set_new(j, "key", json_string(t->inner.key));
            json_object_set_new(j, "lower", json_real(t->inner.lower));
            json_object_set_new(j, "upper", json_real(t->inner.upper));
        }
        json_object_set_new(j, "unit", json_string(unit_of_target(t)));
        json_object_set_new(j, "value", json_real(t->value));
        json_object_set_new(j, "source", json_string(t->source));
        json_object_set_new(j, "weight", json_real(t->weight));
        json_object_set_new(j, "scale", json_string(t->log_res ? "log" : "relative"));
        json_object_set_new(j, "fitted", eeh_json_number(r->best.fitted[k]));
        json_object_set_new(j, "residual", eeh_json_number(r->best.residual[k]));
        json_object_set_new(j, "relative_error", eeh_json_number(r->best.fitted[k] / t->value - 1.0));
        json_array_append_new(ts, j);
    }
    json_object_set_new(o, "targets", ts);
    json_object_set_new(o, "cost", eeh_json_number(r->found ? r->best.cost : NAN));
    json_object_set_new(o, "feasible", json_boolean(r->found && r->best.feasible));
    json_t *ev = json_object();
    json_object_set_new(ev, "designs", json_integer(r->counts.simulated));
    json_object_set_new(ev, "resumed", json_integer(r->counts.resumed));
    json_object_set_new(ev, "cache_hits", json_integer(r->counts.cache_hits));
    json_object_set_new(ev, "failed", json_integer(r->counts.failed));
    json_object_set_new(ev, "infeasible", json_integer(r->infeasible));
    json_object_set_new(ev, "runs", json_integer(r->runs));
    json_object_set_new(ev, "companion_runs", json_integer(r->counts.companion_runs));
    json_object_set_new(ev, "job_time", json_real(r->counts.job_time));
    json_object_set_new(o, "evaluations", ev);
    json_object_set_new(o, "wall_time", json_real(r->wall_time));
    json_object_set_new(o, "interrupted", json_boolean(r->interrupted));
    if (r->confirmed) {
        json_t *cf = json_object();
        json_object_set_new(cf, "search", fit_json(c, &r->search_best));
        json_object_set_new(cf, "two_way_at_search", fit_json(c, &r->confirm_start));
        json_object_set_new(cf, "designs", json_integer(r->confirm_designs));
        json_object_set_new(cf, "wall_time", json_real(r->confirm_time));
        json_object_set_new(o, "confirmation", cf);
    } else {
        json_object_set_new(o, "confirmation", json_null());
    }
    if (r->has_sensitivity) {
        size_t n = c->ns; /* the continuous variables */
        json_t *se = json_object(), *jac = json_array(), *svs = json_array(), *dirs = json_array(), *ns = json_array();
        json_object_set_new(se, "at", json_string(r->confirmed ? "search optimum (search coupling)" : "optimum"));
        json_object_set_new(se, "evaluation", json_integer(r->sensitivity_at));
        if (r->sensitivity_at != r->search_best.seq) /* the rounds ran out: the differences found the fit */
            json_object_set_new(se, "note", json_string("taken at an earlier design: its differences found the fit"));
        json_object_set_new(se, "coordinates", json_string("u: fraction of each variable's search range (log10 range for log scale)"));
        json_object_set_new(se, "fd_step", json_real(r->fd_step));
        for (size_t i = 0; i < c->n; i++) {
            json_t *row = json_object();
            for (size_t j = 0; j < n; j++) json_object_set_new(row, st->var[j].key, eeh_json_number(r->jac[i][j]));
            json_t *rr = json_object();
            json_object_set_new(rr, "target", json_string(c->t[i].name));
            json_object_set_new(rr, "d_residual_du", row);
            json_array_append_new(jac, rr);
        }
        json_object_set_new(se, "jacobian", jac);
        for (size_t k = 0; k < n; k++) {
            json_array_append_new(svs, eeh_json_number(r->sv[k]));
            json_t *d = json_object(), *vec = json_object();
            for (size_t j = 0; j < n; j++) json_object_set_new(vec, st->var[j].key, json_real(r->vt[k][j]));
            char txt[600];
            combination(st, r->vt[k], txt, sizeof txt);
            double ratio = r->sv[0] > 0 ? r->sv[k] / r->sv[0] : 0;
            json_object_set_new(d, "singular_value", eeh_json_number(r->sv[k]));
            json_object_set_new(d, "ratio", eeh_json_number(ratio));
            json_object_set_new(d, "vector", vec);
            json_object_set_new(d, "combination", json_string(txt));
            json_array_append_new(dirs, d);
            if (ratio < c->singular_ratio) json_array_append_new(ns, json_string(txt));
        }
        json_object_set_new(se, "singular_values", svs);
        json_object_set_new(se, "directions", dirs);
        json_object_set_new(se, "singular_ratio", json_real(c->singular_ratio));
        json_object_set_new(se, "near_singular", ns);
        if (r->has_cov) {
            json_t *cv = json_object(), *cm = json_array(), *cr = json_array();
            json_object_set_new(cv, "sigma2", json_real(r->sigma2));
            size_t mf = 0;
            for (size_t i = 0; i < c->n; i++) mf += c->t[i].weight > 0;
            json_object_set_new(cv, "dof", json_integer((json_int_t)(mf - n)));
            for (size_t p = 0; p < n; p++) {
                json_t *a = json_array(), *b = json_array();
                for (size_t q = 0; q < n; q++) {
                    json_array_append_new(a, eeh_json_number(r->cov[p][q]));
                    json_array_append_new(b, eeh_json_number(r->corr[p][q]));
                }
                json_array_append_new(cm, a), json_array_append_new(cr, b);
            }
            json_object_set_new(cv, "matrix", cm);
            json_object_set_new(cv, "correlation", cr);
            json_object_set_new(se, "covariance", cv);
        } else {
            json_object_set_new(se, "covariance", json_null());
        }
        json_object_set_new(o, "sensitivity", se);
    } else {
        json_object_set_new(o, "sensitivity", json_null());
    }
    json_t *h = json_array();
    for (size_t i = 0; i < r->n_all; i++) {
        const eeh_calibration_fit *f = &r->all[i];
        json_t *j = json_object(), *x = json_object();
        for (size_t v = 0; v < st->n_var; v++) json_object_set_new(x, st->var[v].key, json_real(f->x[v]));
        json_object_set_new(j, "evaluation", json_integer(f->seq));
        json_object_set_new(j, "x", x);
        json_object_set_new(j, "cost", eeh_json_number(f->ok ? f->cost : NAN));
        json_object_set_new(j, "feasible", json_boolean(f->ok && f->feasible));
        json_array_append_new(h, j);
    }
    json_object_set_new(o, "history", h);
    if (c->has_choice) { /* one choice of the discrete variables: `eeh check` re-runs just it */
        json_t *ch = json_object();
        for (size_t i = c->ns; i < st->n_var; i++) json_object_set_new(ch, st->var[i].key, json_real(c->fixed[i]));
        json_object_set_new(o, "choice", ch);
    }
    if (r->n_choices) { /* every choice, the fit's marked */
        json_t *a = json_array();
        for (size_t q = 0; q < r->n_choices; q++) {
            const eeh_calibration_choice *h = &r->choices[q];
            json_t *j = json_object(), *x = json_object();
            for (size_t i = 0; i < st->n_var; i++) json_object_set_new(x, st->var[i].key, json_real(h->x[i]));
            json_object_set_new(j, "folder", json_string(h->folder));
            json_object_set_new(j, "parameters", x);
            json_object_set_new(j, "cost", eeh_json_number(h->found ? h->cost : NAN));
            json_object_set_new(j, "feasible", json_boolean(h->feasible));
            json_object_set_new(j, "designs", json_integer(h->designs));
            json_object_set_new(j, "fit", json_boolean((long)q == r->choice));
            json_array_append_new(a, j);
        }
        json_object_set_new(o, "choices", a);
    }
    return o;
}

/* A table through the shared study_md, then a blank line; t is reused. */
static void mdput(FILE *md, study_md *t)
{
    study_md_put(md, t);
    fputc('\n', md);
    t->n = 0;
}

static void md_targets(FILE *md, study_md *t, const eeh_calibration *c, const eeh_calibration_fit *f)
{
    t->ncols = 7;
    const char *h[] = {"target", "what", "value", "fitted", "error", "weight", "residual"};
    for (int i = 0; i < 7; i++) study_md_cell(t, "%s", h[i]);
    for (size_t k = 0; k < c->n; k++) {
        const cal_target *tg = &c->t[k];
        char what[800];
        target_what(tg, what, sizeof what);
        const char *u = unit_of_target(tg);
        int unit = u[0] && strcmp(u, "1");
        study_md_cell(t, "%s", tg->name);
        study_md_cell(t, "%s", what);
        study_md_cell(t, "%.6g%s%s", tg->value, unit ? " " : "", unit ? u : "");
        study_md_cell(t, "%.6g", f->fitted[k]);
        study_md_cell(t, "%+.1f %%", 100 * (f->fitted[k] / tg->value - 1));
        if (tg->weight > 0) study_md_cell(t, "%g%s", tg->weight, tg->log_res ? " (log)" : "");
        else study_md_cell(t, "0 (reported, not fitted)");
        if (tg->weight > 0) study_md_cell(t, "%+.4f", f->residual[k]);
        else study_md_cell(t, "report only");
    }
    mdput(md, t);
}

static eeh_status report(const eeh_calibration *c, const eeh_study_options *o, const eeh_calibration_result *r,
                         eeh_error *err)
{
    const eeh_study *st = &c->st;
    eeh_commit g;
    char path[EEH_IO_PATH_MAX];
    FILE *fj = NULL, *md = NULL;
    eeh_commit_begin(&g);
    snprintf(path, sizeof path, "%s/calibration.json", o->out_dir);
    eeh_status s = eeh_commit_open(&g, path, &fj, err);
    json_t *root = s ? NULL : report_json(c, o, r);
    if (root) study_problem_where(json_object_get(root, "problem"), o->out_dir); /* `eeh check` from anywhere */
    if (!s) s = root ? eeh_json_write(fj, root, err) : eeh_fail(err, EEH_E_NOMEM, "out of memory");
    json_decref(root);
    snprintf(path, sizeof path, "%s/calibration.md", o->out_dir);
    if (!s) s = eeh_commit_open(&g, path, &md, err);
    if (s) {
        eeh_commit_abort(&g);
        return s;
    }
    study_md *t = calloc(1, sizeof *t);
    if (!t) {
        eeh_commit_abort(&g);
        return eeh_fail(err, EEH_E_NOMEM, "out of memory");
    }
    fprintf(md, "# Calibration: %s\n\n", st->name);
    fprintf(md, "Problem `%s`", st->path[0] ? st->path : "(built-in)");
    for (size_t k = 0; k < o->n_sets; k++) fprintf(md, "%s`--set %s`", k ? ", " : " with ", o->sets[k]);
    fprintf(md, "; %s then %s (seed %llu, %d start%s), search coupling %s%s. "
                "Cost = sum of squared weighted residuals (relative: w (fitted - value)/|value|; log: w ln(fitted/value)).\n\n",
            study_alg_name(st->algorithm), study_alg_name(st->local), (unsigned long long)st->seed, st->starts, st->starts == 1 ? "" : "s",
            st->base.coupling == EEH_COUPLING_ONE_WAY ? "one-way" : "two-way",
            r->confirmed ? ", two-way confirmation" : "");
    if (!r->found) fprintf(md, "**No design could be evaluated.**\n\n");
    fprintf(md, "## Parameters\n\n");
    t->ncols = 6;
    const char *hp[] = {"parameter", "fitted", "unit", "search range", "at bound", "std. error"};
    for (int i = 0; i < 6; i++) study_md_cell(t, "%s", hp[i]);
    for (size_t i = 0; i < st->n_var; i++) {
        const eeh_study_var *v = &st->var[i];
        int b = at_bound(v, r->best.x[i]);
        study_md_cell(t, "%s", v->key);
        study_md_cell(t, "%.6g", r->best.x[i]);
        study_md_cell(t, "%s", unit_of_key(v->key));
        if (v->n_values) {
            char vals[200];
            size_t off = 0;
            for (int k = 0; k < v->n_values && off < sizeof vals; k++)
                off += (size_t)snprintf(vals + off, sizeof vals - off, "%s%g", k ? " " : "", v->values[k]);
            study_md_cell(t, "values %s", vals);
            study_md_cell(t, "discrete");
            study_md_cell(t, "n/a (discrete)");
            continue;
        }
        study_md_cell(t, "[%g, %g]%s", v->lower, v->upper, v->log_scale ? " log" : "");
        study_md_cell(t, "%s", b < 0 ? "lower" : b > 0 ? "upper" : "no");
        if (r->has_cov && isfinite(r->cov[i][i])) study_md_cell(t, "%.3g", sqrt(r->cov[i][i]));
        else study_md_cell(t, "%s", r->has_cov ? "undetermined" : "n/a (targets <= variables)");
    }
    mdput(md, t);
    if (r->n_choices) {
        /* one fit per choice of the discrete variables; the best is the fit */
        fprintf(md, "## Choices of the discrete variables\n\nOne calibration of the continuous variables per choice "
                    "(its report in the sub-folder); the fit is the best (feasible first, then the lower cost).\n\n");
        t->ncols = 5;
        const char *hc[] = {"choice", "cost", "feasible", "designs", "fit"};
        for (int i = 0; i < 5; i++) study_md_cell(t, "%s", hc[i]);
        for (size_t q = 0; q < r->n_choices; q++) {
            const eeh_calibration_choice *h = &r->choices[q];
            study_md_cell(t, "[%s](%s/calibration.md)", h->folder, h->folder);
            if (h->found) study_md_cell(t, "%.6g", h->cost);
            else study_md_cell(t, "no successful design");
            study_md_cell(t, "%s", h->feasible ? "yes" : "no");
            study_md_cell(t, "%ld", h->designs);
            study_md_cell(t, "%s", (long)q == r->choice ? "**the fit**" : "");
        }
        mdput(md, t);
    }
    fprintf(md, "## Targets%s\n\n", r->confirmed ? " (two-way, reported fit)" : "");
    md_targets(md, t, c, &r->best);
    char where[128];
    study_backend_text(&r->counts, r->wall_time, where, sizeof where);
    fprintf(md, "Cost %.6g%s; %ld designs evaluated (%ld from the journal, %ld cache hits, %ld failed, %ld infeasible), %ld model runs, %.1f s on %s.%s\n\n",
            r->best.cost, r->found && !r->best.feasible ? " (**infeasible**: no design kept contact and met the constraints)" : "",
            r->counts.simulated, r->counts.resumed, r->counts.cache_hits, r->counts.failed, r->infeasible, r->runs,
            r->wall_time, where, r->interrupted ? " **Interrupted** (best so far)." : "");
    if (r->confirmed) {
        fprintf(md, "## Search optimum (%s)\n\n", st->base.coupling == EEH_COUPLING_ONE_WAY ? "one-way" : "two-way");
        md_targets(md, t, c, &r->search_best);
        fprintf(md, "Search cost %.6g; the same parameters two-way: cost %.6g; after the two-way polish (%ld designs, %.1f s): %.6g.\n\n",
                r->search_best.cost, r->confirm_start.cost, r->confirm_designs, r->confirm_time, r->best.cost);
    }
    if (r->has_sensitivity) {
        size_t n = c->ns; /* the continuous variables */
        fprintf(md, "## Local sensitivity\n\nAt the %s, in u = the fraction of each variable's search range "
                    "(of its log10 range for log scale); central differences, step %g.\n\n",
                r->confirmed ? "search optimum (search coupling)" : "optimum", r->fd_step);
        if (r->sensitivity_at != r->search_best.seq)
            fprintf(md, "Taken at evaluation %ld: its differences found the fit (evaluation %ld) after %d rounds of "
                        "differences, each moving to the best design they found.\n\n",
                    r->sensitivity_at, r->search_best.seq, SENS_ROUNDS);
        t->ncols = n + 1;
        study_md_cell(t, "d residual / d u");
        for (size_t j = 0; j < n; j++) study_md_cell(t, "%s", st->var[j].key);
        for (size_t i = 0; i < c->n; i++) {
            study_md_cell(t, "%s", c->t[i].name);
            for (size_t j = 0; j < n; j++) study_md_cell(t, "%+.3g", r->jac[i][j]);
        }
        mdput(md, t);
        t->ncols = 3;
        study_md_cell(t, "singular value"), study_md_cell(t, "ratio to largest"), study_md_cell(t, "direction (unit vector in u; components >= 0.2)");
        for (size_t k = 0; k < n; k++) {
            char txt[600];
            combination(st, r->vt[k], txt, sizeof txt);
            study_md_cell(t, "%.4g", r->sv[k]);
            study_md_cell(t, "%.3g%s", r->sv[0] > 0 ? r->sv[k] / r->sv[0] : 0,
                r->sv[0] > 0 && r->sv[k] / r->sv[0] < c->singular_ratio ? " (near-singular)" : "");
            study_md_cell(t, "%s", txt);
        }
        mdput(md, t);
        int any = 0;
        for (size_t k = 0; k < n; k++)
            if (!(r->sv[0] > 0) || r->sv[k] / r->sv[0] < c->singular_ratio) {
                char txt[600];
                combination(st, r->vt[k], txt, sizeof txt);
                if (!any) fprintf(md, "Not determined by the targets (singular value below %g of the largest): ", c->singular_ratio);
                fprintf(md, "%s`%s`", any ? "; " : "", txt);
                any = 1;
            }
        fprintf(md, "%s\n\n", any ? "." : "Every direction is determined by the targets (no singular value below the ratio).");
        if (r->has_cov) {
            fprintf(md, "Correlation of the parameters (covariance = s^2 (J^T J)^-1, s^2 = cost / (targets - variables) = %.4g):\n\n", r->sigma2);
            t->ncols = n + 1;
            study_md_cell(t, " ");
            for (size_t j = 0; j < n; j++) study_md_cell(t, "%s", st->var[j].key);
            for (size_t p = 0; p < n; p++) {
                study_md_cell(t, "%s", st->var[p].key);
                for (size_t q = 0; q < n; q++) study_md_cell(t, "%+.2f", r->corr[p][q]);
            }
            mdput(md, t);
        } else {
            fprintf(md, "No covariance: the fitted targets (weight > 0) are not more than the %zu variables: no degree of freedom for the residual variance.\n\n", n);
        }
    }
    /* plot: target value and fitted value per target, relative to the target */
    double *xs = malloc(3 * (c->n ? c->n : 1) * sizeof *xs);
    if (xs && c->n) {
        double *y1 = xs + c->n, *y2 = y1 + c->n;
        for (size_t k = 0; k < c->n; k++) xs[k] = (double)(k + 1), y1[k] = 1.0, y2[k] = r->best.fitted[k] / c->t[k].value;
        eeh_plot_series se[2] = {{"target", xs, y1, c->n, 0}, {"fitted", xs, y2, c->n, 0}};
        eeh_plot_draw dr[2] = {EEH_DRAW_LINES, EEH_DRAW_MARKER};
        char title[160];
        snprintf(title, sizeof title, "fitted / target value (targets 1..%zu as in the table)", c->n);
        eeh_plot_style sty = {.title = title, .xlabel = "target number", .ylabel = "fitted / target", .draw = dr,
                              .paper = o->plot_paper};
        eeh_error pe = {0};
        eeh_commit_mark m = eeh_commit_save(&g);
        const char *ext = o->plot_format && o->plot_format[0] ? o->plot_format : "png";
        snprintf(path, sizeof path, "%s/fit.%s", o->out_dir, ext);
        if (eeh_plot_lines(&g, path, &sty, se, 2, &pe) == EEH_OK) {
            fprintf(md, "![fitted / target](fit.%s)\n", ext);
        } else {
            eeh_commit_rollback(&g, m);
            fprintf(md, "(plot: %s)\n", pe.msg);
        }
    }
    free(xs);
    free(t);
    return eeh_commit_finish(&g, err);
}

/* ---- eeh check of a calibration report ---- */

static double jnum(json_t *v) { return json_is_number(v) ? json_number_value(v) : NAN; }

eeh_status study_calibration_check(json_t *root, const char *report_json, const char *path, FILE *out, int *pass,
                                   eeh_error *err)
{
    *pass = 0;
    json_t *pb = json_object_get(root, "problem");
    const char *hash = json_string_value(json_object_get(pb, "hash"));
    json_t *params = json_object_get(root, "parameters");
    if (!path || !path[0] || !hash || !json_is_object(params))
        return eeh_fail(err, EEH_E_INPUT, "%s: not an `eeh calibrate` report (needs problem.path, problem.hash, parameters)",
                        report_json);
    json_t *sets = json_object_get(pb, "set");
    if (sets && !json_is_array(sets))
        return eeh_fail(err, EEH_E_INPUT, "%s: problem.set: expected an array of \"KEY=VALUE\" strings (the --set list)", report_json);
    for (size_t k = 0; k < json_array_size(sets); k++)
        if (!json_is_string(json_array_get(sets, k)))
            return eeh_fail(err, EEH_E_INPUT, "%s: problem.set[%zu]: expected a \"KEY=VALUE\" string", report_json, k);
    eeh_calibration *c;
    eeh_status s = eeh_calibration_create(&c, path, err);
    for (size_t k = 0; !s && k < json_array_size(sets); k++)
        s = eeh_calibration_set(c, json_string_value(json_array_get(sets, k)), err);
    json_t *choice = json_object_get(root, "choice");
    for (size_t i = s ? 0 : c->ns; !s && choice && i < c->st.n_var; i++) {
        /* one choice of the discrete variables (its sub-folder's report): just it */
        double v = jnum(json_object_get(choice, c->st.var[i].key));
        const eeh_study_var *dv = &c->st.var[i];
        int known = 0;
        for (int k = 0; k < dv->n_values; k++) known |= dv->values[k] == v;
        if (!known)
            s = eeh_fail(err, EEH_E_INPUT, "%s: choice.%s = %g: not one of its values in the problem", report_json,
                         dv->key, v);
        c->fixed[i] = v;
        c->has_choice = 1;
    }
    if (!s && json_array_size(sets)) s = eeh_calibration_check_base(c, err);
    if (s) {
        if (c) eeh_calibration_destroy(c), c = NULL;
        eeh_error_prefix(err, "%s: problem of the report: ", report_json);
        return s;
    }
    char now[40];
    snprintf(now, sizeof now, "fnv1a64:%016llx", (unsigned long long)c->st.problem_hash);
    if (strcmp(now, hash)) {
        s = eeh_fail(err, EEH_E_INPUT, "%s: problem %s changed since the report (hash %s, report %s); re-run `eeh calibrate`",
                     report_json, path, now, hash);
        eeh_calibration_destroy(c);
        return s;
    }
    eeh_study_options o = {0};
    o.quiet = 1;
    eeh_calibration_result *r = malloc(sizeof *r);
    if (!r) {
        eeh_calibration_destroy(c);
        return eeh_fail(err, EEH_E_NOMEM, "out of memory");
    }
    if ((s = eeh_study_calibrate(c, &o, r, err))) {
        eeh_calibration_destroy(c);
        free(r);
        return s;
    }
    const eeh_study *st = &c->st;
    if (out) {
        fprintf(out, "%s: re-ran %s (%ld designs)\n", report_json, path, r->counts.simulated);
        fprintf(out, "  %-28s %-20s %-20s %-12s %s\n", "figure", "expected", "got", "tolerance", "");
    }
    int all = r->found;
    for (size_t i = 0; i < st->n_var; i++) {
        double e = st->has_expected_x[i] ? st->expected_x[i] : jnum(json_object_get(params, st->var[i].key));
        double tol = fmax(st->x_tol_rel * fabs(e), st->x_tol_abs), got = r->best.x[i];
        int ok = isfinite(e) && isfinite(got) && fabs(got - e) <= tol;
        if (out) fprintf(out, "  %-28s %-20.10g %-20.10g %-12.3g %s\n", st->var[i].key, e, got, tol, ok ? "ok" : "FAIL");
        all &= ok;
    }
    json_t *ts = json_object_get(root, "targets");
    for (size_t k = 0; k < c->n; k++) {
        double e = NAN;
        for (size_t j = 0; j < json_array_size(ts); j++) {
            json_t *t = json_array_get(ts, j);
            const char *nm = json_string_value(json_object_get(t, "name"));
            if (nm && !strcmp(nm, c->t[k].name)) e = jnum(json_object_get(t, "fitted"));
        }
        double tol = fmax(st->f_tol_rel * fabs(e), st->f_tol_abs), got = r->best.fitted[k];
        int ok = isfinite(e) && isfinite(got) && fabs(got - e) <= tol;
        char label[96];
        snprintf(label, sizeof label, "target %s", c->t[k].name);
        if (out) fprintf(out, "  %-28s %-20.10g %-20.10g %-12.3g %s\n", label, e, got, tol, ok ? "ok" : "FAIL");
        all &= ok;
    }
    double e = st->has_expected_f ? st->expected_f : jnum(json_object_get(root, "cost"));
    double tol = fmax(st->f_tol_rel * fabs(e), st->f_tol_abs);
    int ok = isfinite(e) && fabs(r->best.cost - e) <= tol;
    if (out) fprintf(out, "  %-28s %-20.10g %-20.10g %-12.3g %s\n", "cost", e, r->best.cost, tol, ok ? "ok" : "FAIL");
    all &= ok;
    json_t *fe = json_object_get(root, "feasible");
    if (json_is_boolean(fe)) { /* reports before feasibility have none */
        int want = json_is_true(fe), got = r->found && r->best.feasible;
        if (out) fprintf(out, "  %-28s %-20s %-20s %-12s %s\n", "feasible", want ? "yes" : "no", got ? "yes" : "no", "", want == got ? "ok" : "FAIL");
        all &= want == got;
    }
    if (out) fprintf(out, "%s: %s\n", report_json, all ? "pass" : "FAIL");
    *pass = all;
    eeh_calibration_result_destroy(r);
    free(r);
    eeh_calibration_destroy(c);
    return EEH_OK;
}

/* ---- `eeh check` of a calibration report ---- */

/* The problem reference of a calibration report (problem.path, hash,
 * from_report, absolute, set: core/reread.c's reader, as every kind's
 * check); the rest is calibrate.c's to check. */
static eeh_status calibration_ref(const char *name, json_t *root, study_report_ref *ref, eeh_error *err)
{
    json_t *pb = json_object_get(root, "problem");
    const char *path = json_string_value(json_object_get(pb, "path"));
    if (!path || !path[0] || !json_string_value(json_object_get(pb, "hash")))
        return eeh_fail(err, EEH_E_INPUT, "%s: not an `eeh calibrate` report (needs problem.path, problem.hash, parameters)",
                        name);
    return study_report_read_problem(name, root, ref, err);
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
    if (!s) s = study_report_problem(report_json, ref, "calibrate", path, sizeof path, err);
    free(ref);
    if (!s) s = study_calibration_check(root, report_json, path, out, pass, err);
    return s;
}

/* ---- the kind (study/core/kind.h) ---- */

static eeh_status kind_parse(study_problem *pb, const char *path, const char *const *sets, size_t n_sets, int jobs,
                             eeh_error *err)
{
    eeh_calibration *c = NULL;
    eeh_status s = eeh_calibration_create(&c, path, err);
    for (size_t k = 0; s == EEH_OK && k < n_sets; k++) s = eeh_calibration_set(c, sets[k], err);
    if (s == EEH_OK && n_sets) s = eeh_calibration_check_base(c, err);
    if (s) {
        eeh_calibration_destroy(c);
        return s;
    }
    eeh_calibration_set_threads(c, jobs);
    pb->own = c, pb->st = eeh_calibration_study(c);
    return EEH_OK;
}

static void kind_release(study_problem *pb) { eeh_calibration_destroy(pb->own); }

static const char *unit_of(const char *key)
{
    const char *u = eeh_param_unit(key);
    return strcmp(u, "1") ? u : "";
}

/* the fit, its target table and its choices (`eeh calibrate`) */
static void say(const eeh_calibration *c, const eeh_calibration_result *r, const eeh_study_options *o, FILE *out)
{
    const eeh_study *st = &c->st;
    if (o->quiet) {
        /* --quiet: nothing on success, as the other studies (no design at all
         * is an error, reported above; only a stop before the first can
         * leave nothing) */
    } else if (r->found) {
        fprintf(out, "calibrated%s%s:", r->confirmed ? " (two-way confirmed)" : "",
                r->best.feasible ? "" : " (infeasible: contact lost or a constraint broken)");
        for (size_t i = 0; i < st->n_var; i++)
            fprintf(out, "%s %s = %.8g%s%s", i ? "," : "", st->var[i].key, r->best.x[i],
                    unit_of(st->var[i].key)[0] ? " " : "", unit_of(st->var[i].key));
        fprintf(out, "; cost = %.6g\n", r->best.cost);
        fprintf(out, "  %-24s %-14s %-14s %-10s %s\n", "target", "value", "fitted", "error", "residual");
        for (size_t k = 0; k < eeh_calibration_n_targets(c); k++) {
            /* a weight-0 target is reported, not fitted: its miss is in the
             * error column, its residual (0, it adds nothing) is not shown */
            double v = eeh_calibration_target_value(c, k), miss = 100 * (r->best.fitted[k] / v - 1);
            char res[32], er[32];
            if (eeh_calibration_target_weight(c, k) > 0) snprintf(res, sizeof res, "%+.4f", r->best.residual[k]);
            else snprintf(res, sizeof res, "report only");
            snprintf(er, sizeof er, "%+.1f %%", miss);
            fprintf(out, "  %-24s %-14.6g %-14.6g %-10s %s\n", eeh_calibration_target_name(c, k), v, r->best.fitted[k],
                    er, res);
        }
        if (r->n_choices) { /* discrete variables: one fit per choice, the best is the fit */
            fprintf(out, "  %-40s %-14s %-9s %s\n", "choice", "cost", "feasible", "designs");
            for (size_t q = 0; q < r->n_choices; q++) {
                const eeh_calibration_choice *h = &r->choices[q];
                char cost[32];
                if (h->found) snprintf(cost, sizeof cost, "%.6g", h->cost);
                else snprintf(cost, sizeof cost, "none");
                fprintf(out, "  %-40s %-14s %-9s %ld%s\n", h->folder, cost, h->feasible ? "yes" : "no", h->designs,
                        (long)q == r->choice ? "  <- the fit" : "");
            }
        }
    } else {
        fprintf(out, "no design evaluated (stopped before the first)\n");
    }
    if (!o->quiet)
        fprintf(out,
                "%ld designs evaluated (%ld from the journal, %ld cache hits, %ld failed, %ld infeasible), %ld model "
                "runs, %.2f s; report in %s/\n",
                r->counts.simulated, r->counts.resumed, r->counts.cache_hits, r->counts.failed, r->infeasible, r->runs,
                r->wall_time, o->out_dir ? o->out_dir : "");
}

static eeh_status kind_run(const study_problem *pb, const eeh_study_options *o, FILE *out, study_outcome *oc,
                           eeh_error *err)
{
    const eeh_calibration *c = pb->own;
    eeh_calibration_result *r = calloc(1, sizeof *r);
    eeh_status s = r ? eeh_study_calibrate(c, o, r, err) : eeh_fail(err, EEH_E_NOMEM, "out of memory");
    if (s == EEH_OK) {
        /* a calibration writes its report whenever it returns EEH_OK */
        oc->found = r->found, oc->interrupted = r->interrupted, oc->wrote = 1;
        if (out) say(c, r, o, out);
        eeh_calibration_result_destroy(r);
    }
    free(r);
    return s;
}

const eeh_study_kind study_kind_calibrate = {
    .name = "calibrate", .report = "calibration.json", .sections = "[variable] [target NAME]", .builtin = 0,
    .locate = 0, .parse = kind_parse, .release = kind_release, .jobs = &study_cal_job_ops, .run = kind_run,
    .check = study_check_calibrate};
