/* scan_report.c: the report of `eeh scan` (report.c: the writer every study report shares). */
#include <jansson.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "eeh/io.h"
#include "eeh/report.h"
#include "report/json.h"
#include "study/core/internal.h"
#include "study/core/report.h"
#include "study/core/scenario.h"

/* what the shared report parts need of this kind (core/report.h) */
static const study_rep_kind rep_kind = {"scan", 1, 0};

/* ---- scan ---- */

static json_t *scan_json(const eeh_study *st, const eeh_study_result *r)
{
    json_t *root = study_rep_common(st, r, &rep_kind);
    json_object_set_new(root, "method", json_string(st->scan_method == EEH_SCAN_GRID ? "grid" : "lhs"));
    json_object_set_new(root, "points", json_integer((json_int_t)r->n_points));
    json_object_set_new(root, "found", json_boolean(r->found));
    json_object_set_new(root, "best", study_rep_point_json(st, &r->best, 1));
    if (st->n_scen) json_object_set_new(root, "scenarios", study_rep_scen_json(st, r));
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
static void scan_map(study_rep *rp, FILE *md, const eeh_study *st, const eeh_study_result *r)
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
        study_rep_plot_name(rp, name, sizeof name, "scan");
        eeh_plot_style sty = {.title = title, .xlabel = xl, .ylabel = yl, .zlabel = zl,
                              .logx = st->var[0].log_scale, .logy = st->var[1].log_scale};
        study_rep_surface(rp, md, name, title, &sty, x, P, y, P, z);
    }
    free(x), free(y), free(z);
}

/* The objective against variable i (every design of the scan), with the
 * [scan] reference line if given. */
static void scan_line(study_rep *rp, FILE *md, const eeh_study *st, const eeh_study_result *r, size_t i, int only)
{
    char name[64], stem[32], title[256], xl[160], yl[160];
    snprintf(stem, sizeof stem, only ? "scan" : "scan-%zu", i + 1);
    study_rep_plot_name(rp, name, sizeof name, stem);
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
    study_rep_lines(rp, md, name, title, &sty, &sr, 1);
    free(xy);
}

eeh_status study_report_scan(const eeh_study *st, const eeh_study_options *o, const eeh_study_result *r, eeh_error *err)
{
    study_rep rp = {.dir = o->out_dir, .ext = study_rep_plot_ext(o), .paper = o->plot_paper, .err = err};
    FILE *csv, *md;
    eeh_commit_begin(&rp.g);
    eeh_status s = study_rep_json(&rp, "scan.json", study_rep_with_sets(scan_json(st, r), o));
    if (!s && !(s = study_rep_open(&rp, "scan.csv", &csv))) scan_csv(csv, st, r);
    if (!s) s = study_rep_open(&rp, "scan.md", &md);
    if (s) return study_rep_end(&rp, s);
    study_rep_md_header(md, st, r, "Scan", &rep_kind);
    fprintf(md, "%s, %ld of %ld designs evaluated%s; table: `scan.csv`.\n\nBest design of the scan:\n\n",
            st->scan_method == EEH_SCAN_GRID ? "Full grid" : "Latin hypercube", study_rep_scan_done(r), r->planned,
            r->interrupted ? " (**interrupted**; continue with --resume)" : "");
    study_rep_md_point(md, st, &r->best);
    if (r->found) {
        fprintf(md, "Every figure at the best design:\n\n");
        study_rep_md_figures(md, &r->best);
    }
    if (st->n_scen) study_rep_scen_md(&rp, md, st, r);
    if (st->n_var == 2 && st->scan_method == EEH_SCAN_GRID) scan_map(&rp, md, st, r);
    else
        for (size_t i = 0; i < st->n_var; i++) scan_line(&rp, md, st, r, i, st->n_var == 1);
    return study_rep_end(&rp, EEH_OK);
}

