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
#include "study/internal.h"
#include "study/scenario.h"

/* ---- the report's commit group ---- */

typedef struct report {
    eeh_commit g;
    const char *dir; /* results directory */
    const char *ext; /* plot file extension: "png", "svg" or "pdf" */
    int paper;       /* plots in the paper style (eeh_plot_style.paper) */
    eeh_error *err;
} report;

static const char *plot_ext(const eeh_study_options *o)
{
    return o && o->plot_format && o->plot_format[0] ? o->plot_format : "png";
}

/* "STEM.EXT" of a plot of this report. */
static void plot_name(const report *r, char *name, size_t n, const char *stem)
{
    snprintf(name, n, "%s.%s", stem, r->ext);
}

static eeh_status rep_path(const report *r, const char *name, char *path, size_t n, eeh_error *err)
{
    if ((size_t)snprintf(path, n, "%s/%s", r->dir, name) >= n)
        return eeh_fail(err, EEH_E_IO, "%.60s...: path too long", r->dir);
    return EEH_OK;
}

/* Add DIR/NAME to the group, open for writing in *fp (owned by the group). */
static eeh_status rep_open(report *r, const char *name, FILE **fp)
{
    char path[EEH_IO_PATH_MAX];
    eeh_status s = rep_path(r, name, path, sizeof path, r->err);
    return s ? s : eeh_commit_open(&r->g, path, fp, r->err);
}

/* The path of file `to` relative to directory `from` (both absolute,
 * canonical); 0 if it fits in out. */
static int relpath(const char *from, const char *to, char *out, size_t n)
{
    size_t i = 0, common = 0;
    while (from[i] && from[i] == to[i]) {
        if (from[i] == '/') common = i + 1;
        i++;
    }
    if (!from[i] && to[i] == '/') common = i + 1; /* from is an ancestor of to */
    size_t off = 0;
    for (const char *p = from + common; *p;) {
        /* one "../" per remaining component of from */
        off += (size_t)snprintf(out + off, off < n ? n - off : 0, "../");
        p = strchr(p, '/');
        if (!p) break;
        p++;
    }
    off += (size_t)snprintf(out + off, off < n ? n - off : 0, "%s", to + common);
    return off < n ? 0 : -1;
}

/* Where the problem is, for `eeh check` from any directory: besides "path"
 * (as given, relative to where the study ran), "from_report" (relative to
 * the report's directory) and "absolute". Only for a problem file that
 * still resolves. */
void study_problem_where(json_t *pb, const char *dir)
{
    const char *path = json_string_value(json_object_get(pb, "path"));
    if (!path || !path[0]) return;
    char *ap = realpath(path, NULL), *ad = realpath(dir, NULL);
    char rel[EEH_IO_PATH_MAX];
    if (ap && ad && !relpath(ad, ap, rel, sizeof rel)) json_object_set_new(pb, "from_report", json_string(rel));
    if (ap) json_object_set_new(pb, "absolute", json_string(ap));
    free(ap);
    free(ad);
}

/* DIR/NAME as JSON; takes the reference to root. */
static eeh_status rep_json(report *r, const char *name, json_t *root)
{
    FILE *fp;
    if (root) study_problem_where(json_object_get(root, "problem"), r->dir);
    eeh_status s = root ? rep_open(r, name, &fp) : eeh_fail(r->err, EEH_E_NOMEM, "out of memory");
    if (!s && (s = eeh_json_write(fp, root, r->err))) eeh_commit_blame(&r->g, fp, r->err);
    json_decref(root);
    return s;
}

/* Commit the group if s is EEH_OK, else abort it; returns the outcome. */
static eeh_status rep_end(report *r, eeh_status s)
{
    if (s) {
        eeh_commit_abort(&r->g);
        return s;
    }
    return eeh_commit_finish(&r->g, r->err);
}

/* After an optional plot: link it from the Markdown, or drop its files from
 * the group again and say in the Markdown why it is missing. */
static void plot_done(report *r, FILE *md, eeh_commit_mark m, const char *name, const char *title, eeh_status s,
                      const eeh_error *pe)
{
    if (s == EEH_OK) {
        fprintf(md, "![%s](%s)\n\n", title, name);
        return;
    }
    eeh_commit_rollback(&r->g, m);
    fprintf(md, "(%s: %s)\n\n", name, pe->msg); /* the missing file, by name */
}

