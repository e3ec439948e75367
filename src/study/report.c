/* report.c: study reports in results/<problem>/ (JSON, Markdown, CSV and
 * gnuplot PNG plots), every file written to a temporary name and renamed.
 *
 * The file-level helpers (study_write_atomic, study_mkdir_p, study_plot)
 * are the small internal interface meant to be switched to the shared
 * src/report/ helpers once those land on main. */
#include <errno.h>
#include <fcntl.h>
#include <jansson.h>
#include <math.h>
#include <spawn.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include "study/internal.h"

#ifndef EEH_VERSION
#define EEH_VERSION "unknown"
#endif

extern char **environ;

/* ---- files ---- */

eeh_status study_mkdir_p(const char *dir, eeh_error *err)
{
    char buf[EEH_PATH_LEN + 64];
    snprintf(buf, sizeof buf, "%s", dir);
    for (char *p = buf + 1;; p++) {
        if (*p == '/' || *p == '\0') {
            char c = *p;
            *p = '\0';
            if (mkdir(buf, 0777) != 0 && errno != EEXIST)
                return eeh_fail(err, EEH_E_IO, "%s: cannot create directory: %s", buf, strerror(errno));
            *p = c;
            if (!c) break;
        }
    }
    return EEH_OK;
}

eeh_status study_write_atomic(const char *path, const char *text, size_t n, eeh_error *err)
{
    char tmp[EEH_PATH_LEN + 96];
    snprintf(tmp, sizeof tmp, "%s.tmp%ld", path, (long)getpid());
    FILE *f = fopen(tmp, "wb");
    if (!f) return eeh_fail(err, EEH_E_IO, "%s: cannot write: %s", tmp, strerror(errno));
    int bad = fwrite(text, 1, n, f) != n;
    bad |= fflush(f) != 0;
    bad |= fclose(f) != 0;
    if (bad || rename(tmp, path) != 0) {
        remove(tmp);
        return eeh_fail(err, EEH_E_IO, "%s: cannot write: %s", path, strerror(errno));
    }
    return EEH_OK;
}

/* A growing text buffer. */
typedef struct buf {
    char *s;
    size_t n, cap;
    int oom;
} buf;

