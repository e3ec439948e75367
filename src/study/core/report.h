/* study/core/report.h: the writer every study report shares (report.c, not
 * public): one commit group per report, the JSON and Markdown parts common
 * to the reports of optimize, scan and pareto (optimize_report.c, ...). */
#ifndef EEH_STUDY_REPORT_H
#define EEH_STUDY_REPORT_H

#include <jansson.h>
#include <stdio.h>

#include "eeh/io.h"
#include "eeh/report.h"
#include "study/core/internal.h"

typedef struct study_rep {
    eeh_commit g;
    const char *dir; /* results directory */
    const char *ext; /* plot file extension: "png", "svg" or "pdf" */
    int paper;       /* plots in the paper style (eeh_plot_style.paper) */
    eeh_error *err;
} study_rep;

/* What the shared report parts need to know of a kind's report (no kind
 * is named here: the kind's report file says it). */
typedef struct study_rep_kind {
    const char *command; /* the report's "command" (the kind's name) */
    int design_list;     /* 1: a list of designs (a scan): no optimiser, status counts done / planned designs */
    int front;           /* 1: a front, not one best design: no "on a bound" in the status */
} study_rep_kind;
json_t *study_rep_common(const eeh_study *st, const eeh_study_result *r, const study_rep_kind *k);
void study_rep_history(FILE *csv, const eeh_study *st, const eeh_study_result *r, double **conv, size_t *n_conv);
int study_rep_in_search(const eeh_study_result *r, const eeh_study_point *p);
void study_rep_md_figures(FILE *md, const eeh_study_point *p);
void study_rep_md_header(FILE *md, const eeh_study *st, const eeh_study_result *r, const char *what,
                      const study_rep_kind *k);
void study_rep_md_point(FILE *md, const eeh_study *st, const eeh_study_point *p);
const char *study_rep_plot_ext(const eeh_study_options *o);
void study_rep_plot_name(const study_rep *r, char *name, size_t n, const char *stem);
json_t *study_rep_point_json(const eeh_study *st, const eeh_study_point *p, int full);
eeh_status study_rep_end(study_rep *r, eeh_status s);
eeh_status study_rep_json(study_rep *r, const char *name, json_t *root);
void study_rep_lines(study_rep *r, FILE *md, const char *name, const char *title, const eeh_plot_style *style,
                      const eeh_plot_series *series, size_t n_series);
void study_rep_surface(study_rep *r, FILE *md, const char *name, const char *title, const eeh_plot_style *style,
                        const double *x, size_t nx, const double *y, size_t ny, const double *z);
eeh_status study_rep_open(study_rep *r, const char *name, FILE **fp);
long study_rep_scan_done(const eeh_study_result *r);
json_t *study_rep_scen_json(const eeh_study *st, const eeh_study_result *r);
void study_rep_scen_md(study_rep *rp, FILE *md, const eeh_study *st, const eeh_study_result *r);
json_t *study_rep_with_sets(json_t *root, const eeh_study_options *o);

#endif
