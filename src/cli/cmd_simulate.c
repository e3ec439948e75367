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
    "                    [--json FILE|-] [--plot] [--format png|svg|pdf]\n"
    "                    [--style paper|screen] [--quiet|-q]\n\n"
    "Runs the simulation the problem describes and writes\n"
    "  DIR/trace.csv     recorded channels, header \"name [unit]\"\n"
    "  DIR/summary.json  summary figures, their units, and every parameter\n"
    "and prints the summary figures. Nothing is written if anything fails.\n\n"
    "  PROBLEM      problem file (default: the built-in default problem)\n"
    "  --set K=V    override a parameter (repeatable, applied in order; see\n"
    "               `eeh keys`)\n"
    "  --out DIR    output directory (default: out/<problem name>/simulate);\n"
    "               also --out=DIR, like every option with a value\n"
    "  --json F     also write the summary JSON to F; '-' = print it on stdout\n"
    "               instead of the table\n"
    "  --plot       also write DIR/rail_velocity.png and DIR/wheel_rail_forces.png\n"
    "               (the evaluation window shaded; a train: the lead car's wheels and\n"
    "               the max and min over all wheels); with a lever:\n"
    "               DIR/fig8_velocities.png\n"
    "               (rail vs far-end velocity, paper Fig. 8) and, two-way,\n"
    "               DIR/fig12_wheel_rail_force.png and\n"
    "               DIR/fig12_rail_acceleration.png\n"
    "               (with and without the EEH, and their difference below; paper\n"
    "               Fig. 12). Each plot comes with its .dat and .gp (needs gnuplot)\n"
    "  --format F   plot format: png (default), svg or pdf\n"
    "  --style S    paper: plots for a paper (one journal column, 3.5 in; 8 pt;\n"
    "               greyscale-safe lines; best with --format pdf or svg); screen:\n"
    "               default\n"
    "  --quiet, -q  print nothing on success but warnings\n\n"
    "A run that lost wheel-rail contact in its evaluation window exits 0 with\n"
    "\"valid\": false and its \"warnings\" in summary.json, and one line\n"
    "\"eeh: warning: ...\" per warning on stderr.\n";

typedef struct sim_opts {
    eeh_cli_problem po;
    const char *out, *json;
    const char *format; /* plot format: png (default), svg, pdf */
    int plot, quiet, paper;
} sim_opts;

/* What every plot of the run shares: the commit group, the directory, the
 * file format and the evaluation window (shaded on every time plot). */
typedef struct plot_ctx {
    eeh_commit *g;
    const char *dir, *ext;
    double w0, w1; /* s, evaluation window (NAN = none) */
    int n_plots;
    int paper;     /* --style paper */
} plot_ctx;

/* The run's part of every time plot's style: the window band, the paper style. */
static void window_band(const plot_ctx *pc, eeh_plot_style *st)
{
    st->paper = pc->paper;
    if (!isfinite(pc->w0) || !isfinite(pc->w1)) return;
    st->has_xband = 1;
    st->xband0 = pc->w0, st->xband1 = pc->w1;
    st->xband_label = "evaluation window";
}

/* Channels for a time-history plot: unit u and a name starting with prefix
 * (or, if none has that prefix, every channel of unit u). */
static size_t pick_channels(const eeh_trace *tr, const char *unit, const char *prefix, int *cols, size_t max)
{
    size_t n = 0;
    for (int pass = 0; pass < 2 && n == 0; pass++)
        for (size_t c = 1; c < tr->n_channels && n < max; c++)
            if (tr->units[c] && strcmp(tr->units[c], unit) == 0 &&
                (pass == 1 || (tr->names[c] && strncmp(tr->names[c], prefix, strlen(prefix)) == 0 &&
                               tr->names[c][strlen(prefix)] != '_'))) /* not harvester k's NAME_k */
                cols[n++] = (int)c;
    return n;
}

