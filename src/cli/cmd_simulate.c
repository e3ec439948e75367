/* cmd_simulate.c: `eeh simulate` — one run of the model: trace.csv,
 * summary.json (and plots) in the output directory, a short table on
 * stdout. All files of a run are committed together, or none. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "cli/cli.h"
#include "eeh/evaluate.h"
#include "eeh/io.h"
#include "eeh/report.h"
#include "report/json.h"
#include "eeh/sim.h"

const char eeh_usage_simulate[] =
    "usage: eeh simulate [PROBLEM] [--set SECTION.KEY=VALUE]... [--out DIR]\n"
    "                    [--json FILE|-] [--plot] [--quiet]\n\n"
    "Runs the simulation the problem describes and writes\n"
    "  DIR/trace.csv     recorded channels, header \"name [unit]\"\n"
    "  DIR/summary.json  summary figures, their units, and every parameter\n"
    "and prints the summary figures. Nothing is written if anything fails.\n\n"
    "  PROBLEM      problem file (default: the built-in default problem)\n"
    "  --set K=V    override a parameter (repeatable, applied in order; see `eeh keys`)\n"
    "  --out DIR    output directory (default: results/<problem name>/simulate)\n"
    "  --json F     also write the summary JSON to F; '-' = print it on stdout\n"
    "               instead of the table\n"
    "  --plot       also write DIR/rail_velocity.png and DIR/wheel_rail_forces.png;\n"
    "               with a lever: DIR/fig8_velocities.png (rail vs far-end velocity,\n"
    "               paper Fig. 8) and, two-way, DIR/fig12_wheel_rail_force.png and\n"
    "               DIR/fig12_rail_acceleration.png (with and without the EEH,\n"
    "               paper Fig. 12). Each PNG comes with its .dat and .gp (needs gnuplot)\n"
    "  --quiet      print nothing on success but warnings\n\n"
    "A run that lost wheel-rail contact in its evaluation window exits 0 with\n"
    "\"valid\": false and its \"warnings\" in summary.json, and one line\n"
    "\"eeh: warning: ...\" per warning on stderr.\n";

typedef struct sim_opts {
    eeh_cli_problem po;
    const char *out, *json;
    int plot, quiet;
} sim_opts;

/* Channels for a time-history plot: unit u and a name starting with prefix
 * (or, if none has that prefix, every channel of unit u). */
static size_t pick_channels(const eeh_trace *tr, const char *unit, const char *prefix, int *cols, size_t max)
{
    size_t n = 0;
    for (int pass = 0; pass < 2 && n == 0; pass++)
        for (size_t c = 1; c < tr->n_channels && n < max; c++)
            if (tr->units[c] && strcmp(tr->units[c], unit) == 0 &&
                (pass == 1 || (tr->names[c] && strncmp(tr->names[c], prefix, strlen(prefix)) == 0)))
                cols[n++] = (int)c;
    return n;
}

static eeh_status time_plot(eeh_commit *g, const char *path, const eeh_trace *tr, const char *title,
                            const char *ylabel, const char *unit, const char *prefix, int *n_plots, eeh_error *err)
{
    int cols[48];
    size_t n = pick_channels(tr, unit, prefix, cols, 48);
    int t = eeh_trace_channel(tr, "t");
    if (t < 0) t = 0;
    if (n == 0 || tr->n_samples == 0) return EEH_OK; /* not recorded in this kind of run: no plot */
    eeh_plot_series s[48];
    char labels[48][80];
    for (size_t k = 0; k < n; k++) {
        snprintf(labels[k], sizeof labels[k], "%s", tr->names[cols[k]]);
        s[k] = (eeh_plot_series){labels[k], tr->data + t, tr->data + cols[k], tr->n_samples, tr->n_channels};
    }
    char xl[64], yl[128];
    snprintf(xl, sizeof xl, "time [%s]", tr->units[t] ? tr->units[t] : "s");
    snprintf(yl, sizeof yl, "%s [%s]", ylabel, unit);
    eeh_plot_style st = {.title = title, .xlabel = xl, .ylabel = yl};
    eeh_status rc = eeh_plot_lines(g, path, &st, s, n, err);
    if (rc == EEH_OK) ++*n_plots;
    return rc;
}

/* One channel of each of two traces against time (with / without, or two
 * channels of one trace); skipped (EEH_OK, no plot) if a channel is missing. */
typedef struct curve {
    const eeh_trace *tr;
    const char *channel;
    const char *label;
} curve;

