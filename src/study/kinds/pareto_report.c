/* pareto_report.c: the report of `eeh pareto` (report.c: the writer every study report shares). */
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
static const study_rep_kind rep_kind = {"pareto", 0, 1};

/* ---- pareto ---- */

static json_t *pareto_json(const eeh_study *st, const eeh_study_result *r)
{
    json_t *root = study_rep_common(st, r, &rep_kind);
    json_object_set_new(root, "objective2", json_string(st->objective2));
    json_object_set_new(root, "sense2", json_string(st->maximize2 ? "maximize" : "minimize"));
    json_object_set_new(root, "dominated_removed", json_integer(r->pareto_dominated));
    json_t *front = json_array();
    for (size_t j = 0; j < r->n_points; j++) {
        json_t *p = study_rep_point_json(st, &r->points[j], 0);
        json_object_set_new(p, "objective2", eeh_json_number(r->points[j].g[st->n_con]));
        json_array_append_new(front, p);
    }
    json_object_set_new(root, "front", front);
    if (st->n_scen) json_object_set_new(root, "scenarios", study_rep_scen_json(st, r));
    return root;
}

/* Every feasible evaluated design (grey cloud) and the front, in the plane
 * of the two objectives. */
static void pareto_plot(study_rep *rp, FILE *md, const eeh_study *st, const eeh_study_result *r)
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
    study_rep_plot_name(rp, name, sizeof name, "pareto");
    study_rep_lines(rp, md, name, "Pareto front", &sty, sr, n);
    free(a);
}

eeh_status study_report_pareto(const eeh_study *st, const eeh_study_options *o, const eeh_study_result *r,
                               eeh_error *err)
{
    study_rep rp = {.dir = o->out_dir, .ext = study_rep_plot_ext(o), .paper = o->plot_paper, .err = err};
    FILE *csv, *md;
    eeh_commit_begin(&rp.g);
    eeh_status s = study_rep_json(&rp, "pareto.json", study_rep_with_sets(pareto_json(st, r), o));
    if (!s && !(s = study_rep_open(&rp, "pareto.csv", &csv))) {
        for (size_t i = 0; i < st->n_var; i++) fprintf(csv, "%s,", st->var[i].key);
        fprintf(csv, "%s,%s\n", st->objective, st->objective2);
        for (size_t j = 0; j < r->n_points; j++) {
            for (size_t i = 0; i < st->n_var; i++) fprintf(csv, "%.17g,", r->points[j].x[i]);
            fprintf(csv, "%.17g,%.17g\n", r->points[j].f, r->points[j].g[st->n_con]);
        }
    }
    if (!s) s = study_rep_open(&rp, "pareto.md", &md);
    if (s) return study_rep_end(&rp, s);
    study_rep_md_header(md, st, r, "Pareto front", &rep_kind);
    fprintf(md, "%s (%s) against %s (%s): %zu non-dominated points, %ld candidates removed as dominated; table: "
                "`pareto.csv`.\n\n",
            st->objective, st->maximize ? "max" : "min", st->objective2, st->maximize2 ? "max" : "min", r->n_points,
            r->pareto_dominated);
    pareto_plot(&rp, md, st, r);
    return study_rep_end(&rp, EEH_OK);
}