/* path = dir/stem.ext; EEH_E_INPUT if it does not fit. */
static eeh_status plot_path(char *path, size_t n, const plot_ctx *pc, const char *stem, eeh_error *err)
{
    if ((size_t)snprintf(path, n, "%s/%s.%s", pc->dir, stem, pc->ext) >= n)
        return eeh_fail(err, EEH_E_INPUT, "--out %.60s...: path too long", pc->dir);
    return EEH_OK;
}

/* A legend entry for a recorded channel: "wheel 1" for F_w1, else the name. */
static void channel_label(char *buf, size_t n, const char *name)
{
    if (name && !strncmp(name, "F_w", 3) && name[3]) snprintf(buf, n, "wheel %s", name + 3);
    else snprintf(buf, n, "%s", name ? name : "");
}

static eeh_status time_plot(const plot_ctx *pc, const char *stem, const eeh_trace *tr, const char *title,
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
        channel_label(labels[k], sizeof labels[k], tr->names[cols[k]]);
        s[k] = (eeh_plot_series){n > 1 ? labels[k] : "", tr->data + t, tr->data + cols[k], tr->n_samples,
                                 tr->n_channels};
    }
    char xl[64], yl[128], u[32], path[EEH_IO_PATH_MAX];
    eeh_unit_pretty(unit, u, sizeof u);
    snprintf(xl, sizeof xl, "time [%s]", tr->units[t] ? tr->units[t] : "s");
    snprintf(yl, sizeof yl, "%s [%s]", ylabel, u);
    eeh_plot_style st = {.title = title, .xlabel = xl, .ylabel = yl};
    window_band(pc, &st);
    eeh_status rc = plot_path(path, sizeof path, pc, stem, err);
    if (rc == EEH_OK) rc = eeh_plot_lines(pc->g, path, &st, s, n, err);
    if (rc == EEH_OK) ++*n_plots;
    return rc;
}

/* The wheel-rail forces: every wheel of one car; for a train (cars > 1) the
 * lead car's wheels and the envelope of the whole train (the max and the
 * min over all its wheels at each instant) instead of every wheel, so the
 * plot has per car + 2 curves whatever the train's length (8 cars drew 32
 * curves, ~20 MB of .dat). */
static eeh_status wheel_plot(plot_ctx *pc, const eeh_trace *tr, int cars, eeh_error *err)
{
    if (cars <= 1)
        return time_plot(pc, "wheel_rail_forces", tr, "wheel-rail contact forces", "wheel-rail force", "N", "F_w",
                         &pc->n_plots, err);
    int cols[EEH_TRACE_CHANNELS], t = eeh_trace_channel(tr, "t");
    size_t n = pick_channels(tr, "N", "F_w", cols, EEH_TRACE_CHANNELS), ns = tr->n_samples;
    size_t per = n / (size_t)cars;
    if (t < 0 || per < 1 || per > 4 || ns == 0) return EEH_OK;
    double *env = malloc(3 * ns * sizeof *env); /* rows (t, max, min) */
    if (!env) return eeh_fail(err, EEH_E_NOMEM, "out of memory");
    for (size_t i = 0; i < ns; i++) {
        double hi = -INFINITY, lo = INFINITY;
        for (size_t k = 0; k < n; k++) {
            double f = eeh_trace_at(tr, i, cols[k]);
            hi = fmax(hi, f), lo = fmin(lo, f);
        }
        env[3 * i] = eeh_trace_at(tr, i, t), env[3 * i + 1] = hi, env[3 * i + 2] = lo;
    }
    eeh_plot_series s[6];
    char labels[6][64], title[160];
    for (size_t k = 0; k < per; k++) {
        snprintf(labels[k], sizeof labels[k], "lead car, wheel %zu", k + 1);
        s[k] = (eeh_plot_series){labels[k], tr->data + t, tr->data + cols[k], ns, tr->n_channels};
    }
    snprintf(labels[per], sizeof labels[per], "max of all %zu wheels", n);
    snprintf(labels[per + 1], sizeof labels[per + 1], "min of all %zu wheels", n);
    s[per] = (eeh_plot_series){labels[per], env, env + 1, ns, 3};
    s[per + 1] = (eeh_plot_series){labels[per + 1], env, env + 2, ns, 3};
    snprintf(title, sizeof title, "wheel-rail contact forces: the lead car and the envelope of the %d-car train", cars);
    eeh_plot_style st = {.title = title, .xlabel = "time [s]", .ylabel = "wheel-rail force [N]"};
    window_band(pc, &st);
    char path[EEH_IO_PATH_MAX];
    eeh_status rc = plot_path(path, sizeof path, pc, "wheel_rail_forces", err);
    if (rc == EEH_OK) rc = eeh_plot_lines(pc->g, path, &st, s, per + 2, err);
    if (rc == EEH_OK) pc->n_plots++;
    free(env);
    return rc;
}

