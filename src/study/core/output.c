/* output.c: what every study kind's output shares: the problem's place and
 * --set list in a report, the backend's facts, Markdown tables, variables on
 * a bound, and the result lines of a study command (study/core/kind.h). */
#define _XOPEN_SOURCE 700 /* realpath */
#include <jansson.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "eeh/io.h"
#include "eeh/params.h"
#include "eeh/report.h"
#include "report/json.h"
#include "study/core/internal.h"
#include "study/core/kind.h"

/* ---- a report's problem ---- */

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

void study_json_sets(json_t *problem, const eeh_study_options *o)
{
    if (!o || !o->n_sets) return;
    json_t *sets = json_array();
    for (size_t k = 0; k < o->n_sets; k++) json_array_append_new(sets, json_string(o->sets[k]));
    json_object_set_new(problem, "set", sets);
}


/* ---- the backend of a report ---- */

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

/* ---- the result lines of a study command ---- */

static const char *unit_of(const char *key)
{
    const char *u = eeh_param_unit(key);
    return strcmp(u, "1") ? u : "";
}

void study_say_best(const eeh_study *st, const eeh_study_point *best, const char *word, FILE *out)
{
    fprintf(out, "%s%s:", word, best->feasible ? "" : " (violates a constraint)");
    for (size_t i = 0; i < st->n_var; i++)
        fprintf(out, "%s %s = %.8g%s%s", i ? "," : "", st->var[i].key, best->x[i], unit_of(st->var[i].key)[0] ? " " : "",
                unit_of(st->var[i].key));
    fprintf(out, "; %s = %.8g (%s)\n", st->objective, best->f, st->maximize ? "maximised" : "minimised");
    for (size_t k = 0; k < st->n_con; k++) fprintf(out, "  %s = %.6g\n", st->con[k].figure, best->g[k]);
    for (size_t i = 0; i < st->n_var; i++) {
        int side = eeh_study_at_bound(st, i, best->x[i]);
        char t[256];
        if (!side) continue;
        eeh_study_bound_text(st, i, best->x[i], side, t, sizeof t);
        fprintf(out, "  %s\n", t);
    }
}

void study_say_counts(const char *name, const eeh_study_options *o, const eeh_study_result *r, int wrote, FILE *out)
{
    const char *dir = o->out_dir ? o->out_dir : "";
    if (!o->quiet)
        fprintf(out,
                "%ld evaluations simulated (%ld from the journal, %ld cache hits, %ld failed), %.2f s on %d %s; %s%s%s\n",
                r->counts.simulated, r->counts.resumed, r->counts.cache_hits, r->counts.failed, r->wall_time,
                r->counts.workers,
                !strcmp(r->counts.backend, "mpi") ? (r->counts.workers == 1 ? "MPI rank" : "MPI ranks")
                : r->counts.workers == 1          ? "thread"
                                                  : "threads",
                wrote ? "report in " : "no report written", wrote ? dir : "", wrote ? "/" : "");
    else if (!r->found)
        fprintf(stderr, "eeh %s: no successful evaluation; %s%s%s\n", name, wrote ? "report in " : "no report written",
                wrote ? dir : "", wrote ? "/" : "");
}
