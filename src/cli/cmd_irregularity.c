/* cmd_irregularity.c: `eeh irregularity` — a long sample of the problem's
 * track irregularity and (random kinds) its estimated PSD against the
 * target (library: eeh_irreg_sample_psd in eeh/irregularity.h). All files
 * are committed together, or none. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "cli/cli.h"
#include "eeh/io.h"
#include "eeh/irregularity.h"
#include "eeh/report.h"
#include "eeh/sim.h"

#define SAMPLE_PLOT_LENGTH 200.0 /* m, the sample plot shows the first 200 m (the CSV holds all) */
#define RANDOM_LENGTH_LAMBDA 128.0 /* default random sample: 128 lambda_max (about 15 Welch segments) */

const char eeh_usage_irregularity[] =
    "usage: eeh irregularity [PROBLEM] [--set SECTION.KEY=VALUE]... [--length M]\n"
    "                        [--out DIR] [--format png|svg|pdf] [--quiet]\n\n"
    "Draws the track irregularity the problem describes over a length of track\n"
    "(same seed, same sample as in the simulation) and writes\n"
    "  DIR/irregularity_sample.csv   x [m] (from the observation point), r [m]\n"
    "  DIR/irregularity_sample.png   the first 200 m of the sample\n"
    "  DIR/irregularity_psd.csv      third-octave bands: n, wavelength, Welch\n"
    "                                estimate and target PSD (random kinds only)\n"
    "  DIR/irregularity_psd.png      estimate against target, log-log (random kinds)\n"
    "and prints the sample variance against the target (the PSD's integral\n"
    "over the band). Nothing is written if anything fails.\n\n"
    "  PROBLEM      problem file (default: the built-in default problem)\n"
    "  --set K=V    override a parameter (repeatable, applied in order)\n"
    "  --length M   sample length in m, (0, 1e5] (default: 128\n"
    "               irregularity.lambda_max for random kinds, at least 200; else\n"
    "               200)\n"
    "  --out DIR    output directory (default: out/<problem>/irregularity)\n"
    "  --format F   plot format: png (default), svg or pdf\n"
    "  --quiet, -q  print nothing on success\n";

static eeh_status join(char *path, size_t n, const char *dir, const char *name, eeh_error *err)
{
    if ((size_t)snprintf(path, n, "%s/%s", dir, name) >= n)
        return eeh_fail(err, EEH_E_INPUT, "--out %.60s...: path too long", dir);
    return EEH_OK;
}

/* A table of ncol columns as a trace (so it is written by eeh_trace_write_csv). */
static eeh_status table_trace(eeh_trace *tr, size_t nrows, size_t ncol, const char *const *names,
                              const char *const *units, eeh_error *err)
{
    memset(tr, 0, sizeof *tr);
    tr->data = malloc((nrows ? nrows : 1) * ncol * sizeof *tr->data);
    if (!tr->data) return eeh_fail(err, EEH_E_NOMEM, "out of memory");
    tr->n_samples = tr->cap = nrows;
    tr->n_channels = ncol;
    for (size_t c = 0; c < ncol; c++) {
        tr->names[c] = names[c];
        tr->units[c] = units[c];
    }
    return EEH_OK;
}

static eeh_status write_sample(eeh_commit *g, const char *dir, const char *ext, const eeh_irreg_psd_table *t,
                               int plots, eeh_error *err)
{
    char path[EEH_IO_PATH_MAX];
    static const char *const names[2] = {"x", "r"}, *const units[2] = {"m", "m"};
    eeh_trace tr;
    FILE *fp;
    eeh_status st = table_trace(&tr, t->n_samples, 2, names, units, err);
    if (st) return st;
    for (size_t i = 0; i < t->n_samples; i++) {
        tr.data[2 * i] = t->x[i];
        tr.data[2 * i + 1] = t->r[i];
    }
    if (!(st = join(path, sizeof path, dir, "irregularity_sample.csv", err)) &&
        !(st = eeh_commit_open(g, path, &fp, err)) && (st = eeh_trace_write_csv(fp, &tr, err)))
        eeh_commit_blame(g, fp, err);
    eeh_trace_destroy(&tr);
    if (st || !plots) return st;
    size_t np = 0;
    while (np < t->n_samples && t->x[np] - t->x[0] <= SAMPLE_PLOT_LENGTH) np++;
    char title[160];
    snprintf(title, sizeof title, "track irregularity (r > 0: rail lower), %s%.6g m of %.6g m",
             np < t->n_samples ? "first " : "", t->x[np - 1] - t->x[0], t->x[t->n_samples - 1] - t->x[0]);
    eeh_plot_series s = {"r(x)", t->x, t->r, np, 1};
    eeh_plot_style sty = {.title = title, .xlabel = "distance from the observation point [m]",
                          .ylabel = "irregularity, positive = rail lower [m]"};
    char name[64];
    snprintf(name, sizeof name, "irregularity_sample.%s", ext);
    if ((st = join(path, sizeof path, dir, name, err))) return st;
    return eeh_plot_lines(g, path, &sty, &s, 1, err);
}

