/* report.c: study reports in the output folder (out/<problem>/ or --out) (JSON, Markdown, CSV and
 * plots), through the shared writers of eeh/io.h and eeh/report.h.
 *
 * All files of one report (report.json, report.md, history.csv and the
 * plots; scan.*; pareto.*) are ONE commit group: they appear together,
 * complete, or not at all. Plots are optional, as before: one that cannot
 * be drawn (gnuplot missing or failing) is rolled back out of the group and
 * the Markdown says why. The journal is not part of the group: engine.c
 * appends it live, so that an interrupted study can be resumed. */
#define _XOPEN_SOURCE 700 /* realpath */
#include <jansson.h>
#include <math.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>

#include "eeh/io.h"
#include "eeh/report.h"
#include "report/json.h"
#include "study/core/internal.h"
#include "study/core/report.h"
#include "study/core/scenario.h"

/* ---- the report's commit group ---- */


const char *study_rep_plot_ext(const eeh_study_options *o)
{
    return o && o->plot_format && o->plot_format[0] ? o->plot_format : "png";
}

/* "STEM.EXT" of a plot of this report. */
void study_rep_plot_name(const study_rep *r, char *name, size_t n, const char *stem)
{
    snprintf(name, n, "%s.%s", stem, r->ext);
}

static eeh_status rep_path(const study_rep *r, const char *name, char *path, size_t n, eeh_error *err)
{
    if ((size_t)snprintf(path, n, "%s/%s", r->dir, name) >= n)
        return eeh_fail(err, EEH_E_IO, "%.60s...: path too long", r->dir);
    return EEH_OK;
}

/* Add DIR/NAME to the group, open for writing in *fp (owned by the group). */
eeh_status study_rep_open(study_rep *r, const char *name, FILE **fp)
{
    char path[EEH_IO_PATH_MAX];
    eeh_status s = rep_path(r, name, path, sizeof path, r->err);
    return s ? s : eeh_commit_open(&r->g, path, fp, r->err);
}

/* DIR/NAME as JSON; takes the reference to root. */
eeh_status study_rep_json(study_rep *r, const char *name, json_t *root)
{
    FILE *fp;
    if (root) study_problem_where(json_object_get(root, "problem"), r->dir);
    eeh_status s = root ? study_rep_open(r, name, &fp) : eeh_fail(r->err, EEH_E_NOMEM, "out of memory");
    if (!s && (s = eeh_json_write(fp, root, r->err))) eeh_commit_blame(&r->g, fp, r->err);
    json_decref(root);
    return s;
}

/* Commit the group if s is EEH_OK, else abort it; returns the outcome. */
eeh_status study_rep_end(study_rep *r, eeh_status s)
{
    if (s) {
        eeh_commit_abort(&r->g);
        return s;
    }
    return eeh_commit_finish(&r->g, r->err);
}

/* After an optional plot: link it from the Markdown, or drop its files from
 * the group again and say in the Markdown why it is missing. */
static void plot_done(study_rep *r, FILE *md, eeh_commit_mark m, const char *name, const char *title, eeh_status s,
                      const eeh_error *pe)
{
    if (s == EEH_OK) {
        fprintf(md, "![%s](%s)\n\n", title, name);
        return;
    }
    eeh_commit_rollback(&r->g, m);
    fprintf(md, "(%s: %s)\n\n", name, pe->msg); /* the missing file, by name */
}

void study_rep_lines(study_rep *r, FILE *md, const char *name, const char *title, const eeh_plot_style *style,
                      const eeh_plot_series *series, size_t n_series)
{
    char path[EEH_IO_PATH_MAX];
    eeh_error pe = {0};
    eeh_commit_mark m = eeh_commit_save(&r->g);
    eeh_status s = rep_path(r, name, path, sizeof path, &pe);
    eeh_plot_style sty = *style;
    sty.paper = r->paper;
    if (!s) s = eeh_plot_lines(&r->g, path, &sty, series, n_series, &pe);
    plot_done(r, md, m, name, title, s, &pe);
}

void study_rep_surface(study_rep *r, FILE *md, const char *name, const char *title, const eeh_plot_style *style,
                        const double *x, size_t nx, const double *y, size_t ny, const double *z)
{
    char path[EEH_IO_PATH_MAX];
    eeh_error pe = {0};
    eeh_commit_mark m = eeh_commit_save(&r->g);
    eeh_status s = rep_path(r, name, path, sizeof path, &pe);
    eeh_plot_style sty = *style;
    sty.paper = r->paper;
    if (!s) s = eeh_plot_surface(&r->g, path, &sty, x, nx, y, ny, z, &pe);
    plot_done(r, md, m, name, title, s, &pe);
}

static const char *unit_of(const char *key) { return eeh_param_unit(key); }

static const char *fig_unit(const char *fig)
{
    size_t n;
    const eeh_summary_info *t = eeh_summary_table(&n);
    for (size_t i = 0; i < n; i++)
        if (!strcmp(t[i].name, fig)) return t[i].unit;
    return "";
}