/* One channel of each of two traces against time (with / without, or two
 * channels of one trace); skipped (EEH_OK, no plot) if a channel is missing. */
typedef struct curve {
    const eeh_trace *tr;
    const char *channel;
    const char *label;
} curve;

/* b's channel at a's sample times (linear interpolation in b's time; NAN
 * outside b's span), so that a - b is defined when the runs' samples differ. */
static double at_time(const eeh_trace *b, int tb, int cb, double t, size_t *hint)
{
    size_t n = b->n_samples, i = *hint;
    if (n == 0 || t < eeh_trace_at(b, 0, tb) || t > eeh_trace_at(b, n - 1, tb)) return NAN;
    while (i + 1 < n && eeh_trace_at(b, i + 1, tb) < t) i++;
    while (i > 0 && eeh_trace_at(b, i, tb) > t) i--;
    *hint = i;
    if (i + 1 >= n) return eeh_trace_at(b, n - 1, cb);
    double t0 = eeh_trace_at(b, i, tb), t1 = eeh_trace_at(b, i + 1, tb);
    double y0 = eeh_trace_at(b, i, cb), y1 = eeh_trace_at(b, i + 1, cb);
    return t1 > t0 ? y0 + (y1 - y0) * (t - t0) / (t1 - t0) : y0;
}

/* a against b over time; diff_label != NULL adds a lower panel with a - b
 * (the with/without figures: the difference is too small to see above). */