static void rep_lines(report *r, FILE *md, const char *name, const char *title, const eeh_plot_style *style,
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

static void rep_surface(report *r, FILE *md, const char *name, const char *title, const eeh_plot_style *style,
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

/* ---- Markdown tables (internal.h: study_md_*) ---- */

void study_md_cell(study_md *t, const char *fmt, ...)
{
    if (t->n == STUDY_MD_CELLS) return;
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(t->text[t->n], sizeof t->text[t->n], fmt, ap);
    va_end(ap);
    t->cell[t->n] = t->text[t->n];
    t->n++;
}

void study_md_str(study_md *t, const char *s)
{
    if (t->n < STUDY_MD_CELLS) t->cell[t->n++] = s;
}

void study_md_put(FILE *md, const study_md *t)
{
    eeh_error e = {0}; /* write errors show up when the group is finished */
    eeh_md_table(md, t->ncols, t->cell, t->n / t->ncols - 1, t->cell + t->ncols, &e);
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

/* ---- variables on a bound ---- */

/* -1: x sits on the variable's lower bound, +1: on its upper bound, 0: inside.
 * "On" = within the search's resolution: half a step for stepped variables,
 * else the optimiser's tolerance on that coordinate (xtol_rel relative to
 * the variable's magnitude, as in optimize.c), at least 1e-9 of the range. */
int eeh_study_at_bound(const eeh_study *st, size_t i, double x)
{
    const eeh_study_var *v = &st->var[i];
    double u = study_x_to_u(v, x), tol;
    if (v->step > 0) tol = 0.5 * v->step / (v->upper - v->lower);
    else if (v->log_scale) tol = st->xtol_rel / log(10.0) / (log10(v->upper) - log10(v->lower));
    else tol = st->xtol_rel * fmax(fabs(v->lower), fabs(v->upper)) / (v->upper - v->lower);
    tol = fmin(fmax(tol, 1e-9), 0.01);
    if (u <= tol) return -1;
    if (u >= 1.0 - tol) return 1;
    return 0;
}

void eeh_study_bound_text(const eeh_study *st, size_t i, double x, int side, char *buf, size_t n)
{
    const eeh_study_var *v = &st->var[i];
    snprintf(buf, n, "%s = %.6g = %s bound: widen it ([variable %s] %s)", v->key, x, side < 0 ? "lower" : "upper",
             v->key, side < 0 ? "lower" : "upper");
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
static long scan_done(const eeh_study_result *r)
{
    long d = 0;
    for (size_t j = 0; j < r->n_points; j++) d += r->points[j].seq > 0;
    return d;
}

static int study_success(const eeh_study_result *r)
{
    return r->found && r->best.feasible && !r->interrupted && r->status_code > 0;
}

static void status_message(const eeh_study *st, const eeh_study_result *r, const char *command, char *buf, size_t n)
{
    size_t o = 0;
#define PUT(...) (o += (size_t)snprintf(buf + (o < n ? o : n), o < n ? n - o : 0, __VA_ARGS__))
    buf[0] = '\0';
    int code = r->status_code;
    if (!strcmp(command, "scan")) {
        if (r->interrupted)
            PUT("interrupted: %ld of %ld designs evaluated; the best is of those; continue with --resume",
                scan_done(r), r->planned);
        else PUT("%ld of %ld designs evaluated", scan_done(r), r->planned);
    } else if (!strcmp(command, "pareto")) {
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
    for (size_t i = 0; r->found && strcmp(command, "pareto") && i < st->n_var; i++) {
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
 * study/search.h's search_code, NLopt's numbers and names). */
static json_t *status_json(const eeh_study *st, const eeh_study_result *r, const char *command)
{
    char msg[1024];
    status_message(st, r, command, msg, sizeof msg);
    json_t *o = json_object();
    json_object_set_new(o, "success", json_boolean(study_success(r)));
    json_object_set_new(o, "code", json_integer(r->status_code));
    json_object_set_new(o, "name", json_string(eeh_study_status_name(r->status_code)));
    json_object_set_new(o, "nfev", json_integer(nfev(r)));
    if (!strcmp(command, "scan")) {
        json_object_set_new(o, "done", json_integer(scan_done(r)));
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

void study_json_sets(json_t *problem, const eeh_study_options *o)
{
    if (!o || !o->n_sets) return;
    json_t *sets = json_array();
    for (size_t k = 0; k < o->n_sets; k++) json_array_append_new(sets, json_string(o->sets[k]));
    json_object_set_new(problem, "set", sets);
}

/* root with its problem's --set list (study_json_sets) */
static json_t *with_sets(json_t *root, const eeh_study_options *o)
{
    if (root) study_json_sets(json_object_get(root, "problem"), o);
    return root;
}

static double busy(const eeh_study_counts *c, double wall_time)
{
    return c->workers > 0 && wall_time > 0 ? c->job_time / (wall_time * c->workers) : NAN;
}

json_t *study_backend_json(const eeh_study_counts *c, double wall_time)
{
    json_t *b = json_object();
    json_object_set_new(b, "name", json_string(c->backend[0] ? c->backend : "serial"));
    json_object_set_new(b, "workers", json_integer(c->workers > 0 ? c->workers : 1));
    json_object_set_new(b, "busy", eeh_json_number(busy(c, wall_time)));
    return b;
}

void study_backend_text(const eeh_study_counts *c, double wall_time, char *buf, size_t n)
{
    int w = c->workers > 0 ? c->workers : 1;
    const char *name = c->backend[0] ? c->backend : "serial";
    int k = !strcmp(name, "mpi")       ? snprintf(buf, n, "MPI, %d rank%s running evaluations", w, w > 1 ? "s" : "")
            : !strcmp(name, "threads") ? snprintf(buf, n, "%d threads", w)
                                       : snprintf(buf, n, "serial (1 thread)");
    double b = busy(c, wall_time);
    if (k > 0 && (size_t)k < n && isfinite(b)) snprintf(buf + k, n - (size_t)k, ", busy %.0f %% of the wall time", 100 * b);
}

static json_t *common(const eeh_study *st, const eeh_study_result *r, const char *command)
{
    json_t *o = json_object();
    char hash[40];
    snprintf(hash, sizeof hash, "fnv1a64:%016llx", (unsigned long long)st->problem_hash);
    json_object_set_new(o, "tool", json_string("eeh"));
    json_object_set_new(o, "version", json_string(eeh_version()));
    json_object_set_new(o, "command", json_string(command));
    json_t *pb = json_object();
    json_object_set_new(pb, "path", json_string(st->path));
    json_object_set_new(pb, "name", json_string(st->name));
    json_object_set_new(pb, "hash", json_string(hash));
    json_object_set_new(o, "problem", pb);
    if (strcmp(command, "scan")) { /* a scan uses no optimiser: it names none */
        json_object_set_new(o, "algorithm", json_string(study_alg_name(st->algorithm)));
        json_object_set_new(o, "local", json_string(study_alg_name(st->local)));
        json_object_set_new(o, "starts", json_integer(st->starts));
    }
    if (strcmp(command, "scan") || st->scan_method == EEH_SCAN_LHS)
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
    json_object_set_new(o, "status", status_json(st, r, command));
    json_object_set_new(o, "wall_time", json_real(r->wall_time));
    return o;
}

/* A design; full = 1 adds every summary figure ("summary", "units") and
 * the variables on a bound ("on_bound"). */
static json_t *point_json(const eeh_study *st, const eeh_study_point *p, int full)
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
static int in_search(const eeh_study_result *r, const eeh_study_point *p)
{
    return r->search_evals <= 0 || p->seq <= r->search_evals;
}

/* history.csv, and the convergence data of the search (evaluation,
 * objective, best feasible objective so far) from the first feasible point
 * on: *n_conv rows of conv (3 per row, caller frees; NULL if out of memory).
 * The slices' evaluations are in history.csv (phase "slice", best_so_far
 * not advanced) but not in the convergence data. */
static void history(FILE *csv, const eeh_study *st, const eeh_study_result *r, double **conv, size_t *n_conv)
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
        int search = in_search(r, p);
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

static void md_header(FILE *md, const eeh_study *st, const eeh_study_result *r, const char *what,
                      const char *command)
{
    fprintf(md, "# %s: %s\n\n", what, st->name);
    study_md t = {.ncols = 2};
    char problem[EEH_PATH_LEN + 64];
    snprintf(problem, sizeof problem, "`%s` (fnv1a64 %016llx)", st->path[0] ? st->path : "built-in default",
             (unsigned long long)st->problem_hash);
    study_md_str(&t, "item"), study_md_str(&t, "value");
    study_md_str(&t, "problem"), study_md_str(&t, problem);
    study_md_str(&t, "tool"), study_md_cell(&t, "eeh %s", eeh_version());
    if (strcmp(command, "scan")) {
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
    status_message(st, r, command, msg, sizeof msg);
    fprintf(md, "\n**Status: %s**%s (%s, code %d): %s.\n\n", study_success(r) ? "success" : "no success",
            r->interrupted ? ", **interrupted**" : "", eeh_study_status_name(r->status_code), r->status_code, msg);
}

/* Every summary figure of a point that applies (NAN = not applicable is left out). */
static void md_figures(FILE *md, const eeh_study_point *p)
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

static void md_point(FILE *md, const eeh_study *st, const eeh_study_point *p)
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
static json_t *scen_json(const eeh_study *st, const eeh_study_result *r)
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
static void scen_plot(report *rp, FILE *md, const eeh_study *st, const eeh_study_result *r)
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
    plot_name(rp, name, sizeof name, "scenarios");
    rep_lines(rp, md, name, "scenarios", &sty, sr, ns);
    free(a);
}

/* The headline of a study with scenarios. */
static void scen_md(report *rp, FILE *md, const eeh_study *st, const eeh_study_result *r)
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

/* ---- optimize ---- */

static json_t *optimize_json(const eeh_study *st, const eeh_study_result *r, const char *const *start_results)
{
    json_t *root = common(st, r, "optimize");
    json_object_set_new(root, "found", json_boolean(r->found));
    json_object_set_new(root, "optimum", point_json(st, &r->best, 1));
    json_t *sr = json_array();
    for (size_t k = 0; start_results && start_results[k]; k++) json_array_append_new(sr, json_string(start_results[k]));
    json_object_set_new(root, "starts_detail", sr);
    json_t *h = json_array();
    double best = NAN;
    for (size_t j = 0; j < r->n_all; j++) {
        const eeh_study_point *p = &r->all[j];
        if (!in_search(r, p)) continue; /* the slices are in history.csv */
        if (p->feasible && (isnan(best) || study_F(st, p->f) < study_F(st, best))) best = p->f;
        json_t *row = json_array();
        json_array_append_new(row, json_integer(p->seq));
        json_array_append_new(row, eeh_json_number(p->ok ? p->f : NAN));
        json_array_append_new(row, eeh_json_number(best));
        json_array_append_new(h, row);
    }
    json_object_set_new(root, "history", h);
    if (r->confirmed) {
        json_t *c = json_object();
        json_object_set_new(c, "coupling", json_string("two_way"));
        json_object_set_new(c, "search_coupling", json_string("one_way"));
        json_object_set_new(c, "search_optimum", point_json(st, &r->search_best, 1));
        json_object_set_new(c, "two_way_at_search_optimum", point_json(st, &r->confirm_start, 0));
        json_t *mv = json_object();
        for (size_t i = 0; i < st->n_var; i++) {
            double a = r->search_best.x[i];
            json_object_set_new(mv, st->var[i].key,
                                eeh_json_number(a != 0 ? (r->best.x[i] - a) / fabs(a) : r->best.x[i] - a));
        }
        json_object_set_new(c, "moved_rel", mv);
        json_object_set_new(c, "simulated", json_integer(r->confirm_counts.simulated));
        json_object_set_new(c, "resumed", json_integer(r->confirm_counts.resumed));
        json_object_set_new(c, "wall_time", json_real(r->confirm_time));
        json_object_set_new(root, "confirmation", c);
    }
    if (st->n_scen) json_object_set_new(root, "scenarios", scen_json(st, r));
    return root;
}

static void optimize_md(report *rp, FILE *md, const eeh_study *st, const eeh_study_result *r,
                        const char *const *start_results)
{
    md_header(md, st, r, "Optimum", "optimize");
    if (st->n_scen) scen_md(rp, md, st, r);
    if (!r->found) fprintf(md, "No evaluation succeeded.\n\n");
    if (r->found && !r->best.feasible) fprintf(md, "**The best point found violates a constraint.**\n\n");
    md_point(md, st, &r->best);
    if (r->found) {
        fprintf(md, "## Every figure at the optimum\n\n");
        md_figures(md, &r->best);
    }
    if (r->confirmed) {
        fprintf(md, "## Two-way confirmation\n\n");
        fprintf(md, "The search ran one-way (the fast path); the optimum above is a two-way polish from its optimum "
                    "(%ld simulations, %.3f s).\n\n", r->confirm_counts.simulated, r->confirm_time);
        study_md t = {.ncols = 2 + st->n_var};
        study_md_str(&t, "design"), study_md_str(&t, st->objective);
        for (size_t i = 0; i < st->n_var; i++) study_md_str(&t, st->var[i].key);
        const eeh_study_point *rows[3] = {&r->search_best, &r->confirm_start, &r->best};
        const char *names[3] = {"one-way optimum, one-way value", "one-way optimum, two-way value", "two-way optimum"};
        for (int k = 0; k < 3; k++) {
            study_md_str(&t, names[k]);
            study_md_cell(&t, "%.8g", rows[k]->f);
            for (size_t i = 0; i < st->n_var; i++) study_md_cell(&t, "%.8g", rows[k]->x[i]);
        }
        study_md_put(md, &t);
        fprintf(md, "\n");
    }
    fprintf(md, "## Starts\n\n");
    for (size_t k = 0; start_results && start_results[k]; k++) fprintf(md, "- %s\n", start_results[k]);
    fprintf(md, "\n## Plots\n\n");
}

eeh_status study_report_optimize(const eeh_study *st, const eeh_study_options *o, const eeh_study_result *r,
                                 const study_slice *slices, const char *const *start_results, eeh_error *err)
{
    report rp = {.dir = o->out_dir, .ext = plot_ext(o), .paper = o->plot_paper, .err = err};
    FILE *csv, *md;
    double *conv = NULL;
    size_t n_conv = 0;
    eeh_commit_begin(&rp.g);
    eeh_status s = rep_json(&rp, "report.json", with_sets(optimize_json(st, r, start_results), o));
    if (!s) s = rep_open(&rp, "history.csv", &csv);
    if (!s) {
        history(csv, st, r, &conv, &n_conv);
        if (!conv) s = eeh_fail(err, EEH_E_NOMEM, "out of memory");
    }
    if (!s) s = rep_open(&rp, "report.md", &md);
    if (s) {
        free(conv);
        return rep_end(&rp, s);
    }
    optimize_md(&rp, md, st, r, start_results);

    char title[256], xl[160], yl[160], name[64], words[160];
    eeh_label_figure(st->objective, yl, sizeof yl);
    eeh_label_figure(st->objective, words, sizeof words);
    words[strcspn(words, "[")] = '\0'; /* the figure's words without the unit, for titles */
    if (words[0] && words[strlen(words) - 1] == ' ') words[strlen(words) - 1] = '\0';
    if (r->n_all) {
        /* the search's evaluations and the best so far; the reported
         * optimum marked (two-way: after the confirmation's evaluations) */
        double ox = (double)(r->search_evals > 0 ? r->search_evals : (long)r->n_all), oy = r->best.f;
        if (r->confirmed) ox += (double)(r->confirm_counts.simulated + r->confirm_counts.resumed);
        else if (r->best.seq > 0) ox = (double)r->best.seq;
        snprintf(title, sizeof title, "convergence of the search: %s", st->name);
        const eeh_plot_draw draw[3] = {EEH_DRAW_POINTS, EEH_DRAW_STEPS, EEH_DRAW_MARKER};
        eeh_plot_style sty = {.title = title, .xlabel = "evaluation", .ylabel = yl, .draw = draw};
        eeh_plot_series sr[3] = {{"evaluated", conv, conv + 1, n_conv, 3},
                                 {"best so far", conv, conv + 2, n_conv, 3},
                                 {r->confirmed ? "two-way optimum (after the confirmation)" : "optimum", &ox, &oy, 1, 1}};
        plot_name(&rp, name, sizeof name, "convergence");
        rep_lines(&rp, md, name, "convergence", &sty, sr, r->found && n_conv ? 3 : 2);
    }
    free(conv);
    const eeh_study_point *opt = r->confirmed ? &r->search_best : &r->best;
    for (size_t i = 0; slices && i < st->n_var; i++) {
        if (!slices[i].n) continue;
        char stem[32], vw[160];
        snprintf(stem, sizeof stem, "slice-%zu", i + 1);
        plot_name(&rp, name, sizeof name, stem);
        eeh_label_key(st->var[i].key, xl, sizeof xl);
        eeh_label_key(st->var[i].key, vw, sizeof vw);
        vw[strcspn(vw, "[")] = '\0';
        for (size_t k = strlen(vw); k > 0 && vw[k - 1] == ' ';) vw[--k] = '\0';
        snprintf(title, sizeof title, "%s along %s (%s) over its search range, through the %soptimum", words,
                 st->var[i].key, vw[0] ? vw : st->var[i].key, r->confirmed ? "one-way " : "");
        const eeh_plot_draw draw[3] = {EEH_DRAW_LINESPOINTS, EEH_DRAW_MARKER, EEH_DRAW_MARKER};
        eeh_plot_style sty = {.title = title, .xlabel = xl, .ylabel = yl, .logx = st->var[i].log_scale, .draw = draw};
        /* confirmed: the slice is of the search's one-way model, the answer
         * is the two-way optimum; the legend says which is which */
        eeh_plot_series sr[3] = {{r->confirmed ? "one-way slice (the search's model)" : "", slices[i].x, slices[i].f,
                                  slices[i].n, 1},
                                 {r->confirmed ? "one-way optimum" : "optimum", &opt->x[i], &opt->f, 1, 1},
                                 {"two-way optimum (the answer)", &r->best.x[i], &r->best.f, 1, 1}};
        rep_lines(&rp, md, name, title, &sty, sr, r->confirmed ? 3 : 2);
    }
    return rep_end(&rp, EEH_OK);
}

/* ---- scan ---- */

static json_t *scan_json(const eeh_study *st, const eeh_study_result *r)
{
    json_t *root = common(st, r, "scan");
    json_object_set_new(root, "method", json_string(st->scan_method == EEH_SCAN_GRID ? "grid" : "lhs"));
    json_object_set_new(root, "points", json_integer((json_int_t)r->n_points));
    json_object_set_new(root, "found", json_boolean(r->found));
    json_object_set_new(root, "best", point_json(st, &r->best, 1));
    if (st->n_scen) json_object_set_new(root, "scenarios", scen_json(st, r));
    return root;
}

static void scan_csv(FILE *csv, const eeh_study *st, const eeh_study_result *r)
{
    fprintf(csv, "status");
    for (size_t i = 0; i < st->n_var; i++) fprintf(csv, ",%s", st->var[i].key);
    fprintf(csv, ",%s", st->objective);
    for (size_t k = 0; k < st->n_con; k++) fprintf(csv, ",%s", st->con[k].figure);
    fprintf(csv, "\n");
    for (size_t j = 0; j < r->n_points; j++) {
        const eeh_study_point *p = &r->points[j];
        fprintf(csv, "%s", p->ok ? (p->feasible ? "ok" : "infeasible") : "failed");
        for (size_t i = 0; i < st->n_var; i++) fprintf(csv, ",%.17g", p->x[i]);
        fprintf(csv, ",%.17g", p->f);
        for (size_t k = 0; k < st->n_con; k++) fprintf(csv, ",%.17g", p->g[k]);
        fprintf(csv, "\n");
    }
}

/* The objective over a full 2-D grid (last variable fastest, see scan.c)
 * as a map. */
static void scan_map(report *rp, FILE *md, const eeh_study *st, const eeh_study_result *r)
{
    size_t P = (size_t)st->scan_points;
    double *x = malloc(P * sizeof *x), *y = malloc(P * sizeof *y), *z = malloc(P * P * sizeof *z);
    if (!x || !y || !z || r->n_points != P * P) {
        fprintf(md, "(scan.%s: %s)\n\n", rp->ext, !x || !y || !z ? "out of memory" : "incomplete grid");
    } else {
        for (size_t i = 0; i < P; i++) x[i] = r->points[i * P].x[0], y[i] = r->points[i].x[1];
        for (size_t i = 0; i < P; i++)
            for (size_t j = 0; j < P; j++) {
                const eeh_study_point *p = &r->points[i * P + j];
                z[j * P + i] = p->ok ? p->f : NAN;
            }
        char xl[160], yl[160], zl[160];
        eeh_label_key(st->var[0].key, xl, sizeof xl);
        eeh_label_key(st->var[1].key, yl, sizeof yl);
        eeh_label_figure(st->objective, zl, sizeof zl);
        char title[256], name[64];
        snprintf(title, sizeof title, "scan of %s over the grid of %s and %s", st->objective, st->var[0].key,
                 st->var[1].key);
        plot_name(rp, name, sizeof name, "scan");
        eeh_plot_style sty = {.title = title, .xlabel = xl, .ylabel = yl, .zlabel = zl,
                              .logx = st->var[0].log_scale, .logy = st->var[1].log_scale};
        rep_surface(rp, md, name, title, &sty, x, P, y, P, z);
    }
    free(x), free(y), free(z);
}

/* The objective against variable i (every design of the scan), with the
 * [scan] reference line if given. */
static void scan_line(report *rp, FILE *md, const eeh_study *st, const eeh_study_result *r, size_t i, int only)
{
    char name[64], stem[32], title[256], xl[160], yl[160];
    snprintf(stem, sizeof stem, only ? "scan" : "scan-%zu", i + 1);
    plot_name(rp, name, sizeof name, stem);
    double *xy = malloc((r->n_points ? r->n_points : 1) * 2 * sizeof *xy);
    if (!xy) {
        fprintf(md, "(%s: out of memory)\n\n", name);
        return;
    }
    for (size_t j = 0; j < r->n_points; j++)
        xy[2 * j] = r->points[j].x[i], xy[2 * j + 1] = r->points[j].ok ? r->points[j].f : NAN;
    snprintf(title, sizeof title, "scan: %s along %s", st->objective, st->var[i].key);
    eeh_label_key(st->var[i].key, xl, sizeof xl);
    eeh_label_figure(st->objective, yl, sizeof yl);
    const eeh_plot_draw draw = only ? EEH_DRAW_LINESPOINTS : EEH_DRAW_POINTS;
    eeh_plot_style sty = {.title = title, .xlabel = xl, .ylabel = yl, .logx = st->var[i].log_scale,
                          .has_ref = st->has_scan_ref, .yref = st->scan_ref,
                          .ref_label = st->scan_ref_label[0] ? st->scan_ref_label : "reference", .draw = &draw};
    eeh_plot_series sr = {"", xy, xy + 1, r->n_points, 2};
    rep_lines(rp, md, name, title, &sty, &sr, 1);
    free(xy);
}

eeh_status study_report_scan(const eeh_study *st, const eeh_study_options *o, const eeh_study_result *r, eeh_error *err)
{
    report rp = {.dir = o->out_dir, .ext = plot_ext(o), .paper = o->plot_paper, .err = err};
    FILE *csv, *md;
    eeh_commit_begin(&rp.g);
    eeh_status s = rep_json(&rp, "scan.json", with_sets(scan_json(st, r), o));
    if (!s && !(s = rep_open(&rp, "scan.csv", &csv))) scan_csv(csv, st, r);
    if (!s) s = rep_open(&rp, "scan.md", &md);
    if (s) return rep_end(&rp, s);
    md_header(md, st, r, "Scan", "scan");
    fprintf(md, "%s, %ld of %ld designs evaluated%s; table: `scan.csv`.\n\nBest design of the scan:\n\n",
            st->scan_method == EEH_SCAN_GRID ? "Full grid" : "Latin hypercube", scan_done(r), r->planned,
            r->interrupted ? " (**interrupted**; continue with --resume)" : "");
    md_point(md, st, &r->best);
    if (r->found) {
        fprintf(md, "Every figure at the best design:\n\n");
        md_figures(md, &r->best);
    }
    if (st->n_scen) scen_md(&rp, md, st, r);
    if (st->n_var == 2 && st->scan_method == EEH_SCAN_GRID) scan_map(&rp, md, st, r);
    else
        for (size_t i = 0; i < st->n_var; i++) scan_line(&rp, md, st, r, i, st->n_var == 1);
    return rep_end(&rp, EEH_OK);
}

/* ---- pareto ---- */

static json_t *pareto_json(const eeh_study *st, const eeh_study_result *r)
{
    json_t *root = common(st, r, "pareto");
    json_object_set_new(root, "objective2", json_string(st->objective2));
    json_object_set_new(root, "sense2", json_string(st->maximize2 ? "maximize" : "minimize"));
    json_object_set_new(root, "dominated_removed", json_integer(r->pareto_dominated));
    json_t *front = json_array();
    for (size_t j = 0; j < r->n_points; j++) {
        json_t *p = point_json(st, &r->points[j], 0);
        json_object_set_new(p, "objective2", eeh_json_number(r->points[j].g[st->n_con]));
        json_array_append_new(front, p);
    }
    json_object_set_new(root, "front", front);
    if (st->n_scen) json_object_set_new(root, "scenarios", scen_json(st, r));
    return root;
}

/* Every feasible evaluated design (grey cloud) and the front, in the plane
 * of the two objectives. */
static void pareto_plot(report *rp, FILE *md, const eeh_study *st, const eeh_study_result *r)
{
    double *a = malloc((r->n_all + r->n_points + 1) * 2 * sizeof *a);
    if (!a) {
        fprintf(md, "(Pareto front: out of memory)\n\n");
        return;
    }
    size_t na = 0;
    for (size_t j = 0; j < r->n_all; j++)
        if (r->all[j].feasible) a[2 * na] = r->all[j].f, a[2 * na + 1] = r->all[j].g[st->n_con], na++;
    double *f = a + 2 * na;
    for (size_t j = 0; j < r->n_points; j++) f[2 * j] = r->points[j].f, f[2 * j + 1] = r->points[j].g[st->n_con];
    char xl[160], yl[160];
    eeh_label_figure(st->objective, xl, sizeof xl);
    eeh_label_figure(st->objective2, yl, sizeof yl);
    eeh_plot_draw draw[2];
    eeh_plot_series sr[2];
    size_t n = 0;
    if (na) draw[n] = EEH_DRAW_POINTS, sr[n++] = (eeh_plot_series){"evaluated", a, a + 1, na, 2};
    if (r->n_points) draw[n] = EEH_DRAW_LINESPOINTS, sr[n++] = (eeh_plot_series){"front", f, f + 1, r->n_points, 2};
    eeh_plot_style sty = {.title = "Pareto front", .xlabel = xl, .ylabel = yl, .draw = draw};
    char name[64];
    plot_name(rp, name, sizeof name, "pareto");
    rep_lines(rp, md, name, "Pareto front", &sty, sr, n);
    free(a);
}

eeh_status study_report_pareto(const eeh_study *st, const eeh_study_options *o, const eeh_study_result *r,
                               eeh_error *err)
{
    report rp = {.dir = o->out_dir, .ext = plot_ext(o), .paper = o->plot_paper, .err = err};
    FILE *csv, *md;
    eeh_commit_begin(&rp.g);
    eeh_status s = rep_json(&rp, "pareto.json", with_sets(pareto_json(st, r), o));
    if (!s && !(s = rep_open(&rp, "pareto.csv", &csv))) {
        for (size_t i = 0; i < st->n_var; i++) fprintf(csv, "%s,", st->var[i].key);
        fprintf(csv, "%s,%s\n", st->objective, st->objective2);
        for (size_t j = 0; j < r->n_points; j++) {
            for (size_t i = 0; i < st->n_var; i++) fprintf(csv, "%.17g,", r->points[j].x[i]);
            fprintf(csv, "%.17g,%.17g\n", r->points[j].f, r->points[j].g[st->n_con]);
        }
    }
    if (!s) s = rep_open(&rp, "pareto.md", &md);
    if (s) return rep_end(&rp, s);
    md_header(md, st, r, "Pareto front", "pareto");
    fprintf(md, "%s (%s) against %s (%s): %zu non-dominated points, %ld candidates removed as dominated; table: "
                "`pareto.csv`.\n\n",
            st->objective, st->maximize ? "max" : "min", st->objective2, st->maximize2 ? "max" : "min", r->n_points,
            r->pareto_dominated);
    pareto_plot(&rp, md, st, r);
    return rep_end(&rp, EEH_OK);
}