static json_t *bounds_json(const eeh_study *st, const eeh_study_point *p)
{
    json_t *a = json_array();
    for (size_t i = 0; p->ok > 0 && i < st->n_var; i++) {
        int side = eeh_study_at_bound(st, i, p->x[i]);
        if (!side) continue;
        char text[256];
        eeh_study_bound_text(st, i, p->x[i], side, text, sizeof text);
        json_t *j = json_object();
        json_object_set_new(j, "key", json_string(st->var[i].key));
        json_object_set_new(j, "bound", json_string(side < 0 ? "lower" : "upper"));
        json_object_set_new(j, "value", json_real(p->x[i]));
        json_object_set_new(j, "message", json_string(text));
        json_array_append_new(a, j);
    }
    return a;
}

/* ---- why the study stopped ---- */

static long nfev(const eeh_study_result *r) { return r->counts.simulated + r->counts.resumed; }

/* Designs of a scan that were evaluated (a stop leaves the rest with seq 0). */
long study_rep_scan_done(const eeh_study_result *r)
{
    long d = 0;
    for (size_t j = 0; j < r->n_points; j++) d += r->points[j].seq > 0;
    return d;
}

static int study_success(const eeh_study_result *r)
{
    return r->found && r->best.feasible && !r->interrupted && r->status_code > 0;
}

static void status_message(const eeh_study *st, const eeh_study_result *r, const study_rep_kind *k, char *buf, size_t n)
{
    size_t o = 0;
#define PUT(...) (o += (size_t)snprintf(buf + (o < n ? o : n), o < n ? n - o : 0, __VA_ARGS__))
    buf[0] = '\0';
    int code = r->status_code;
    if (k->design_list) {
        if (r->interrupted)
            PUT("interrupted: %ld of %ld designs evaluated; the best is of those; continue with --resume",
                study_rep_scan_done(r), r->planned);
        else PUT("%ld of %ld designs evaluated", study_rep_scan_done(r), r->planned);
    } else if (k->front) {
        if (r->interrupted) PUT("interrupted after %ld evaluations: front so far; continue with --resume", nfev(r));
        else PUT("front of %zu points after %ld evaluations", r->n_points, nfev(r));
    } else if (r->interrupted || code == -5) {
        PUT("interrupted after %ld evaluations: best so far; continue with --resume", nfev(r));
    } else {
        const char *stage = r->confirmed ? "the two-way confirmation polish" : st->local >= 0 ? "the polish" : "the search";
        switch (code) {
        case 4: PUT("converged: %s changed every variable by less than xtol_rel = %g", stage, st->xtol_rel); break;
        case 3: PUT("converged: %s changed the objective by less than ftol_rel = %g", stage, st->ftol_rel); break;
        case 5:
            PUT("%s used its evaluation budget (%s = %d) before the tolerances held: raise it for a tighter optimum",
                stage, r->confirmed ? "confirm_maxeval" : st->local >= 0 ? "local_maxeval" : "maxeval",
                r->confirmed ? st->confirm_maxeval : st->local >= 0 ? st->local_maxeval : st->maxeval);
            break;
        case 6: PUT("%s stopped at maxtime = %g s", stage, st->maxtime); break;
        case 1: case 2: PUT("%s finished (NLopt %s)", stage, eeh_study_status_name(code)); break;
        default: PUT("%s failed: NLopt %s", stage, eeh_study_status_name(code)); break;
        }
        PUT(" (%ld evaluations)", nfev(r));
    }
    if (!r->found) PUT("; no evaluation succeeded");
    else if (!r->best.feasible) PUT("; the best point violates a constraint");
    for (size_t i = 0; r->found && !k->front && i < st->n_var; i++) {
        int side = eeh_study_at_bound(st, i, r->best.x[i]);
        if (!side) continue;
        char t[256];
        eeh_study_bound_text(st, i, r->best.x[i], side, t, sizeof t);
        PUT("; %s", t);
    }
#undef PUT
}

/* "status": {success, code, name, nfev, message} (like scipy's
 * OptimizeResult: success/status/nfev/message; code and name are
 * study/core/search.h's search_code, NLopt's numbers and names). */
static json_t *status_json(const eeh_study *st, const eeh_study_result *r, const study_rep_kind *k)
{
    char msg[1024];
    status_message(st, r, k, msg, sizeof msg);
    json_t *o = json_object();
    json_object_set_new(o, "success", json_boolean(study_success(r)));
    json_object_set_new(o, "code", json_integer(r->status_code));
    json_object_set_new(o, "name", json_string(eeh_study_status_name(r->status_code)));
    json_object_set_new(o, "nfev", json_integer(nfev(r)));
    if (k->design_list) {
        json_object_set_new(o, "done", json_integer(study_rep_scan_done(r)));
        json_object_set_new(o, "planned", json_integer(r->planned));
    }
    json_object_set_new(o, "message", json_string(msg));
    return o;
}

