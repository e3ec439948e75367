/* optimize_report.c: the report of `eeh optimize` (report.c: the writer every study report shares). */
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
static const study_rep_kind rep_kind = {"optimize", 0, 0};

/* ---- optimize ---- */

static json_t *optimize_json(const eeh_study *st, const eeh_study_result *r, const char *const *start_results)
{
    json_t *root = study_rep_common(st, r, &rep_kind);
    json_object_set_new(root, "found", json_boolean(r->found));
    json_object_set_new(root, "optimum", study_rep_point_json(st, &r->best, 1));
    json_t *sr = json_array();
    for (size_t k = 0; start_results && start_results[k]; k++) json_array_append_new(sr, json_string(start_results[k]));
    json_object_set_new(root, "starts_detail", sr);
    json_t *h = json_array();
    double best = NAN;
    for (size_t j = 0; j < r->n_all; j++) {
        const eeh_study_point *p = &r->all[j];
        if (!study_rep_in_search(r, p)) continue; /* the slices are in history.csv */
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
        json_object_set_new(c, "search_optimum", study_rep_point_json(st, &r->search_best, 1));
        json_object_set_new(c, "two_way_at_search_optimum", study_rep_point_json(st, &r->confirm_start, 0));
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
    if (st->n_scen) json_object_set_new(root, "scenarios", study_rep_scen_json(st, r));
    return root;
}

static void optimize_md(study_rep *rp, FILE *md, const eeh_study *st, const eeh_study_result *r,
                        const char *const *start_results)
{
    study_rep_md_header(md, st, r, "Optimum", &rep_kind);
    if (st->n_scen) study_rep_scen_md(rp, md, st, r);
    if (!r->found) fprintf(md, "No evaluation succeeded.\n\n");
    if (r->found && !r->best.feasible) fprintf(md, "**The best point found violates a constraint.**\n\n");
    study_rep_md_point(md, st, &r->best);
    if (r->found) {
        fprintf(md, "## Every figure at the optimum\n\n");
        study_rep_md_figures(md, &r->best);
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
    study_rep rp = {.dir = o->out_dir, .ext = study_rep_plot_ext(o), .paper = o->plot_paper, .err = err};
    FILE *csv, *md;
    double *conv = NULL;
    size_t n_conv = 0;
    eeh_commit_begin(&rp.g);
    eeh_status s = study_rep_json(&rp, "report.json", study_rep_with_sets(optimize_json(st, r, start_results), o));
    if (!s) s = study_rep_open(&rp, "history.csv", &csv);
    if (!s) {
        study_rep_history(csv, st, r, &conv, &n_conv);
        if (!conv) s = eeh_fail(err, EEH_E_NOMEM, "out of memory");
    }
    if (!s) s = study_rep_open(&rp, "report.md", &md);
    if (s) {
        free(conv);
        return study_rep_end(&rp, s);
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
        study_rep_plot_name(&rp, name, sizeof name, "convergence");
        study_rep_lines(&rp, md, name, "convergence", &sty, sr, r->found && n_conv ? 3 : 2);
    }
    free(conv);
    const eeh_study_point *opt = r->confirmed ? &r->search_best : &r->best;
    for (size_t i = 0; slices && i < st->n_var; i++) {
        if (!slices[i].n) continue;
        char stem[32], vw[160];
        snprintf(stem, sizeof stem, "slice-%zu", i + 1);
        study_rep_plot_name(&rp, name, sizeof name, stem);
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
        study_rep_lines(&rp, md, name, title, &sty, sr, r->confirmed ? 3 : 2);
    }
    return study_rep_end(&rp, EEH_OK);
}