static eeh_status write_psd(eeh_commit *g, const char *dir, const char *ext, const eeh_irreg_psd_table *t,
                            int plots, eeh_error *err)
{
    char path[EEH_IO_PATH_MAX];
    static const char *const names[7] = {"n", "wavelength", "G_est", "G_target", "n_lo", "n_hi", "bins"};
    static const char *const units[7] = {"1/m", "m", "m^2/(1/m)", "m^2/(1/m)", "1/m", "1/m", "1"};
    eeh_trace tr;
    FILE *fp;
    eeh_status st = table_trace(&tr, t->n_rows, 7, names, units, err);
    if (st) return st;
    for (size_t i = 0; i < t->n_rows; i++) {
        const eeh_irreg_psd_row *r = &t->rows[i];
        double *d = tr.data + 7 * i;
        d[0] = r->n;
        d[1] = r->wavelength;
        d[2] = r->G_est;
        d[3] = r->G_target;
        d[4] = r->n_lo;
        d[5] = r->n_hi;
        d[6] = (double)r->bins;
    }
    if (!(st = join(path, sizeof path, dir, "irregularity_psd.csv", err)) &&
        !(st = eeh_commit_open(g, path, &fp, err)) && (st = eeh_trace_write_csv(fp, &tr, err)))
        eeh_commit_blame(g, fp, err);
    if (!st && plots) {
        char title[200];
        snprintf(title, sizeof title, "irregularity PSD: Welch estimate (%zu segments of %.6g m) vs target",
                 t->segments, t->segment_length);
        eeh_plot_series s[2] = {{"estimate (band average)", tr.data, tr.data + 2, t->n_rows, 7},
                                {"target", tr.data, tr.data + 3, t->n_rows, 7}};
        eeh_plot_style sty = {.title = title,
                              .xlabel = "spatial frequency [1/m]",
                              .ylabel = "one-sided PSD [m\xc2\xb2/(1/m)]",
                              .logx = 1,
                              .logy = 1,
                              .points = 1};
        char name[64];
        snprintf(name, sizeof name, "irregularity_psd.%s", ext);
        if (!(st = join(path, sizeof path, dir, name, err))) st = eeh_plot_lines(g, path, &sty, s, 2, err);
    }
    eeh_trace_destroy(&tr);
    return st;
}

/* Non-random kinds: sample centred on the observation point (a dip or bump
 * sits at irregularity.position), 40 points per shortest wavelength. */
static eeh_status sample_plain(const eeh_params *p, double L, eeh_irreg_psd_table *t, eeh_error *err)
{
    memset(t, 0, sizeof *t);
    double dx = fmin(p->irr_lambda_min, p->irr_wavelength) / 40.0;
    if (L / dx > (double)(1 << 22)) dx = L / (double)(1 << 22);
    size_t ns = (size_t)floor(L / dx) + 1;
    eeh_irreg *ir = NULL;
    eeh_status st = eeh_irreg_create(p, -0.5 * L, 0.5 * L, &ir, err);
    if (st) return st;
    t->x = malloc(ns * sizeof *t->x);
    t->r = malloc(ns * sizeof *t->r);
    if (!t->x || !t->r) {
        eeh_irreg_destroy(ir);
        return eeh_fail(err, EEH_E_NOMEM, "out of memory for %zu samples", ns);
    }
    t->n_samples = ns;
    t->dx = dx;
    eeh_irreg_sample(ir, -0.5 * L, dx, ns, t->r);
    eeh_irreg_destroy(ir);
    double mean = 0, var = 0;
    for (size_t i = 0; i < ns; i++) {
        t->x[i] = -0.5 * L + (double)i * dx;
        mean += t->r[i];
    }
    mean /= (double)ns;
    for (size_t i = 0; i < ns; i++) var += (t->r[i] - mean) * (t->r[i] - mean);
    t->var_sample = var / (double)ns;
    t->var_target = NAN;
    return EEH_OK;
}

typedef struct {
    eeh_cli_problem po;
    const char *length, *out, *format;
    int quiet;
} irr_opts;
enum { I_LENGTH, I_OUT, I_FORMAT, I_QUIET, I_SET, I_N };
static const eeh_cli_opt irr_options[I_N] = {
    [I_LENGTH] = {"length", 0, 1}, [I_OUT] = {"out", 0, 1}, [I_FORMAT] = {"format", 0, 1},
    [I_QUIET] = {"quiet", 'q', 0}, [I_SET] = {"set", 0, 1},
};
static int irr_opt(void *user, int k, const char *v)
{
    irr_opts *o = user;
    switch (k) {
    case I_LENGTH: o->length = v; return 0;
    case I_OUT: o->out = v; return 0;
    case I_FORMAT: o->format = v; return 0;
    case I_QUIET: o->quiet = 1; return 0;
    default: return eeh_cli_problem_set(&o->po, v);
    }
}
static int irr_operand(void *user, const char *arg) { return eeh_cli_problem_file(&((irr_opts *)user)->po, "irregularity", arg); }