/* {name: value} and {name: unit} of every summary figure of a point. */
static void summary_json(json_t *o, const eeh_summary *s)
{
    size_t nf;
    const eeh_summary_info *t = eeh_summary_table(&nf);
    json_t *v = json_object(), *u = json_object();
    for (size_t i = 0; i < nf; i++) {
        json_object_set_new(v, t[i].name, eeh_json_number(*(const double *)((const char *)s + t[i].offset)));
        json_object_set_new(u, t[i].name, json_string(t[i].unit));
    }
    json_object_set_new(o, "summary", v);
    json_object_set_new(o, "units", u);
}

/* root with its problem's --set list (study_json_sets) */
json_t *study_rep_with_sets(json_t *root, const eeh_study_options *o)
{
    if (root) study_json_sets(json_object_get(root, "problem"), o);
    return root;
}

json_t *study_rep_common(const eeh_study *st, const eeh_study_result *r, const study_rep_kind *k)
{
    json_t *o = json_object();
    char hash[40];
    snprintf(hash, sizeof hash, "fnv1a64:%016llx", (unsigned long long)st->problem_hash);
    json_object_set_new(o, "tool", json_string("eeh"));
    json_object_set_new(o, "version", json_string(eeh_version()));
    json_object_set_new(o, "command", json_string(k->command));
    json_t *pb = json_object();
    json_object_set_new(pb, "path", json_string(st->path));
    json_object_set_new(pb, "name", json_string(st->name));
    json_object_set_new(pb, "hash", json_string(hash));
    json_object_set_new(o, "problem", pb);
    if (!k->design_list) { /* a list of designs (a scan) uses no optimiser: it names none */
        json_object_set_new(o, "algorithm", json_string(study_alg_name(st->algorithm)));
        json_object_set_new(o, "local", json_string(study_alg_name(st->local)));
        json_object_set_new(o, "starts", json_integer(st->starts));
    }
    if (!k->design_list || st->scan_method == EEH_SCAN_LHS)
        json_object_set_new(o, "seed", json_integer((json_int_t)st->seed));
    json_object_set_new(o, "threads", json_integer(st->threads));
    json_object_set_new(o, "backend", study_backend_json(&r->counts, r->wall_time));
    json_t *vars = json_array();
    for (size_t i = 0; i < st->n_var; i++) {
        const eeh_study_var *v = &st->var[i];
        json_t *j = json_object();
        json_object_set_new(j, "key", json_string(v->key));
        json_object_set_new(j, "unit", json_string(unit_of(v->key)));
        json_object_set_new(j, "lower", json_real(v->lower));
        json_object_set_new(j, "upper", json_real(v->upper));
        json_object_set_new(j, "scale", json_string(v->log_scale ? "log" : "linear"));
        json_object_set_new(j, "step", json_real(v->step));
        json_array_append_new(vars, j);
    }
    json_object_set_new(o, "variables", vars);
    json_t *ev = json_object();
    json_object_set_new(ev, "simulated", json_integer(r->counts.simulated));
    json_object_set_new(ev, "resumed", json_integer(r->counts.resumed));
    json_object_set_new(ev, "cache_hits", json_integer(r->counts.cache_hits));
    json_object_set_new(ev, "failed", json_integer(r->counts.failed));
    json_object_set_new(ev, "distinct", json_integer((json_int_t)r->n_all));
    json_object_set_new(ev, "companion_runs", json_integer(r->counts.companion_runs));
    json_object_set_new(ev, "job_time", json_real(r->counts.job_time));
    json_object_set_new(o, "evaluations", ev);
    json_object_set_new(o, "interrupted", json_boolean(r->interrupted));
    json_object_set_new(o, "status", status_json(st, r, k));
    json_object_set_new(o, "wall_time", json_real(r->wall_time));
    return o;
}

/* A design; full = 1 adds every summary figure ("summary", "units") and
 * the variables on a bound ("on_bound"). */
json_t *study_rep_point_json(const eeh_study *st, const eeh_study_point *p, int full)
{
    json_t *o = json_object();
    json_t *x = json_object();
    for (size_t i = 0; i < st->n_var; i++) json_object_set_new(x, st->var[i].key, json_real(p->x[i]));
    json_object_set_new(o, "x", x);
    json_t *f = json_object();
    json_object_set_new(f, "figure", json_string(st->objective));
    json_object_set_new(f, "sense", json_string(st->maximize ? "maximize" : "minimize"));
    json_object_set_new(f, "unit", json_string(fig_unit(st->objective)));
    json_object_set_new(f, "value", eeh_json_number(p->f));
    json_object_set_new(o, "objective", f);
    json_object_set_new(o, "feasible", json_boolean(p->feasible));
    json_t *cs = json_array();
    for (size_t k = 0; k < st->n_con; k++) {
        const eeh_study_con *c = &st->con[k];
        json_t *j = json_object();
        json_object_set_new(j, "figure", json_string(c->figure));
        json_object_set_new(j, "min", c->has_min ? json_real(c->min) : json_null());
        json_object_set_new(j, "max", c->has_max ? json_real(c->max) : json_null());
        json_object_set_new(j, "value", eeh_json_number(p->g[k]));
        int ok = p->ok && isfinite(p->g[k]) && (!c->has_min || p->g[k] >= c->min) && (!c->has_max || p->g[k] <= c->max);
        json_object_set_new(j, "satisfied", json_boolean(ok));
        json_array_append_new(cs, j);
    }
    json_object_set_new(o, "constraints", cs);
    json_object_set_new(o, "evaluation", json_integer(p->seq));
    if (full) {
        json_object_set_new(o, "on_bound", bounds_json(st, p));
        summary_json(o, &p->summary);
    }
    return o;
}