static void bprintf(buf *b, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
static void bprintf(buf *b, const char *fmt, ...)
{
    for (;;) {
        va_list ap;
        va_start(ap, fmt);
        int k = b->oom ? 0 : vsnprintf(b->s ? b->s + b->n : NULL, b->s ? b->cap - b->n : 0, fmt, ap);
        va_end(ap);
        if (b->oom || k < 0) return;
        if (b->s && b->n + (size_t)k < b->cap) {
            b->n += (size_t)k;
            return;
        }
        size_t cap = (b->cap ? 2 * b->cap : 4096) + (size_t)k;
        char *s = realloc(b->s, cap);
        if (!s) {
            b->oom = 1;
            return;
        }
        b->s = s, b->cap = cap;
    }
}

static eeh_status bwrite(buf *b, const char *dir, const char *name, eeh_error *err)
{
    char path[EEH_PATH_LEN + 96];
    snprintf(path, sizeof path, "%s/%s", dir, name);
    eeh_status s = b->oom ? eeh_fail(err, EEH_E_NOMEM, "out of memory")
                          : study_write_atomic(path, b->s ? b->s : "", b->n, err);
    free(b->s);
    memset(b, 0, sizeof *b);
    return s;
}

/* Run gnuplot on a script whose "set output" names OUT.tmp; rename on success. */
eeh_status study_plot(const char *dir, const char *name, const char *script, eeh_error *err)
{
    char sp[EEH_PATH_LEN + 96], out[EEH_PATH_LEN + 96], tmp[EEH_PATH_LEN + 100];
    snprintf(sp, sizeof sp, "%s/.%s.gp", dir, name);
    snprintf(out, sizeof out, "%s/%s", dir, name);
    snprintf(tmp, sizeof tmp, "%s.tmp", out);
    FILE *f = fopen(sp, "w");
    if (!f) return eeh_fail(err, EEH_E_IO, "%s: cannot write: %s", sp, strerror(errno));
    fprintf(f, "set terminal pngcairo size 800,560 noenhanced\nset output '%s'\n%s", tmp, script);
    fclose(f);
    pid_t pid;
    char *argv[] = {"gnuplot", sp, NULL};
    posix_spawn_file_actions_t fa;
    posix_spawn_file_actions_init(&fa);
    posix_spawn_file_actions_addopen(&fa, 1, "/dev/null", O_WRONLY, 0);
    posix_spawn_file_actions_addopen(&fa, 2, "/dev/null", O_WRONLY, 0);
    int rc = posix_spawnp(&pid, "gnuplot", &fa, NULL, argv, environ);
    posix_spawn_file_actions_destroy(&fa);
    int status = 0;
    if (rc == 0) waitpid(pid, &status, 0);
    remove(sp);
    if (rc != 0 || !WIFEXITED(status) || WEXITSTATUS(status) != 0 || rename(tmp, out) != 0) {
        remove(tmp);
        return eeh_fail(err, EEH_E_IO, "%s: plot not written (gnuplot %s)", out, rc ? "not found" : "failed");
    }
    return EEH_OK;
}

/* ---- JSON helpers ---- */

static json_t *jreal(double v) { return isfinite(v) ? json_real(v) : json_null(); }

static eeh_status jwrite(json_t *root, const char *dir, const char *name, eeh_error *err)
{
    char *s = json_dumps(root, JSON_INDENT(2) | JSON_REAL_PRECISION(17) | JSON_PRESERVE_ORDER);
    json_decref(root);
    if (!s) return eeh_fail(err, EEH_E_NOMEM, "out of memory");
    buf b = {0};
    bprintf(&b, "%s\n", s);
    free(s);
    return bwrite(&b, dir, name, err);
}

static const char *unit_of(const char *key)
{
    const eeh_param_info *in = eeh_param_find(key);
    return in ? in->unit : "";
}

static const char *fig_unit(const char *fig)
{
    size_t n;
    const eeh_summary_info *t = eeh_summary_table(&n);
    for (size_t i = 0; i < n; i++)
        if (!strcmp(t[i].name, fig)) return t[i].unit;
    return "";
}

static json_t *common(const eeh_study *st, const eeh_study_result *r, const char *command)
{
    json_t *o = json_object();
    char hash[40];
    snprintf(hash, sizeof hash, "fnv1a64:%016llx", (unsigned long long)st->problem_hash);
    json_object_set_new(o, "tool", json_string("eeh"));
    json_object_set_new(o, "version", json_string(EEH_VERSION));
    json_object_set_new(o, "command", json_string(command));
    json_t *pb = json_object();
    json_object_set_new(pb, "path", json_string(st->path));
    json_object_set_new(pb, "name", json_string(st->name));
    json_object_set_new(pb, "hash", json_string(hash));
    json_object_set_new(o, "problem", pb);
    json_object_set_new(o, "algorithm", json_string(study_alg_name(st->algorithm)));
    json_object_set_new(o, "local", json_string(study_alg_name(st->local)));
    json_object_set_new(o, "seed", json_integer((json_int_t)st->seed));
    json_object_set_new(o, "starts", json_integer(st->starts));
    json_object_set_new(o, "threads", json_integer(st->threads));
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
    json_object_set_new(o, "evaluations", ev);
    json_object_set_new(o, "interrupted", json_boolean(r->interrupted));
    json_object_set_new(o, "wall_time", json_real(r->wall_time));
    return o;
}

static json_t *point_json(const eeh_study *st, const eeh_study_point *p)
{
    json_t *o = json_object();
    json_t *x = json_object();
    for (size_t i = 0; i < st->n_var; i++) json_object_set_new(x, st->var[i].key, json_real(p->x[i]));
    json_object_set_new(o, "x", x);
    json_t *f = json_object();
    json_object_set_new(f, "figure", json_string(st->objective));
    json_object_set_new(f, "sense", json_string(st->maximize ? "maximize" : "minimize"));
    json_object_set_new(f, "unit", json_string(fig_unit(st->objective)));
    json_object_set_new(f, "value", jreal(p->f));
    json_object_set_new(o, "objective", f);
    json_object_set_new(o, "feasible", json_boolean(p->feasible));
    json_t *cs = json_array();
    for (size_t k = 0; k < st->n_con; k++) {
        const eeh_study_con *c = &st->con[k];
        json_t *j = json_object();
        json_object_set_new(j, "figure", json_string(c->figure));
        json_object_set_new(j, "min", c->has_min ? json_real(c->min) : json_null());
        json_object_set_new(j, "max", c->has_max ? json_real(c->max) : json_null());
        json_object_set_new(j, "value", jreal(p->g[k]));
        int ok = p->ok && isfinite(p->g[k]) && (!c->has_min || p->g[k] >= c->min) && (!c->has_max || p->g[k] <= c->max);
        json_object_set_new(j, "satisfied", json_boolean(ok));
        json_array_append_new(cs, j);
    }
    json_object_set_new(o, "constraints", cs);
    json_object_set_new(o, "evaluation", json_integer(p->seq));
    return o;
}

/* history.csv and the convergence data: best feasible objective so far. */
static void history(const eeh_study *st, const eeh_study_result *r, buf *csv, buf *dat)
{
    bprintf(csv, "eval,status");
    for (size_t i = 0; i < st->n_var; i++) bprintf(csv, ",%s", st->var[i].key);
    bprintf(csv, ",%s,best_so_far", st->objective);
    for (size_t k = 0; k < st->n_con; k++) bprintf(csv, ",%s", st->con[k].figure);
    bprintf(csv, ",reason\n");
    double best = NAN;
    for (size_t j = 0; j < r->n_all; j++) {
        const eeh_study_point *p = &r->all[j];
        if (p->feasible && (isnan(best) || study_F(st, p->f) < study_F(st, best))) best = p->f;
        bprintf(csv, "%ld,%s", p->seq, p->ok ? (p->feasible ? "ok" : "infeasible") : "failed");
        for (size_t i = 0; i < st->n_var; i++) bprintf(csv, ",%.17g", p->x[i]);
        bprintf(csv, ",%.17g,%.17g", p->f, best);
        for (size_t k = 0; k < st->n_con; k++) bprintf(csv, ",%.17g", p->g[k]);
        char reason[sizeof p->reason];
        snprintf(reason, sizeof reason, "%s", p->ok ? "" : p->reason);
        for (char *c = reason; *c; c++)
            if (*c == ',' || *c == '"' || *c == '\n') *c = ' ';
        bprintf(csv, ",%s\n", reason);
        if (dat && isfinite(best)) bprintf(dat, "%ld %.17g %.17g\n", p->seq, p->ok ? p->f : NAN, best);
    }
}

static void md_header(buf *md, const eeh_study *st, const eeh_study_result *r, const char *what)
{
    bprintf(md, "# %s: %s\n\n", what, st->name);
    bprintf(md, "| item | value |\n|---|---|\n");
    bprintf(md, "| problem | `%s` (fnv1a64 %016llx) |\n", st->path[0] ? st->path : "built-in default",
            (unsigned long long)st->problem_hash);
    bprintf(md, "| tool | eeh %s |\n", EEH_VERSION);
    bprintf(md, "| algorithm | %s + %s, %d start(s), seed %llu |\n", study_alg_name(st->algorithm),
            study_alg_name(st->local), st->starts, (unsigned long long)st->seed);
    bprintf(md, "| evaluations | %ld simulated, %ld from the journal, %ld cache hits, %ld failed |\n",
            r->counts.simulated, r->counts.resumed, r->counts.cache_hits, r->counts.failed);
    bprintf(md, "| wall time | %.3f s |\n", r->wall_time);
    if (r->interrupted) bprintf(md, "| status | **interrupted**: best so far |\n");
    bprintf(md, "\n");
}

static void md_point(buf *md, const eeh_study *st, const eeh_study_point *p)
{
    bprintf(md, "| variable | value | unit | bounds |\n|---|---|---|---|\n");
    for (size_t i = 0; i < st->n_var; i++)
        bprintf(md, "| %s | %.10g | %s | [%g, %g]%s |\n", st->var[i].key, p->x[i], unit_of(st->var[i].key),
                st->var[i].lower, st->var[i].upper, st->var[i].log_scale ? " log" : "");
    bprintf(md, "\n| figure | value | unit | limit | holds |\n|---|---|---|---|---|\n");
    bprintf(md, "| %s (%s) | %.10g | %s | | |\n", st->objective, st->maximize ? "maximised" : "minimised", p->f,
            fig_unit(st->objective));
    for (size_t k = 0; k < st->n_con; k++) {
        const eeh_study_con *c = &st->con[k];
        char lim[96] = "";
        if (c->has_min && c->has_max) snprintf(lim, sizeof lim, "[%g, %g]", c->min, c->max);
        else if (c->has_min) snprintf(lim, sizeof lim, ">= %g", c->min);
        else snprintf(lim, sizeof lim, "<= %g", c->max);
        int ok = p->ok && isfinite(p->g[k]) && (!c->has_min || p->g[k] >= c->min) && (!c->has_max || p->g[k] <= c->max);
        bprintf(md, "| %s | %.10g | %s | %s | %s |\n", c->figure, p->g[k], fig_unit(c->figure), lim, ok ? "yes" : "**no**");
    }
    bprintf(md, "\n");
}

static void md_plot(buf *md, const char *dir, const char *name, const char *title, const char *script)
{
    eeh_error e = {0};
    if (study_plot(dir, name, script, &e) == EEH_OK)
        bprintf(md, "![%s](%s)\n\n", title, name);
    else
        bprintf(md, "(%s: %s)\n\n", title, e.msg);
}

/* ---- optimize ---- */

eeh_status study_report_optimize(const eeh_study *st, const eeh_study_options *o, const eeh_study_result *r,
                                 const study_slice *slices, const char *const *start_results, eeh_error *err)
{
    const char *dir = o->out_dir;
    eeh_status s;
    json_t *root = common(st, r, "optimize");
    json_object_set_new(root, "found", json_boolean(r->found));
    json_object_set_new(root, "optimum", point_json(st, &r->best));
    json_t *sr = json_array();
    for (size_t k = 0; start_results && start_results[k]; k++) json_array_append_new(sr, json_string(start_results[k]));
    json_object_set_new(root, "starts_detail", sr);
    json_t *h = json_array();
    double best = NAN;
    for (size_t j = 0; j < r->n_all; j++) {
        const eeh_study_point *p = &r->all[j];
        if (p->feasible && (isnan(best) || study_F(st, p->f) < study_F(st, best))) best = p->f;
        json_t *row = json_array();
        json_array_append_new(row, json_integer(p->seq));
        json_array_append_new(row, jreal(p->ok ? p->f : NAN));
        json_array_append_new(row, jreal(best));
        json_array_append_new(h, row);
    }
    json_object_set_new(root, "history", h);
    if (r->confirmed) {
        json_t *c = json_object();
        json_object_set_new(c, "coupling", json_string("two_way"));
        json_object_set_new(c, "search_coupling", json_string("one_way"));
        json_object_set_new(c, "search_optimum", point_json(st, &r->search_best));
        json_object_set_new(c, "two_way_at_search_optimum", point_json(st, &r->confirm_start));
        json_t *mv = json_object();
        for (size_t i = 0; i < st->n_var; i++) {
            double a = r->search_best.x[i];
            json_object_set_new(mv, st->var[i].key, jreal(a != 0 ? (r->best.x[i] - a) / fabs(a) : r->best.x[i] - a));
        }
        json_object_set_new(c, "moved_rel", mv);
        json_object_set_new(c, "simulated", json_integer(r->confirm_counts.simulated));
        json_object_set_new(c, "resumed", json_integer(r->confirm_counts.resumed));
        json_object_set_new(c, "wall_time", json_real(r->confirm_time));
        json_object_set_new(root, "confirmation", c);
    }
    if ((s = jwrite(root, dir, "report.json", err))) return s;

    buf csv = {0}, dat = {0}, md = {0}, gp = {0};
    history(st, r, &csv, &dat);
    if ((s = bwrite(&csv, dir, "history.csv", err))) {
        free(dat.s);
        return s;
    }
    md_header(&md, st, r, "Optimum");
    if (!r->found) bprintf(&md, "No evaluation succeeded.\n\n");
    if (r->found && !r->best.feasible) bprintf(&md, "**The best point found violates a constraint.**\n\n");
    md_point(&md, st, &r->best);
    if (r->confirmed) {
        bprintf(&md, "## Two-way confirmation\n\n");
        bprintf(&md, "The search ran one-way (the fast path); the optimum above is a two-way polish from its optimum "
                     "(%ld simulations, %.3f s).\n\n", r->confirm_counts.simulated, r->confirm_time);
        bprintf(&md, "| design | %s", st->objective);
        for (size_t i = 0; i < st->n_var; i++) bprintf(&md, " | %s", st->var[i].key);
        bprintf(&md, " |\n|---|---");
        for (size_t i = 0; i < st->n_var; i++) bprintf(&md, "|---");
        bprintf(&md, "|\n");
        const eeh_study_point *rows[3] = {&r->search_best, &r->confirm_start, &r->best};
        const char *names[3] = {"one-way optimum, one-way value", "one-way optimum, two-way value", "two-way optimum"};
        for (int k = 0; k < 3; k++) {
            bprintf(&md, "| %s | %.8g", names[k], rows[k]->f);
            for (size_t i = 0; i < st->n_var; i++) bprintf(&md, " | %.8g", rows[k]->x[i]);
            bprintf(&md, " |\n");
        }
        bprintf(&md, "\n");
    }
    bprintf(&md, "## Starts\n\n");
    for (size_t k = 0; start_results && start_results[k]; k++) bprintf(&md, "- %s\n", start_results[k]);
    bprintf(&md, "\n## Plots\n\n");
    bprintf(&gp, "set title 'convergence: %s'\nset xlabel 'evaluation'\nset ylabel '%s'\nset key bottom right\n",
            st->name, st->objective);
    bprintf(&gp, "$d << EOD\n%sEOD\nplot $d using 1:2 with points pt 7 ps 0.5 title 'evaluated', "
                 "$d using 1:3 with steps lw 2 title 'best so far'\n",
            dat.s ? dat.s : "");
    free(dat.s);
    if (r->n_all) md_plot(&md, dir, "convergence.png", "convergence", gp.s);
    free(gp.s);
    for (size_t i = 0; slices && i < st->n_var; i++) {
        if (!slices[i].n) continue;
        buf g = {0};
        char name[128];
        snprintf(name, sizeof name, "slice-%zu.png", i + 1);
        bprintf(&g, "set title '%s along %s through the %soptimum'\nset xlabel '%s [%s]'\nset ylabel '%s [%s]'\n%s",
                st->objective, st->var[i].key, r->confirmed ? "search (one-way) " : "", st->var[i].key, unit_of(st->var[i].key), st->objective,
                fig_unit(st->objective), st->var[i].log_scale ? "set logscale x\n" : "");
        bprintf(&g, "$d << EOD\n");
        for (size_t j = 0; j < slices[i].n; j++) bprintf(&g, "%.17g %.17g\n", slices[i].x[j], slices[i].f[j]);
        bprintf(&g, "EOD\n$o << EOD\n%.17g %.17g\nEOD\nplot $d with linespoints title '%s', $o with points pt 7 ps 2 "
                    "title 'optimum'\n",
                (r->confirmed ? &r->search_best : &r->best)->x[i], (r->confirmed ? &r->search_best : &r->best)->f,
                st->objective);
        md_plot(&md, dir, name, name, g.s);
        free(g.s);
    }
    return bwrite(&md, dir, "report.md", err);
}

/* ---- scan ---- */

eeh_status study_report_scan(const eeh_study *st, const eeh_study_options *o, const eeh_study_result *r, eeh_error *err)
{
    const char *dir = o->out_dir;
    eeh_status s;
    json_t *root = common(st, r, "scan");
    json_object_set_new(root, "method", json_string(st->scan_method == EEH_SCAN_GRID ? "grid" : "lhs"));
    json_object_set_new(root, "points", json_integer((json_int_t)r->n_points));
    json_object_set_new(root, "found", json_boolean(r->found));
    json_object_set_new(root, "best", point_json(st, &r->best));
    if ((s = jwrite(root, dir, "scan.json", err))) return s;

    buf csv = {0}, md = {0};
    bprintf(&csv, "status");
    for (size_t i = 0; i < st->n_var; i++) bprintf(&csv, ",%s", st->var[i].key);
    bprintf(&csv, ",%s", st->objective);
    for (size_t k = 0; k < st->n_con; k++) bprintf(&csv, ",%s", st->con[k].figure);
    bprintf(&csv, "\n");
    for (size_t j = 0; j < r->n_points; j++) {
        const eeh_study_point *p = &r->points[j];
        bprintf(&csv, "%s", p->ok ? (p->feasible ? "ok" : "infeasible") : "failed");
        for (size_t i = 0; i < st->n_var; i++) bprintf(&csv, ",%.17g", p->x[i]);
        bprintf(&csv, ",%.17g", p->f);
        for (size_t k = 0; k < st->n_con; k++) bprintf(&csv, ",%.17g", p->g[k]);
        bprintf(&csv, "\n");
    }
    if ((s = bwrite(&csv, dir, "scan.csv", err))) return s;

    md_header(&md, st, r, "Scan");
    bprintf(&md, "%s, %zu designs; table: `scan.csv`.\n\nBest design of the scan:\n\n",
            st->scan_method == EEH_SCAN_GRID ? "Full grid" : "Latin hypercube", r->n_points);
    md_point(&md, st, &r->best);
    int grid2 = st->n_var == 2 && st->scan_method == EEH_SCAN_GRID;
    for (size_t i = 0; i < (grid2 ? 1 : st->n_var); i++) {
        buf g = {0};
        char name[64];
        snprintf(name, sizeof name, st->n_var == 1 || grid2 ? "scan.png" : "scan-%zu.png", i + 1);
        if (grid2) {
            bprintf(&g, "set title '%s'\nset xlabel '%s'\nset ylabel '%s'\nset view map\n%s%s$d << EOD\n",
                    st->objective, st->var[0].key, st->var[1].key, st->var[0].log_scale ? "set logscale x\n" : "",
                    st->var[1].log_scale ? "set logscale y\n" : "");
            for (size_t j = 0; j < r->n_points; j++) {
                const eeh_study_point *p = &r->points[j];
                bprintf(&g, "%.17g %.17g %.17g\n", p->x[0], p->x[1], p->ok ? p->f : NAN);
                if ((j + 1) % (size_t)st->scan_points == 0) bprintf(&g, "\n");
            }
            bprintf(&g, "EOD\nsplot $d using 1:2:3 with pm3d title ''\n");
        } else {
            bprintf(&g, "set title '%s along %s'\nset xlabel '%s [%s]'\nset ylabel '%s [%s]'\n%s$d << EOD\n",
                    st->objective, st->var[i].key, st->var[i].key, unit_of(st->var[i].key), st->objective,
                    fig_unit(st->objective), st->var[i].log_scale ? "set logscale x\n" : "");
            for (size_t j = 0; j < r->n_points; j++)
                bprintf(&g, "%.17g %.17g\n", r->points[j].x[i], r->points[j].ok ? r->points[j].f : NAN);
            bprintf(&g, "EOD\nplot $d with %s title ''\n", st->n_var == 1 ? "linespoints pt 7 ps 0.5" : "points pt 7 ps 0.5");
        }
        md_plot(&md, dir, name, name, g.s);
        free(g.s);
    }
    return bwrite(&md, dir, "scan.md", err);
}

/* ---- pareto ---- */

eeh_status study_report_pareto(const eeh_study *st, const eeh_study_options *o, const eeh_study_result *r,
                               eeh_error *err)
{
    const char *dir = o->out_dir;
    eeh_status s;
    json_t *root = common(st, r, "pareto");
    json_object_set_new(root, "objective2", json_string(st->objective2));
    json_object_set_new(root, "sense2", json_string(st->maximize2 ? "maximize" : "minimize"));
    json_object_set_new(root, "dominated_removed", json_integer(r->pareto_dominated));
    json_t *front = json_array();
    for (size_t j = 0; j < r->n_points; j++) {
        json_t *p = point_json(st, &r->points[j]);
        json_object_set_new(p, "objective2", jreal(r->points[j].g[st->n_con]));
        json_array_append_new(front, p);
    }
    json_object_set_new(root, "front", front);
    if ((s = jwrite(root, dir, "pareto.json", err))) return s;

    buf csv = {0}, md = {0}, g = {0};
    for (size_t i = 0; i < st->n_var; i++) bprintf(&csv, "%s,", st->var[i].key);
    bprintf(&csv, "%s,%s\n", st->objective, st->objective2);
    for (size_t j = 0; j < r->n_points; j++) {
        for (size_t i = 0; i < st->n_var; i++) bprintf(&csv, "%.17g,", r->points[j].x[i]);
        bprintf(&csv, "%.17g,%.17g\n", r->points[j].f, r->points[j].g[st->n_con]);
    }
    if ((s = bwrite(&csv, dir, "pareto.csv", err))) return s;
    md_header(&md, st, r, "Pareto front");
    bprintf(&md, "%s (%s) against %s (%s): %zu non-dominated points, %ld candidates removed as dominated; table: "
                 "`pareto.csv`.\n\n",
            st->objective, st->maximize ? "max" : "min", st->objective2, st->maximize2 ? "max" : "min", r->n_points,
            r->pareto_dominated);
    bprintf(&g, "set title 'Pareto front'\nset xlabel '%s [%s]'\nset ylabel '%s [%s]'\n$a << EOD\n", st->objective,
            fig_unit(st->objective), st->objective2, fig_unit(st->objective2));
    for (size_t j = 0; j < r->n_all; j++)
        if (r->all[j].feasible) bprintf(&g, "%.17g %.17g\n", r->all[j].f, r->all[j].g[st->n_con]);
    bprintf(&g, "EOD\n$f << EOD\n");
    for (size_t j = 0; j < r->n_points; j++) bprintf(&g, "%.17g %.17g\n", r->points[j].f, r->points[j].g[st->n_con]);
    bprintf(&g, "EOD\nplot $a with points pt 7 ps 0.3 lc rgb 'gray' title 'evaluated', $f with linespoints pt 7 lw 2 "
                "title 'front'\n");
    md_plot(&md, dir, "pareto.png", "Pareto front", g.s);
    free(g.s);
    return bwrite(&md, dir, "pareto.md", err);
}