int eeh_cmd_irregularity(int argc, char **argv)
{
    irr_opts io = {0};
    int r = eeh_cli_parse(argc, argv, irr_options, I_N, irr_opt, irr_operand, &io);
    if (r) {
        eeh_cli_problem_free(&io.po);
        return r > 0 ? EEH_EXIT_OK : EEH_EXIT_INPUT;
    }
    eeh_cli_problem po = io.po;
    const char *length = io.length, *out = io.out, *format = io.format;
    int quiet = io.quiet;
    double L = NAN;
    if (length) {
        if (!eeh_parse_number(length, &L, NULL) || !(L > 0) || L > 1e5) {
            eeh_cli_problem_free(&po);
            return eeh_cli_usage_error("irregularity", "--length %s: allowed (0, 1e5] m", length);
        }
    }
    if (out && !out[0]) {
        eeh_cli_problem_free(&po);
        return eeh_cli_usage_error("irregularity", "empty --out directory");
    }
    if (format && !eeh_plot_format_ok(format)) {
        eeh_cli_problem_free(&po);
        return eeh_cli_usage_error("irregularity", "--format %s: allowed png, svg, pdf", format);
    }
    eeh_problem pb;
    eeh_error err = {0};
    eeh_status st = eeh_cli_problem_load(&po, &pb, &err);
    eeh_cli_problem_free(&po);
    if (st) {
        eeh_problem_destroy(&pb);
        return eeh_cli_error(&err);
    }
    /* irregularity.components = auto: the count of the problem's track (a
     * train's longer rail may need more than 1024), so the sample drawn is
     * the one the simulation uses */
    eeh_params pa = pb.params;
    const eeh_params *p = &pa;
    int random = eeh_irreg_kind_is_random(p->irr_kind);
    if (random && pa.irr_components == 0 && pa.run_kind == EEH_RUN_TRACK) {
        eeh_run_plan plan;
        if ((st = eeh_run_plan_get(&pb.params, &plan, &err)) != EEH_OK) {
            eeh_problem_locate(&pb, &err);
            int code = eeh_cli_error(&err);
            eeh_problem_destroy(&pb);
            return code;
        }
        pa.irr_components = plan.irr_components;
    }
    if (!length) L = random ? fmax(200.0, RANDOM_LENGTH_LAMBDA * p->irr_lambda_max) : 200.0;
    char dir[EEH_IO_PATH_MAX];
    if (out) snprintf(dir, sizeof dir, "%s", out);
    else eeh_cli_default_out(dir, sizeof dir, pb.name, "irregularity");

    eeh_irreg_psd_table t;
    st = random ? eeh_irreg_sample_psd(p, L, 0, &t, &err) : sample_plain(p, L, &t, &err);
    if (st) eeh_problem_locate(&pb, &err);
    int plots = st == EEH_OK && eeh_cli_plots(1); /* no gnuplot: plots left out, said once */
    if (st == EEH_OK) {
        eeh_commit g;
        eeh_commit_begin(&g);
        st = write_sample(&g, dir, format ? format : "png", &t, plots, &err);
        if (st == EEH_OK && random) st = write_psd(&g, dir, format ? format : "png", &t, plots, &err);
        if (st == EEH_OK) st = eeh_commit_finish(&g, &err);
        else eeh_commit_abort(&g);
    }
    int code = EEH_EXIT_OK;
    if (st) code = eeh_cli_error(&err);
    else if (!quiet) {
        const eeh_param_info *ki = eeh_param_find("irregularity.kind");
        char kind[64] = "";
        if (ki) eeh_params_format(p, ki, kind, sizeof kind);
        printf("problem %s (%s), irregularity %s, sample %.6g m, %zu points every %.4g m\n", pb.name,
               pb.path[0] ? pb.path : "built-in", kind, t.x[t.n_samples - 1] - t.x[0], t.n_samples, t.dx);
        printf("  variance of the sample %.6g m^2 (rms %.4g mm)", t.var_sample, 1e3 * sqrt(t.var_sample));
        if (random) printf(", %d components", p->irr_components ? p->irr_components : EEH_IRREG_AUTO_COMPONENTS);
        putchar('\n');
        if (random) {
            printf("  target: scale^2 x integral of G over %.4g..%.4g m  %.6g m^2 (rms %.4g mm), sample %+.2f %%\n",
                   p->irr_lambda_min, p->irr_lambda_max, t.var_target, 1e3 * sqrt(t.var_target),
                   100.0 * (t.var_sample / t.var_target - 1.0));
            printf("  PSD: Welch, %zu segments of %.6g m, %zu third-octave bands\n", t.segments, t.segment_length,
                   t.n_rows);
            printf("wrote %s/irregularity_sample.csv, irregularity_psd.csv%s\n", dir, plots ? " and 2 plots" : "");
        } else {
            printf("  no PSD: kind %s is not a random sample of a PSD, so there is no target to compare\n", kind);
            printf("wrote %s/irregularity_sample.csv%s\n", dir, plots ? " and irregularity_sample.png" : "");
        }
    }
    eeh_irreg_psd_table_destroy(&t);
    eeh_problem_destroy(&pb);
    return code;
}