/* 1 if evaluation p belongs to the search, 0 if it is one of the report's
 * slices (evaluated after the search). */
int study_rep_in_search(const eeh_study_result *r, const eeh_study_point *p)
{
    return r->search_evals <= 0 || p->seq <= r->search_evals;
}

/* history.csv, and the convergence data of the search (evaluation,
 * objective, best feasible objective so far) from the first feasible point
 * on: *n_conv rows of conv (3 per row, caller frees; NULL if out of memory).
 * The slices' evaluations are in history.csv (phase "slice", best_so_far
 * not advanced) but not in the convergence data. */
void study_rep_history(FILE *csv, const eeh_study *st, const eeh_study_result *r, double **conv, size_t *n_conv)
{
    fprintf(csv, "eval,status");
    for (size_t i = 0; i < st->n_var; i++) fprintf(csv, ",%s", st->var[i].key);
    fprintf(csv, ",%s,best_so_far", st->objective);
    for (size_t k = 0; k < st->n_con; k++) fprintf(csv, ",%s", st->con[k].figure);
    fprintf(csv, ",reason,phase\n");
    double *c = malloc((r->n_all ? r->n_all : 1) * 3 * sizeof *c);
    size_t n = 0;
    double best = NAN;
    for (size_t j = 0; j < r->n_all; j++) {
        const eeh_study_point *p = &r->all[j];
        int search = study_rep_in_search(r, p);
        if (search && p->feasible && (isnan(best) || study_F(st, p->f) < study_F(st, best))) best = p->f;
        fprintf(csv, "%ld,%s", p->seq, p->ok ? (p->feasible ? "ok" : "infeasible") : "failed");
        for (size_t i = 0; i < st->n_var; i++) fprintf(csv, ",%.17g", p->x[i]);
        fprintf(csv, ",%.17g,%.17g", p->f, best);
        for (size_t k = 0; k < st->n_con; k++) fprintf(csv, ",%.17g", p->g[k]);
        char reason[sizeof p->reason];
        snprintf(reason, sizeof reason, "%s", p->ok ? "" : p->reason);
        for (char *ch = reason; *ch; ch++)
            if (*ch == ',' || *ch == '"' || *ch == '\n') *ch = ' ';
        fprintf(csv, ",%s,%s\n", reason, search ? "search" : "slice");
        if (c && search && isfinite(best)) {
            c[3 * n] = (double)p->seq, c[3 * n + 1] = p->ok ? p->f : NAN, c[3 * n + 2] = best;
            n++;
        }
    }
    *conv = c;
    *n_conv = n;
}

void study_rep_md_header(FILE *md, const eeh_study *st, const eeh_study_result *r, const char *what,
                      const study_rep_kind *k)
{
    fprintf(md, "# %s: %s\n\n", what, st->name);
    study_md t = {.ncols = 2};
    char problem[EEH_PATH_LEN + 64];
    snprintf(problem, sizeof problem, "`%s` (fnv1a64 %016llx)", st->path[0] ? st->path : "built-in default",
             (unsigned long long)st->problem_hash);
    study_md_str(&t, "item"), study_md_str(&t, "value");
    study_md_str(&t, "problem"), study_md_str(&t, problem);
    study_md_str(&t, "tool"), study_md_cell(&t, "eeh %s", eeh_version());
    if (!k->design_list) {
        study_md_str(&t, "algorithm");
        study_md_cell(&t, "%s + %s, %d start(s), seed %llu", study_alg_name(st->algorithm), study_alg_name(st->local),
                st->starts, (unsigned long long)st->seed);
    } else {
        study_md_str(&t, "design");
        if (st->scan_method == EEH_SCAN_GRID) study_md_cell(&t, "full grid, %d points per variable", st->scan_points);
        else study_md_cell(&t, "Latin hypercube, %d samples, seed %llu", st->scan_samples, (unsigned long long)st->seed);
    }
    study_md_str(&t, "evaluations");
    study_md_cell(&t, "%ld simulated, %ld from the journal, %ld cache hits, %ld failed", r->counts.simulated,
            r->counts.resumed, r->counts.cache_hits, r->counts.failed);
    study_md_str(&t, "wall time"), study_md_cell(&t, "%.3f s", r->wall_time);
    char where[128];
    study_backend_text(&r->counts, r->wall_time, where, sizeof where);
    study_md_str(&t, "evaluated on"), study_md_str(&t, where);
    study_md_put(md, &t);
    char msg[1024];
    status_message(st, r, k, msg, sizeof msg);
    fprintf(md, "\n**Status: %s**%s (%s, code %d): %s.\n\n", study_success(r) ? "success" : "no success",
            r->interrupted ? ", **interrupted**" : "", eeh_study_status_name(r->status_code), r->status_code, msg);
}