static eeh_status compare_plot(eeh_commit *g, const char *path, const char *title, const char *ylabel, curve a,
                               curve b, int *n_plots, eeh_error *err)
{
    const curve cv[2] = {a, b};
    eeh_plot_series s[2];
    for (int k = 0; k < 2; k++) {
        const eeh_trace *tr = cv[k].tr;
        int t = tr ? eeh_trace_channel(tr, "t") : -1, c = tr ? eeh_trace_channel(tr, cv[k].channel) : -1;
        if (t < 0 || c < 0 || tr->n_samples == 0) return EEH_OK;
        s[k] = (eeh_plot_series){cv[k].label, tr->data + t, tr->data + c, tr->n_samples, tr->n_channels};
    }
    eeh_plot_style st = {.title = title, .xlabel = "time [s]", .ylabel = ylabel};
    eeh_status rc = eeh_plot_lines(g, path, &st, s, 2, err);
    if (rc == EEH_OK) ++*n_plots;
    return rc;
}

/* path = dir/name; EEH_E_INPUT if it does not fit. */
static eeh_status join(char *path, size_t n, const char *dir, const char *name, eeh_error *err)
{
    if ((size_t)snprintf(path, n, "%s/%s", dir, name) >= n)
        return eeh_fail(err, EEH_E_INPUT, "--out %.60s...: path too long", dir);
    return EEH_OK;
}

/* Paper Fig. 8 (rail vs far-end velocity) and Fig. 12 (wheel-rail force and
 * rail acceleration with and without the EEH); each only when its channels
 * were recorded (Fig. 12 needs the no-EEH trace and the two-way run's
 * vehicle channels). */
static eeh_status eeh_figures(eeh_commit *g, const char *dir, const eeh_trace *tr, const eeh_trace *tr0, int *n_plots,
                              eeh_error *err)
{
    char path[EEH_IO_PATH_MAX];
    eeh_status st;
    if ((st = join(path, sizeof path, dir, "fig8_velocities.png", err)) ||
        (st = compare_plot(g, path, "rail velocity at the harvester vs lever far-end velocity (paper Fig. 8)",
                           "velocity [m/s]", (curve){tr, "v_rail", "rail v_rail"},
                           (curve){tr, "v_tip", "far end v_tip (rel. to coil)"}, n_plots, err)))
        return st;
    if ((st = join(path, sizeof path, dir, "fig12_wheel_rail_force.png", err)) ||
        (st = compare_plot(g, path, "wheel-rail force of the leading wheel, with and without the EEH (paper Fig. 12)",
                           "wheel-rail force F_w1 [N]", (curve){tr, "F_w1", "with EEH"},
                           (curve){tr0, "F_w1", "without EEH"}, n_plots, err)))
        return st;
    if ((st = join(path, sizeof path, dir, "fig12_rail_acceleration.png", err)) ||
        (st = compare_plot(g, path, "rail acceleration at the harvester, with and without the EEH (paper Fig. 12)",
                           "rail acceleration a_rail [m/s^2]", (curve){tr, "a_rail", "with EEH"},
                           (curve){tr0, "a_rail", "without EEH"}, n_plots, err)))
        return st;
    return EEH_OK;
}

static eeh_status write_outputs(const sim_opts *o, const char *dir, const eeh_trace *tr, const eeh_trace *tr0,
                                const json_t *doc, int *n_plots, eeh_error *err)
{
    char path[EEH_IO_PATH_MAX];
    eeh_commit g;
    FILE *fp;
    eeh_status st;
    eeh_commit_begin(&g);
    if ((st = join(path, sizeof path, dir, "trace.csv", err)) || (st = eeh_commit_open(&g, path, &fp, err)) ||
        (st = eeh_trace_write_csv(fp, tr, err)))
        goto fail;
    if ((st = join(path, sizeof path, dir, "summary.json", err)) || (st = eeh_commit_open(&g, path, &fp, err)) ||
        (st = eeh_json_write(fp, doc, err)))
        goto fail;
    if (o->json && strcmp(o->json, "-") != 0)
        if ((st = eeh_commit_open(&g, o->json, &fp, err)) || (st = eeh_json_write(fp, doc, err))) goto fail;
    if (o->plot) {
        if ((st = join(path, sizeof path, dir, "rail_velocity.png", err)) ||
            (st = time_plot(&g, path, tr, "rail velocity at the observation point", "rail velocity", "m/s",
                            "v_rail", n_plots, err)))
            goto fail;
        if ((st = join(path, sizeof path, dir, "wheel_rail_forces.png", err)) ||
            (st = time_plot(&g, path, tr, "wheel-rail contact forces", "wheel-rail force", "N", "F_w", n_plots, err)))
            goto fail;
        if ((st = eeh_figures(&g, dir, tr, tr0, n_plots, err))) goto fail;
    }
    return eeh_commit_finish(&g, err);
fail:
    eeh_commit_abort(&g);
    return st;
}