static eeh_status compare_plot(plot_ctx *pc, const char *stem, const char *title, const char *ylabel, curve a, curve b,
                               const char *diff_label, eeh_error *err)
{
    const curve cv[2] = {a, b};
    eeh_plot_series s[3];
    int tc[2], cc[2];
    for (int k = 0; k < 2; k++) {
        const eeh_trace *tr = cv[k].tr;
        tc[k] = tr ? eeh_trace_channel(tr, "t") : -1, cc[k] = tr ? eeh_trace_channel(tr, cv[k].channel) : -1;
        if (tc[k] < 0 || cc[k] < 0 || tr->n_samples == 0) return EEH_OK;
        s[k] = (eeh_plot_series){cv[k].label, tr->data + tc[k], tr->data + cc[k], tr->n_samples, tr->n_channels};
    }
    double *d = NULL; /* rows (t, a - b) */
    if (diff_label) {
        size_t n = a.tr->n_samples, hint = 0;
        if (!(d = malloc(2 * n * sizeof *d))) return eeh_fail(err, EEH_E_NOMEM, "out of memory");
        for (size_t i = 0; i < n; i++) {
            double t = eeh_trace_at(a.tr, i, tc[0]);
            d[2 * i] = t;
            d[2 * i + 1] = eeh_trace_at(a.tr, i, cc[0]) - at_time(b.tr, tc[1], cc[1], t, &hint);
        }
        s[2] = (eeh_plot_series){"", d, d + 1, n, 2};
    }
    eeh_plot_style st = {.title = title, .xlabel = "time [s]", .ylabel = ylabel, .lower_panel = d ? 1 : 0,
                         .ylabel2 = diff_label};
    window_band(pc, &st);
    char path[EEH_IO_PATH_MAX];
    eeh_status rc = plot_path(path, sizeof path, pc, stem, err);
    if (rc == EEH_OK) rc = eeh_plot_lines(pc->g, path, &st, s, d ? 3 : 2, err);
    if (rc == EEH_OK) pc->n_plots++;
    free(d);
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
static eeh_status eeh_figures(plot_ctx *pc, const eeh_trace *tr, const eeh_trace *tr0, eeh_error *err)
{
    eeh_status st;
    if ((st = compare_plot(pc, "fig8_velocities", "rail velocity at the harvester vs lever far-end velocity (paper Fig. 8)",
                           "velocity [m/s]", (curve){tr, "v_rail", "rail"},
                           (curve){tr, "v_tip", "lever far end, relative to the coil"}, NULL, err)))
        return st;
    if ((st = compare_plot(pc, "fig12_wheel_rail_force",
                           "wheel-rail force of the leading wheel, with and without the EEH (paper Fig. 12)",
                           "wheel-rail force, leading wheel [N]", (curve){tr, "F_w1", "with EEH"},
                           (curve){tr0, "F_w1", "without EEH"}, "with - without [N]", err)))
        return st;
    if ((st = compare_plot(pc, "fig12_rail_acceleration",
                           "rail acceleration at the harvester, with and without the EEH (paper Fig. 12)",
                           "rail acceleration [m/s\xc2\xb2]", (curve){tr, "a_rail", "with EEH"},
                           (curve){tr0, "a_rail", "without EEH"}, "with - without [m/s\xc2\xb2]", err)))
        return st;
    return EEH_OK;
}

/* An array: each harvester's energy over the window against its place. */
static eeh_status harvesters_plot(plot_ctx *pc, const eeh_summary *s, eeh_error *err)
{
    if (s->n_eeh < 2) return EEH_OK;
    char path[EEH_IO_PATH_MAX];
    eeh_status st = plot_path(path, sizeof path, pc, "harvesters_energy", err);
    if (st) return st;
    eeh_plot_series se = {"", s->eeh_x, s->eeh_energy, (size_t)s->n_eeh, 1};
    eeh_plot_style ps = {.title = "energy of each harvester of the array over the window (one passage)",
                         .xlabel = "harvester position from the observation point [m]",
                         .ylabel = "energy [J]",
                         .points = 1,
                         .paper = pc->paper};
    st = eeh_plot_lines(pc->g, path, &ps, &se, 1, err);
    if (st == EEH_OK) pc->n_plots++;
    return st;
}

static eeh_status write_outputs(const sim_opts *o, const char *dir, const eeh_trace *tr, const eeh_trace *tr0,
                                const eeh_summary *s, const json_t *doc, int *n_plots, eeh_error *err)
{
    char path[EEH_IO_PATH_MAX];
    eeh_commit g;
    FILE *fp = NULL;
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
    if (s->n_eeh > 1) /* an array: one row per harvester */
        if ((st = join(path, sizeof path, dir, "harvesters.csv", err)) || (st = eeh_commit_open(&g, path, &fp, err)) ||
            (st = eeh_harvesters_write_csv(fp, s, err)))
            goto fail;
    if (o->plot) {
        plot_ctx pc = {&g, dir, o->format ? o->format : "png", s->window_start, s->window_end, 0, o->paper};
        if ((st = time_plot(&pc, "rail_velocity", tr, "rail velocity at the observation point", "rail velocity", "m/s",
                            "v_rail", &pc.n_plots, err)))
            goto fail;
        if ((st = wheel_plot(&pc, tr, s->n_cars, err))) goto fail;
        if ((st = eeh_figures(&pc, tr, tr0, err))) goto fail;
        if ((st = harvesters_plot(&pc, s, err))) goto fail;
        *n_plots = pc.n_plots;
    }
    /* --json -: on stdout before the files are committed, so that a failed
     * write to stdout leaves no file either */
    if (o->json && strcmp(o->json, "-") == 0 && (st = eeh_cli_stdout_json(doc, err))) {
        eeh_commit_abort(&g);
        return st;
    }
    return eeh_commit_finish(&g, err);
fail:
    eeh_commit_blame(&g, fp, err);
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
    if (s->n_eeh > 1) printf(", %s/harvesters.csv", dir);
    if (n_plots) printf(" and %d plot%s", n_plots, n_plots > 1 ? "s" : "");
    putchar('\n');
}

enum { S_OUT, S_JSON, S_FORMAT, S_STYLE, S_PLOT, S_QUIET, S_SET, S_N };
static const eeh_cli_opt sim_options[S_N] = {
    [S_OUT] = {"out", 0, 1},   [S_JSON] = {"json", 0, 1},   [S_FORMAT] = {"format", 0, 1}, [S_STYLE] = {"style", 0, 1},
    [S_PLOT] = {"plot", 0, 0}, [S_QUIET] = {"quiet", 'q', 0}, [S_SET] = {"set", 0, 1},
};
static int sim_opt(void *user, int k, const char *v)
{
    sim_opts *o = user;
    switch (k) {
    case S_OUT: o->out = v; return 0;
    case S_JSON: o->json = v; return 0;
    case S_FORMAT: o->format = v; return 0;
    case S_STYLE: return eeh_cli_style("simulate", v, &o->paper) < 0 ? -1 : 0;
    case S_PLOT: o->plot = 1; return 0;
    case S_QUIET: o->quiet = 1; return 0;
    default: return eeh_cli_problem_set(&o->po, v);
    }
}
static int sim_operand(void *user, const char *arg) { return eeh_cli_problem_file(&((sim_opts *)user)->po, "simulate", arg); }

int eeh_cmd_simulate(int argc, char **argv)
{
    sim_opts o = {0};
    int r = eeh_cli_parse(argc, argv, sim_options, S_N, sim_opt, sim_operand, &o);
    if (r) {
        eeh_cli_problem_free(&o.po);
        return r > 0 ? EEH_EXIT_OK : EEH_EXIT_INPUT;
    }
    if ((o.out && !o.out[0]) || (o.json && !o.json[0])) {
        eeh_cli_problem_free(&o.po);
        return eeh_cli_usage_error("simulate", "empty file name");
    }
    if (o.format && !eeh_plot_format_ok(o.format)) {
        eeh_cli_problem_free(&o.po);
        return eeh_cli_usage_error("simulate", "--format %s: allowed png, svg, pdf", o.format);
    }
    eeh_problem pb;
    eeh_error err = {0};
    eeh_status st = eeh_cli_problem_load(&o.po, &pb, &err);
    eeh_cli_problem_free(&o.po);
    if (st) {
        eeh_problem_destroy(&pb);
        return eeh_cli_error(&err);
    }
    char dir[EEH_IO_PATH_MAX];
    if (o.out) snprintf(dir, sizeof dir, "%s", o.out);
    else eeh_cli_default_out(dir, sizeof dir, pb.name, "simulate");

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
    if (st) eeh_problem_locate(&pb, &err);
    json_t *doc = NULL;
    if (st == EEH_OK) {
        eeh_report_info info = {pb.name, pb.path, eeh_problem_estimate_note(&pb)};
        doc = eeh_summary_json(&pb.params, &s, &info);
        if (!doc) st = eeh_fail(&err, EEH_E_NOMEM, "out of memory building the summary");
    }
    int n_plots = 0;
    if (st == EEH_OK) o.plot = eeh_cli_plots(o.plot); /* no gnuplot: plots left out, said once */
    if (st == EEH_OK) st = write_outputs(&o, dir, &tr, &tr0, &s, doc, &n_plots, &err);
    int code = EEH_EXIT_OK;
    if (st) code = eeh_cli_error(&err);
    else if (!(o.json && strcmp(o.json, "-") == 0) && !o.quiet) {
        print_table(&pb, &s, dir, n_plots);
    }
    if (!st) eeh_cli_warnings(&s);
    if (!st && eeh_problem_estimate_note(&pb)) fprintf(stderr, "eeh: note: %s\n", eeh_problem_estimate_note(&pb));
    json_decref(doc);
    eeh_trace_destroy(&tr);
    eeh_trace_destroy(&tr0);
    eeh_problem_destroy(&pb);
    return code;
}