/* Every summary figure of a point that applies (NAN = not applicable is left out). */
void study_rep_md_figures(FILE *md, const eeh_study_point *p)
{
    size_t nf;
    const eeh_summary_info *t = eeh_summary_table(&nf);
    study_md f = {.ncols = 4};
    study_md_str(&f, "figure"), study_md_str(&f, "value"), study_md_str(&f, "unit"), study_md_str(&f, "meaning");
    size_t rows = 0;
    for (size_t i = 0; i < nf && f.n + 4 <= STUDY_MD_CELLS; i++) {
        double v = *(const double *)((const char *)&p->summary + t[i].offset);
        if (!isfinite(v)) continue;
        study_md_str(&f, t[i].name);
        study_md_cell(&f, "%.8g", v);
        study_md_str(&f, strcmp(t[i].unit, "1") ? t[i].unit : NULL);
        study_md_str(&f, t[i].doc);
        rows++;
    }
    if (!rows) return;
    study_md_put(md, &f);
    fprintf(md, "\n");
}

void study_rep_md_point(FILE *md, const eeh_study *st, const eeh_study_point *p)
{
    for (size_t i = 0; p->ok > 0 && i < st->n_var; i++) {
        int side = eeh_study_at_bound(st, i, p->x[i]);
        char text[256];
        if (!side) continue;
        eeh_study_bound_text(st, i, p->x[i], side, text, sizeof text);
        fprintf(md, "**%s**\n\n", text);
    }
    study_md t = {.ncols = 5};
    study_md_str(&t, "variable"), study_md_str(&t, "value"), study_md_str(&t, "unit"), study_md_str(&t, "bounds"), study_md_str(&t, "on a bound");
    for (size_t i = 0; i < st->n_var; i++) {
        int side = p->ok > 0 ? eeh_study_at_bound(st, i, p->x[i]) : 0;
        study_md_str(&t, st->var[i].key);
        study_md_cell(&t, "%.10g", p->x[i]);
        study_md_str(&t, unit_of(st->var[i].key));
        study_md_cell(&t, "[%g, %g]%s", st->var[i].lower, st->var[i].upper, st->var[i].log_scale ? " log" : "");
        study_md_str(&t, side < 0 ? "**lower**" : side > 0 ? "**upper**" : "no");
    }
    study_md_put(md, &t);
    fprintf(md, "\n");
    study_md f = {.ncols = 5};
    study_md_str(&f, "figure"), study_md_str(&f, "value"), study_md_str(&f, "unit"), study_md_str(&f, "limit"), study_md_str(&f, "holds");
    study_md_cell(&f, "%s (%s)", st->objective, st->maximize ? "maximised" : "minimised");
    study_md_cell(&f, "%.10g", p->f);
    study_md_str(&f, fig_unit(st->objective));
    study_md_str(&f, NULL), study_md_str(&f, NULL);
    for (size_t k = 0; k < st->n_con; k++) {
        const eeh_study_con *c = &st->con[k];
        study_md_str(&f, c->figure);
        study_md_cell(&f, "%.10g", p->g[k]);
        study_md_str(&f, fig_unit(c->figure));
        if (c->has_min && c->has_max) study_md_cell(&f, "[%g, %g]", c->min, c->max);
        else if (c->has_min) study_md_cell(&f, ">= %g", c->min);
        else study_md_cell(&f, "<= %g", c->max);
        int ok = p->ok && isfinite(p->g[k]) && (!c->has_min || p->g[k] >= c->min) && (!c->has_max || p->g[k] <= c->max);
        study_md_str(&f, ok ? "yes" : "**no**");
    }
    study_md_put(md, &f);
    fprintf(md, "\n");
}


/* ---- scenarios (designing for service) ---- */

static json_t *summary_obj(const eeh_summary *s)
{
    size_t n;
    const eeh_summary_info *t = eeh_summary_table(&n);
    json_t *o = json_object();
    for (size_t i = 0; i < n; i++)
        json_object_set_new(o, t[i].name, eeh_json_number(*(const double *)((const char *)s + t[i].offset)));
    return o;
}


static double fig_of(const eeh_summary *s, const char *name)
{
    double v = NAN;
    eeh_summary_get(s, name, &v, NULL);
    return v;
}

