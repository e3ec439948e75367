/* eeh/report.h: what eeh writes — trace CSV, Markdown tables and plots.
 *
 * The CSV writer is a pure function of the results (no file system);
 * callers write it with the atomic helpers of eeh/io.h. The plot functions
 * are the project's ONE place that talks to gnuplot. The JSON documents
 * (summary, modes) are built with jansson inside the library
 * (src/report/json.h, not installed: public headers include no third-party
 * header); programs get them as text through eeh/api.h. */
#ifndef EEH_REPORT_H
#define EEH_REPORT_H

#include <stddef.h>
#include <stdio.h>
#include "eeh/io.h"
#include "eeh/modes.h"
#include "eeh/params.h"
#include "eeh/sim.h"
#include "eeh/status.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Trace as CSV: header "name [unit],..." then one row per sample, %.9g. */
eeh_status eeh_trace_write_csv(FILE *fp, const eeh_trace *tr, eeh_error *err);
/* The per-harvester figures of an array (s->n_eeh rows) as CSV: columns
 * eeh (1..n), x [m] (offset from the observation point), power_mean [W],
 * energy [J], paf [1], stroke [m], tip_vel_rms [m/s], ref_vel_rms [m/s];
 * %.9g, empty = not applicable. */
eeh_status eeh_harvesters_write_csv(FILE *fp, const eeh_summary *s, eeh_error *err);

/* --- labels: words and units from the registry and the summary table --- */

/* A unit as a reader writes it: "N m^2" -> "N·m²", "m/s^2" -> "m/s²" (UTF-8). */
void eeh_unit_pretty(const char *unit, char *buf, size_t n);
/* "words [unit]" of a registry key ("lever bending stiffness E_l I_l
 * [N·m²]") or a summary figure ("power amplification factor"): the first
 * clause of its doc, the unit pretty (none when dimensionless). An unknown
 * name gives the name itself. */
void eeh_label_key(const char *key, char *buf, size_t n);
void eeh_label_figure(const char *figure, char *buf, size_t n);

/* --- plots (gnuplot) ---
 * A plot PATH.png (PATH.svg, PATH.pdf when the name ends so) is made from
 * two files written next to it, PATH.dat (data) and PATH.gp (the gnuplot
 * script; `gnuplot PATH.gp` in that directory redraws the plot). If g is
 * not NULL the three files join that commit group, else they are committed
 * on their own. If gnuplot is not installed the error says so (EEH_E_IO);
 * callers may treat plots as optional. */

/* How one series of a line plot is drawn. */
typedef enum eeh_plot_draw {
    EEH_DRAW_DEFAULT = 0,  /* the plot's style: lines, or lines with markers if style->points */
    EEH_DRAW_LINES,        /* lines only */
    EEH_DRAW_POINTS,       /* small markers only (a cloud of evaluated designs) */
    EEH_DRAW_LINESPOINTS,  /* lines with markers */
    EEH_DRAW_STEPS,        /* a staircase (a running best) */
    EEH_DRAW_MARKER        /* large markers only (a highlighted design) */
} eeh_plot_draw;

typedef struct eeh_plot_series {
    const char *label;  /* legend entry ("" = none) */
    const double *x, *y;
    size_t n;           /* points */
    size_t stride;      /* distance between consecutive x (and y) values in doubles; 0 = 1 */
} eeh_plot_series;

typedef struct eeh_plot_style {
    const char *title;   /* or NULL */
    const char *xlabel;  /* with the unit, e.g. "time [s]" */
    const char *ylabel;
    const char *zlabel;  /* surface plots: colour bar label */
    int logx, logy;      /* 1 = logarithmic axis */
    int points;          /* 1 = lines with point markers */
    const eeh_plot_draw *draw; /* line plots: how each series is drawn (n_series entries); NULL = all default */
    int has_ref;         /* 1 = draw the horizontal line y = yref */
    double yref;
    const char *ref_label;
    size_t lower_panel;  /* line plots: > 0 = the last lower_panel series go to a second panel below,
                            on the same x axis (e.g. a difference), with y label ylabel2 */
    const char *ylabel2;
    int has_xband;       /* 1 = shade xband0 <= x <= xband1 (e.g. the evaluation window), named xband_label in the legend */
    double xband0, xband1;
    const char *xband_label;
    int paper;           /* 1 = `--style paper`: one journal column (3.5 in), 8 pt, black/grey dashed lines; 0 = screen */
} eeh_plot_style;

/* Every plot: gnuplot's enhanced text (a symbol's subscript in a label,
 * E_l I_l, is drawn as one: E_{l} I_{l}; other underscores stay), each
 * linear axis whose label ends in "[UNIT]" of a plain SI unit (N, m, s, W,
 * J, V, A, Hz, Pa first) in the SI prefix that puts its largest value in
 * [1, 1000) (kN, mm, ms; the .dat keeps SI), a log axis spanning a decade
 * with 10^n tic labels, the legend above the plot, and no title drawn (it
 * is the report's caption and a comment of the .gp). */

/* 1 if fmt is a plot format eeh writes: "png", "svg" or "pdf". */
int eeh_plot_format_ok(const char *fmt);
/* 1 if gnuplot, which draws every plot, is an executable in PATH (as
 * execlp finds it). Without it every command leaves its plots out, writes
 * everything else and says so once (README, "Plots"). */
int eeh_plot_gnuplot_found(void);

/* Several series y(x) as lines. The legend sits below the plot; a log axis
 * is fitted to the data (not widened to whole decades). */
eeh_status eeh_plot_lines(eeh_commit *g, const char *path, const eeh_plot_style *style,
                          const eeh_plot_series *series, size_t n_series, eeh_error *err);
/* A 2-D map z(x_i, y_j) as a heatmap (scan results): z[j * nx + i];
 * NAN = no value (left blank). Grids need not be uniform. */
eeh_status eeh_plot_surface(eeh_commit *g, const char *path, const eeh_plot_style *style, const double *x,
                            size_t nx, const double *y, size_t ny, const double *z, eeh_error *err);

#ifdef __cplusplus
}
#endif
#endif