static void print_table(const eeh_problem *pb, const eeh_summary *s, const char *dir, int n_plots)
{
    size_t n;
    const eeh_summary_info *t = eeh_summary_table(&n);
    const eeh_param_info *integ = eeh_param_find("solver.integrator");
    char integrator[64] = "";
    if (integ) eeh_params_format(&pb->params, integ, integrator, sizeof integrator);
    printf("problem %s (%s), integrator %s", pb->name, pb->path[0] ? pb->path : "built-in", integrator);
    if (isfinite(s->window_start)) printf(", window [%.6g, %.6g] s", s->window_start, s->window_end);
    putchar('\n');
    for (size_t i = 0; i < n; i++) {
        double v = *(const double *)((const char *)s + t[i].offset);
        if (isnan(v) || strcmp(t[i].name, "window_start") == 0 || strcmp(t[i].name, "window_end") == 0) continue;
        printf("  %-18s %14.6g %-6s  %s\n", t[i].name, v, strcmp(t[i].unit, "1") ? t[i].unit : "", t[i].doc);
    }
    printf("wrote %s/trace.csv, %s/summary.json", dir, dir);
    if (n_plots) printf(" and %d plot%s", n_plots, n_plots > 1 ? "s" : "");
    putchar('\n');
}

int eeh_cmd_simulate(int argc, char **argv)
{
    sim_opts o = {0};
    for (int i = 1; i < argc; i++) {
        int r = eeh_cli_problem_arg(&o.po, "simulate", argc, argv, &i);
        if (r == 0) r = eeh_cli_value(argc, argv, &i, "--out", &o.out);
        if (r == 0) r = eeh_cli_value(argc, argv, &i, "--json", &o.json);
        if (r == 0 && eeh_cli_flag(argv[i], "--plot")) r = o.plot = 1;
        if (r == 0 && eeh_cli_flag(argv[i], "--quiet")) r = o.quiet = 1;
        if (r == 0) r = -eeh_cli_usage_error("simulate", "unknown option '%s'", argv[i]);
        if (r < 0) {
            eeh_cli_problem_free(&o.po);
            return EEH_EXIT_INPUT;
        }
    }
    if ((o.out && !o.out[0]) || (o.json && !o.json[0])) {
        eeh_cli_problem_free(&o.po);
        return eeh_cli_usage_error("simulate", "empty file name");
    }
    eeh_problem pb;
    eeh_error err = {0};
    eeh_status st = eeh_cli_problem_load(&o.po, &pb, &err);
    eeh_cli_problem_free(&o.po);
    if (st) {
        eeh_problem_free(&pb);
        return eeh_cli_error(&err);
    }
    char dir[EEH_IO_PATH_MAX];
    if (o.out) snprintf(dir, sizeof dir, "%s", o.out);
    else snprintf(dir, sizeof dir, "results/%s/simulate", pb.name);

    /* eeh_evaluate = eeh_run plus the companion runs (PAF reference,
     * no-EEH run) that fill the harvester part of the summary. */
    eeh_trace tr = {0}, tr0 = {0};
    eeh_summary s;
    eeh_summary_clear(&s);
    eeh_evaluator *ev = NULL;
    int show_progress = 0;
    eeh_cli_progress prog = {0};
    st = eeh_cli_plan("simulate", &pb.params, o.quiet, &show_progress, &err);
    if (st == EEH_OK) st = eeh_evaluator_create(&ev, &err);
    if (st == EEH_OK && show_progress) eeh_evaluator_set_progress(ev, eeh_cli_progress_draw, &prog);
    if (st == EEH_OK) st = eeh_evaluate_traces(ev, &pb.params, &tr, o.plot ? &tr0 : NULL, &s, &err);
    eeh_cli_progress_end(&prog);
    eeh_evaluator_destroy(ev);
    json_t *doc = NULL;
    if (st == EEH_OK) {
        eeh_report_info info = {pb.name, pb.path};
        doc = eeh_summary_json(&pb.params, &s, &info);
        if (!doc) st = eeh_fail(&err, EEH_E_NOMEM, "out of memory building the summary");
    }
    int n_plots = 0;
    if (st == EEH_OK) st = write_outputs(&o, dir, &tr, &tr0, doc, &n_plots, &err);
    int code = EEH_EXIT_OK;
    if (st) code = eeh_cli_error(&err);
    else if (o.json && strcmp(o.json, "-") == 0) {
        if (eeh_json_write(stdout, doc, &err) || fflush(stdout)) code = EEH_EXIT_RUNTIME;
    } else if (!o.quiet) {
        print_table(&pb, &s, dir, n_plots);
    }
    if (!st) eeh_cli_warnings(&s);
    json_decref(doc);
    eeh_trace_free(&tr);
    eeh_trace_free(&tr0);
    eeh_problem_free(&pb);
    return code;
}