/* "scenarios": the aggregate, every scenario with its overrides, weight and
 * every figure at the optimum (and at the nominal optimum), and the
 * robust-against-nominal comparison. */
json_t *study_rep_scen_json(const eeh_study *st, const eeh_study_result *r)
{
    json_t *o = json_object();
    char agg[48];
    study_aggregate_text(st->aggregate, st->aggregate_p, agg, sizeof agg);
    json_object_set_new(o, "aggregate", json_string(agg));
    json_object_set_new(o, "count", json_integer((json_int_t)st->n_scen));
    json_t *vk = json_array();
    for (size_t k = 0; k < st->n_vary; k++) json_array_append_new(vk, json_string(st->vary_key[k]));
    json_object_set_new(o, "vary", vk);
    json_object_set_new(o, "trains_per_day", eeh_json_number(st->trains_per_day));
    json_t *cons = json_array();
    for (size_t k = 0; k < st->n_con; k++) {
        json_t *c = json_object();
        study_aggregate_text(st->con[k].aggregate, st->con[k].aggregate_p, agg, sizeof agg);
        json_object_set_new(c, "figure", json_string(st->con[k].figure));
        json_object_set_new(c, "aggregate", json_string(agg));
        json_array_append_new(cons, c);
    }
    json_object_set_new(o, "constraint_aggregates", cons);
    double wn[EEH_STUDY_MAX_SCENARIOS];
    study_scen_weights(st, wn);
    json_t *list = json_array();
    for (size_t j = 0; j < st->n_scen; j++) {
        const eeh_study_scenario *sc = &st->scen[j];
        json_t *e = json_object();
        json_object_set_new(e, "name", json_string(sc->name));
        json_object_set_new(e, "set", json_string(sc->set));
        json_object_set_new(e, "weight", json_real(sc->weight));
        json_object_set_new(e, "weight_normalised", json_real(wn[j]));
        json_object_set_new(e, "trains_per_day", eeh_json_number(sc->trains_per_day));
        json_object_set_new(e, "objective", r->scen_best ? eeh_json_number(fig_of(&r->scen_best[j], st->objective))
                                                         : json_null());
        json_object_set_new(e, "figures", r->scen_best ? summary_obj(&r->scen_best[j]) : json_null());
        if (r->has_nominal && r->scen_nominal) {
            json_object_set_new(e, "nominal_objective", eeh_json_number(fig_of(&r->scen_nominal[j], st->objective)));
            json_object_set_new(e, "nominal_figures", summary_obj(&r->scen_nominal[j]));
        }
        json_array_append_new(list, e);
    }
    json_object_set_new(o, "list", list);
    if (r->has_nominal) {
        json_t *n = json_object();
        json_t *x = json_object();
        for (size_t i = 0; i < st->n_var; i++) json_object_set_new(x, st->var[i].key, json_real(r->nominal.x[i]));
        json_object_set_new(n, "x", x);
        json_object_set_new(n, "objective_at_design_point", eeh_json_number(r->nominal.f));
        json_object_set_new(n, "objective_aggregate", eeh_json_number(r->nominal_agg.ok > 0 ? r->nominal_agg.f : NAN));
        json_object_set_new(n, "feasible_over_scenarios", json_boolean(r->nominal_agg.feasible));
        json_object_set_new(o, "nominal", n);
        json_t *b = json_object();
        json_object_set_new(b, "objective_aggregate", eeh_json_number(r->best.f));
        json_object_set_new(b, "objective_at_design_point",
                            eeh_json_number(r->best_at_base.ok > 0 ? r->best_at_base.f : NAN));
        json_object_set_new(o, "robust", b);
    }
    return o;
}

/* Relative advantage of a over b in the objective's sense (a better: > 0). */
static double gain(const eeh_study *st, double a, double b)
{
    return (st->maximize ? a - b : b - a) / fabs(b);
}

/* A table of any size through eeh_md_table (study_md holds STUDY_MD_CELLS cells, of at most 199 characters). */
static void md_big(FILE *md, size_t ncols, const char *const *hdr, size_t nrows, char (*cells)[96])
{
    const char **c = malloc((nrows * ncols + 1) * sizeof *c);
    if (!c) return;
    for (size_t i = 0; i < nrows * ncols; i++) c[i] = cells[i];
    eeh_error e = {0};
    eeh_md_table(md, ncols, hdr, nrows, c, &e);
    free(c);
}

/* The figure against the first vary key (or the scenario number): each
 * scenario's value for the robust and the nominal design, and their
 * weighted means over the other keys at each value of the first. */
static void scen_plot(study_rep *rp, FILE *md, const eeh_study *st, const eeh_study_result *r)
{
    size_t n = st->n_scen;
    if (!r->scen_best || n < 2) return;
    int by_key = st->n_vary > 0;
    for (size_t j = 0; j < n && by_key; j++)
        if (!isfinite(st->scen[j].vary_value[0])) by_key = 0;
    double *a = calloc(8 * n, sizeof *a);
    if (!a) return;
    double wn[EEH_STUDY_MAX_SCENARIOS];
    study_scen_weights(st, wn);
    double *xr = a, *yr = a + n, *yn = a + 2 * n, *ux = a + 3 * n, *mr = a + 4 * n, *mn = a + 5 * n, *wu = a + 6 * n;
    size_t nu = 0;
    for (size_t j = 0; j < n; j++) {
        xr[j] = by_key ? st->scen[j].vary_value[0] : (double)(j + 1);
        yr[j] = fig_of(&r->scen_best[j], st->objective);
        yn[j] = r->scen_nominal ? fig_of(&r->scen_nominal[j], st->objective) : NAN;
        if (!by_key) continue;
        size_t u;
        for (u = 0; u < nu; u++)
            if (ux[u] == xr[j]) break;
        if (u == nu) ux[nu] = xr[j], mr[nu] = mn[nu] = wu[nu] = 0, nu++;
        mr[u] += wn[j] * yr[j];
        mn[u] += wn[j] * yn[j];
        wu[u] += wn[j];
    }
    for (size_t u = 0; u < nu; u++) mr[u] /= wu[u], mn[u] /= wu[u];
    eeh_plot_series sr[4];
    eeh_plot_draw draw[4];
    size_t ns = 0;
    int multi = by_key && nu < n; /* several scenarios per value of the first key */
    draw[ns] = multi ? EEH_DRAW_POINTS : EEH_DRAW_LINESPOINTS, sr[ns++] = (eeh_plot_series){"robust optimum", xr, yr, n, 1};
    if (r->scen_nominal)
        draw[ns] = multi ? EEH_DRAW_POINTS : EEH_DRAW_LINESPOINTS,
        sr[ns++] = (eeh_plot_series){"nominal optimum", xr, yn, n, 1};
    if (multi) {
        draw[ns] = EEH_DRAW_LINESPOINTS, sr[ns++] = (eeh_plot_series){"robust, weighted mean", ux, mr, nu, 1};
        if (r->scen_nominal)
            draw[ns] = EEH_DRAW_LINESPOINTS, sr[ns++] = (eeh_plot_series){"nominal, weighted mean", ux, mn, nu, 1};
    }
    char xl[160], yl[160], title[256], name[64];
    if (by_key) eeh_label_key(st->vary_key[0], xl, sizeof xl);
    else snprintf(xl, sizeof xl, "scenario");
    eeh_label_figure(st->objective, yl, sizeof yl);
    snprintf(title, sizeof title, "%s per scenario: robust and nominal designs", st->objective);
    eeh_plot_style sty = {.title = title, .xlabel = xl, .ylabel = yl, .draw = draw};
    study_rep_plot_name(rp, name, sizeof name, "scenarios");
    study_rep_lines(rp, md, name, "scenarios", &sty, sr, ns);
    free(a);
}

/* The headline of a study with scenarios. */
void study_rep_scen_md(study_rep *rp, FILE *md, const eeh_study *st, const eeh_study_result *r)
{
    char agg[48];
    study_aggregate_text(st->aggregate, st->aggregate_p, agg, sizeof agg);
    const char *fu = fig_unit(st->objective);
    fprintf(md, "## Designing for service: %zu scenarios\n\n", st->n_scen);
    fprintf(md, "The objective is the **%s** of `%s` over the scenarios", agg, st->objective);
    if (st->n_vary) {
        fprintf(md, " (the grid of");
        for (size_t k = 0; k < st->n_vary; k++) fprintf(md, "%s `%s`", k ? " x" : "", st->vary_key[k]);
        fprintf(md, ")");
    }
    fprintf(md, "; constraints:");
    for (size_t k = 0; k < st->n_con; k++) {
        study_aggregate_text(st->con[k].aggregate, st->con[k].aggregate_p, agg, sizeof agg);
        fprintf(md, "%s %s of `%s`", k ? "," : "", agg, st->con[k].figure);
    }
    fprintf(md, "%s.\n\n", st->n_con ? "" : " none");
    if (r->has_nominal) {
        study_md t = {.ncols = 3 + st->n_var};
        study_md_str(&t, "design");
        for (size_t i = 0; i < st->n_var; i++) study_md_str(&t, st->var[i].key);
        study_md_cell(&t, "over the scenarios [%s]", fu);
        study_md_cell(&t, "at the design point (base problem) [%s]", fu);
        study_md_str(&t, "robust optimum");
        for (size_t i = 0; i < st->n_var; i++) study_md_cell(&t, "%.8g", r->best.x[i]);
        study_md_cell(&t, "%.6g", r->best.f);
        study_md_cell(&t, "%.6g", r->best_at_base.ok > 0 ? r->best_at_base.f : NAN);
        study_md_str(&t, "nominal optimum (base problem alone)");
        for (size_t i = 0; i < st->n_var; i++) study_md_cell(&t, "%.8g", r->nominal.x[i]);
        study_md_cell(&t, "%.6g%s", r->nominal_agg.ok > 0 ? r->nominal_agg.f : NAN,
                r->nominal_agg.feasible ? "" : " (violates a constraint)");
        study_md_cell(&t, "%.6g", r->nominal.f);
        study_md_put(md, &t);
        /* both relative to the nominal design's value */
        double g1 = gain(st, r->best.f, r->nominal_agg.f);
        double g2 = -gain(st, r->best_at_base.f, r->nominal.f);
        fprintf(md, "\nOver the scenarios the robust design is **%.2f %% %s** than the nominal one (%.6g against "
                    "%.6g %s). At the design point the robust design gives up **%.2f %%** of the nominal optimum "
                    "(%.6g against %.6g %s).",
                100 * fabs(g1), g1 >= 0 ? "better" : "worse", r->best.f, r->nominal_agg.f, fu, 100 * g2,
                r->best_at_base.f, r->nominal.f, fu);
        for (size_t k = 0; k < st->n_con && r->scen_nominal; k++) {
            const eeh_study_con *c = &st->con[k];
            size_t nv = 0;
            double worst = NAN;
            for (size_t j = 0; j < st->n_scen; j++) {
                double v = fig_of(&r->scen_nominal[j], c->figure);
                int bad = !isfinite(v) || (c->has_max && v > c->max) || (c->has_min && v < c->min);
                if (bad) nv++;
                if (isfinite(v) && (isnan(worst) || (c->has_max ? v > worst : v < worst))) worst = v;
            }
            if (nv)
                fprintf(md, " Off its design point the nominal design violates `%s` %s %g %s in **%zu of %zu "
                            "scenarios** (worst %.6g).",
                        c->figure, c->has_max ? "<=" : ">=", c->has_max ? c->max : c->min, fig_unit(c->figure), nv,
                        st->n_scen, worst);
        }
        fprintf(md, "\n\n");
    }
    if (isfinite(st->trains_per_day) && r->scen_best) {
        eeh_summary s;
        study_scen_reduce(st, r->scen_best, &s);
        fprintf(md, "Traffic: %.6g trains per day; the robust optimum delivers %.6g J/day (a day-average %.6g W)",
                st->trains_per_day, s.energy_per_day, s.power_day_mean);
        if (r->scen_nominal) {
            eeh_summary sn;
            study_scen_reduce(st, r->scen_nominal, &sn);
            fprintf(md, ", the nominal optimum %.6g J/day (%.6g W)", sn.energy_per_day, sn.power_day_mean);
        }
        fprintf(md, ". (`energy_per_day` is the traffic-weighted sum of each scenario's trains x energy per "
                    "passage, whatever the objective's aggregate.)\n\n");
    }
    if (r->scen_best) {
        size_t nc = 4 + (r->scen_nominal ? 1 : 0) + st->n_con, n = st->n_scen;
        char (*cells)[96] = calloc((n + 1) * nc, sizeof *cells);
        const char *hdr[4 + 1 + EEH_STUDY_MAX_CONS];
        char hbuf[2 + EEH_STUDY_MAX_CONS][96];
        if (cells) {
            size_t h = 0;
            hdr[h++] = "scenario", hdr[h++] = "overrides", hdr[h++] = "weight";
            snprintf(hbuf[0], sizeof hbuf[0], "%s, robust [%s]", st->objective, fu);
            hdr[h++] = hbuf[0];
            if (r->scen_nominal) {
                snprintf(hbuf[1], sizeof hbuf[1], "%s, nominal [%s]", st->objective, fu);
                hdr[h++] = hbuf[1];
            }
            for (size_t k = 0; k < st->n_con; k++) {
                snprintf(hbuf[2 + k], sizeof hbuf[2 + k], "%s, robust [%s]", st->con[k].figure,
                         fig_unit(st->con[k].figure));
                hdr[h++] = hbuf[2 + k];
            }
            double wn[EEH_STUDY_MAX_SCENARIOS];
            study_scen_weights(st, wn);
            for (size_t j = 0; j < n; j++) {
                char (*row)[96] = cells + j * nc;
                size_t c = 0;
                snprintf(row[c++], 96, "%s", st->scen[j].name);
                snprintf(row[c++], 96, "%s", st->scen[j].set);
                snprintf(row[c++], 96, "%.4g", wn[j]);
                snprintf(row[c++], 96, "%.6g", fig_of(&r->scen_best[j], st->objective));
                if (r->scen_nominal) snprintf(row[c++], 96, "%.6g", fig_of(&r->scen_nominal[j], st->objective));
                for (size_t k = 0; k < st->n_con; k++)
                    snprintf(row[c++], 96, "%.6g", fig_of(&r->scen_best[j], st->con[k].figure));
            }
            md_big(md, nc, hdr, n, cells);
            fprintf(md, "\n");
            free(cells);
        }
        scen_plot(rp, md, st, r);
    }
}

