/* plot.c: the project's one place that draws plots (with gnuplot).
 *
 * A plot NAME.png comes with NAME.dat (the numbers) and NAME.gp (the
 * script), so that a user can restyle it with `gnuplot NAME.gp`. The three
 * files are written through a commit group: gnuplot draws into the
 * reserved temporary name, and nothing appears unless everything worked.
 * The script reads the names of its data and output files from the
 * variables `datafile` and `outfile` when they are set (we set them to the
 * temporary names with -e), and falls back to the final names. */
#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include "eeh/api.h"
#include "eeh/report.h"

typedef struct plot_files {
    char dir[EEH_IO_PATH_MAX];   /* directory of the plot ("." if none) */
    char stem[EEH_IO_PATH_MAX];  /* path without the .png/.svg extension */
    const char *out_base;        /* final names, without directory */
    char dat_base[512], gp_base[512];
    int svg, pdf;
} plot_files;

static eeh_status split_path(const char *path, plot_files *pf, eeh_error *err)
{
    size_t len = strlen(path);
    if (len + 8 >= EEH_IO_PATH_MAX) return eeh_fail(err, EEH_E_IO, "%.60s...: path too long", path);
    const char *slash = strrchr(path, '/');
    const char *base = slash ? slash + 1 : path;
    if (strpbrk(base, "'\"\\") || strlen(base) + 8 >= sizeof pf->dat_base)
        return eeh_fail(err, EEH_E_IO, "plot '%s': the file name must be short and without quotes", path);
    if (slash) snprintf(pf->dir, sizeof pf->dir, "%.*s", (int)(slash == path ? 1 : slash - path), path);
    else snprintf(pf->dir, sizeof pf->dir, ".");
    pf->out_base = base;
    const char *dot = strrchr(base, '.');
    pf->svg = dot && strcmp(dot, ".svg") == 0;
    pf->pdf = dot && strcmp(dot, ".pdf") == 0;
    size_t stem_len = dot && dot != base ? (size_t)(dot - path) : len;
    snprintf(pf->stem, sizeof pf->stem, "%.*s", (int)stem_len, path);
    size_t bl = dot && dot != base ? (size_t)(dot - base) : strlen(base);
    snprintf(pf->dat_base, sizeof pf->dat_base, "%.*s.dat", (int)bl, base);
    snprintf(pf->gp_base, sizeof pf->gp_base, "%.*s.gp", (int)bl, base);
    return EEH_OK;
}

static int is_alpha(char c) { return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z'); }
static int is_alnum(char c) { return is_alpha(c) || (c >= '0' && c <= '9'); }

/* Length of the subscript at s[i] == '_' of a symbol: one letter starting
 * a word, '_', then 1 to 3 letters or digits ending the word (E_l, r_l,
 * F_w1); 0 otherwise (a code name such as power_mean or fig10b_ei_peak). */
static size_t subscript_len(const char *s, size_t i)
{
    if (i == 0 || !is_alpha(s[i - 1]) || (i >= 2 && (is_alnum(s[i - 2]) || s[i - 2] == '_'))) return 0;
    size_t k = 0;
    while (is_alnum(s[i + 1 + k])) k++;
    if (k == 0 || k > 3 || s[i + 1 + k] == '_') return 0;
    return k;
}

/* A label as a gnuplot double-quoted string for the enhanced-text
 * terminals: symbols' subscripts as X_{s} (E_l I_l -> E_{l} I_{l}), every
 * other enhanced-text control character (_ ^ { } @ & ~) shown as written. */
static void put_text(FILE *fp, const char *s)
{
    fputc('"', fp);
    for (size_t i = 0; s && s[i]; i++) {
        char c = s[i];
        size_t k;
        if (c == '_' && (k = subscript_len(s, i)) > 0) {
            fprintf(fp, "_{%.*s}", (int)k, s + i + 1);
            i += k;
        } else if (c == '_' || c == '^' || c == '{' || c == '}' || c == '@' || c == '&' || c == '~') {
            fprintf(fp, "\\\\%c", c); /* \\X in the file: the enhanced-text escape of X */
        } else if (c == '"' || c == '\\') {
            fprintf(fp, "\\%c", c);
        } else {
            fputc(c == '\n' ? ' ' : c, fp);
        }
    }
    fputc('"', fp);
}

/* ---- SI prefixes per axis ---- */

/* The unit of a label "... [UNIT]" (start and length), if the label ends
 * so and UNIT takes a prefix: its first factor (up to '\xc2\xb7' or '/') is a
 * plain SI unit without an exponent (N, m, s, W, J, V, A, Hz, Pa). */
static int prefixable(const char *label, size_t *u0, size_t *ulen)
{
    if (!label) return 0;
    size_t n = strlen(label);
    if (n < 3 || label[n - 1] != ']') return 0;
    const char *open = strrchr(label, '[');
    if (!open) return 0;
    *u0 = (size_t)(open - label) + 1;
    *ulen = n - 1 - *u0;
    const char *u = label + *u0;
    size_t f = 0;
    while (f < *ulen && u[f] != '/' && !(u[f] == '\xc2' && u[f + 1] == '\xb7')) f++;
    static const char *const base[] = {"N", "m", "s", "W", "J", "V", "A", "Hz", "Pa"};
    for (size_t k = 0; k < sizeof base / sizeof base[0]; k++)
        if (strlen(base[k]) == f && !strncmp(u, base[k], f)) return 1;
    return 0;
}

/* The factor to divide an axis' values by (1e-6 .. 1e6 in steps of 1e3)
 * so that its largest magnitude m lies in [1, 1000), and the label with
 * the unit prefixed accordingly (u, m, k, M) in out; 1 and the label
 * unchanged if the unit takes no prefix or none is needed. */
static double si_axis(const char *label, double m, char *out, size_t n)
{
    snprintf(out, n, "%s", label ? label : "");
    size_t u0, ul;
    if (!prefixable(label, &u0, &ul) || !(m > 0) || !isfinite(m)) return 1.0;
    int e = (int)floor(log10(m) / 3.0) * 3;
    if (e > 6) e = 6;
    if (e < -6) e = -6;
    static const char *const pre[] = {"\xc2\xb5", "m", "", "k", "M"};
    if (e == 0) return 1.0;
    snprintf(out, n, "%.*s%s%s", (int)u0, label, pre[e / 3 + 2], label + u0);
    return pow(10.0, e);
}

/* The largest |value| of one coordinate (0 = x, 1 = y) of series [k0, k1). */
static double max_abs(const eeh_plot_series *s, size_t k0, size_t k1, int coord)
{
    double m = 0;
    for (size_t k = k0; k < k1; k++) {
        size_t stride = s[k].stride ? s[k].stride : 1;
        const double *v = coord ? s[k].y : s[k].x;
        for (size_t i = 0; i < s[k].n; i++)
            if (isfinite(v[i * stride]) && fabs(v[i * stride]) > m) m = fabs(v[i * stride]);
    }
    return m;
}

/* "set format AXIS '10^{%L}'" for a log axis spanning at least a decade
 * (its major tics are powers of ten); shorter spans keep gnuplot's numbers. */
static void log_format(FILE *gp, const char *axis, double lo, double hi)
{
    if (lo > 0 && hi >= 10 * lo) fprintf(gp, "set format %s '10^{%%L}'\n", axis);
}

/* The terminal, the frame and the labels. The title is not drawn (the
 * report's caption carries it, a paper's figure caption too); it is kept
 * as a comment of the script. xlabel/ylabel: the labels as drawn (with
 * their SI prefix). Paper style: a journal's single column (3.5 in = 89 mm
 * wide), 8 pt text, black and greys with distinct dash patterns and
 * markers (they survive greyscale printing). */
static void script_head(FILE *fp, const plot_files *pf, const eeh_plot_style *st, const char *xlabel,
                        const char *ylabel)
{
    fprintf(fp, "# Written by eeh %s. Redraw with `gnuplot %s` in this directory.\n", eeh_version(), pf->gp_base);
    if (st && st->title) fputs("# title: ", fp), fputs(st->title, fp), fputc('\n', fp);
    fprintf(fp, "if (!exists(\"outfile\")) outfile = '%s'\n", pf->out_base);
    fprintf(fp, "if (!exists(\"datafile\")) datafile = '%s'\n", pf->dat_base);
    int tall = st && st->lower_panel, paper = st && st->paper;
    if (paper) {
        if (pf->svg) fprintf(fp, "set terminal svg size 336,%d dynamic enhanced font 'Helvetica,8'\n", tall ? 300 : 230);
        else if (pf->pdf) fprintf(fp, "set terminal pdfcairo size 3.5in,%.1fin enhanced font 'Helvetica,8'\n", tall ? 3.2 : 2.4);
        else fprintf(fp, "set terminal pngcairo size 1050,%d enhanced font 'Helvetica,8' fontscale 3.2 linewidth 3\n",
                     tall ? 960 : 720);
        fputs("set output outfile\nset grid lc rgb '#d0d0d0' lw 0.5\nset key above horizontal samplen 2.5 spacing 1\n"
              "set tics scale 0.6\nset border lw 0.8\n"
              "set linetype 1 lc rgb 'black' dt 1 pt 7\nset linetype 2 lc rgb '#555555' dt 2 pt 5\n"
              "set linetype 3 lc rgb '#888888' dt 4 pt 9\nset linetype 4 lc rgb 'black' dt 3 pt 13\n"
              "set linetype 5 lc rgb '#444444' dt 5 pt 11\nset linetype 6 lc rgb '#999999' dt 1 pt 6\n"
              "set linetype cycle 6\n",
              fp);
    } else {
        if (pf->svg) fprintf(fp, "set terminal svg size 1000,%d dynamic enhanced font 'sans,12'\n", tall ? 800 : 600);
        else if (pf->pdf) fprintf(fp, "set terminal pdfcairo size 10in,%din enhanced font 'sans,10'\n", tall ? 8 : 6);
        else fprintf(fp, "set terminal pngcairo size 1000,%d enhanced font 'sans,10'\n", tall ? 800 : 600);
        /* a compact legend in one row above the plot: it takes no width from the data */
        fputs("set output outfile\nset grid\nset key above horizontal samplen 2 spacing 1 font ',9'\n", fp);
    }
    if (xlabel && xlabel[0]) fputs("set xlabel ", fp), put_text(fp, xlabel), fputc('\n', fp);
    if (ylabel && ylabel[0]) fputs("set ylabel ", fp), put_text(fp, ylabel), fputc('\n', fp);
    if (st && st->logx) fputs("set logscale x\n", fp);
    if (st && st->logy) fputs("set logscale y\n", fp);
}

static void put_num(FILE *fp, double v)
{
    if (isfinite(v)) fprintf(fp, "%.9g", v);
    else fputs("NaN", fp);
}

/* The name gnuplot, working in dir, gives a temporary file: its base name
 * when it is in dir (the usual case), else its absolute path (the output
 * group keeps the temporary file of a symlink's target or of a FIFO
 * elsewhere: src/io/atomic.c). */
static const char *name_in(const char *tmp, const char *dir, char *buf, size_t n)
{
    const char *slash = strrchr(tmp, '/');
    size_t dl = strlen(dir);
    if (!slash) return !strcmp(dir, ".") ? tmp : NULL;
    if ((size_t)(slash - tmp) == dl && !strncmp(tmp, dir, dl)) return slash + 1;
    if (tmp[0] == '/') return tmp;
    char cwd[EEH_IO_PATH_MAX];
    if (!getcwd(cwd, sizeof cwd) || (size_t)snprintf(buf, n, "%s/%s", cwd, tmp) >= n) return NULL;
    return buf;
}

/* Run gnuplot on the temporary script in dir; gnuplot draws into tmp_out. */
static eeh_status run_gnuplot(const plot_files *pf, const char *tmp_dat, const char *tmp_gp, const char *tmp_out,
                              const char *target, eeh_error *err)
{
    char n_dat[EEH_IO_PATH_MAX + 8], n_gp[EEH_IO_PATH_MAX + 8], n_out[EEH_IO_PATH_MAX + 8];
    const char *b_dat = name_in(tmp_dat, pf->dir, n_dat, sizeof n_dat);
    const char *b_gp = name_in(tmp_gp, pf->dir, n_gp, sizeof n_gp);
    const char *b_out = name_in(tmp_out, pf->dir, n_out, sizeof n_out);
    if (!b_dat || !b_gp || !b_out || strpbrk(b_dat, "'\"") || strpbrk(b_out, "'\""))
        return eeh_fail(err, EEH_E_IO, "plot '%s': its temporary files have no usable name", target);
    char vars[2 * EEH_IO_PATH_MAX + 128];
    if ((size_t)snprintf(vars, sizeof vars, "outfile='%s'; datafile='%s'", b_out, b_dat) >= sizeof vars)
        return eeh_fail(err, EEH_E_IO, "plot '%s': path too long", target);
    int pipefd[2];
    if (pipe(pipefd) != 0) return eeh_fail(err, EEH_E_IO, "plot '%s': pipe: %s", target, strerror(errno));
    pid_t pid = fork();
    if (pid < 0) {
        close(pipefd[0]);
        close(pipefd[1]);
        return eeh_fail(err, EEH_E_IO, "plot '%s': fork: %s", target, strerror(errno));
    }
    if (pid == 0) {
        int devnull = open("/dev/null", O_RDWR);
        if (devnull >= 0) dup2(devnull, 0), dup2(devnull, 1);
        dup2(pipefd[1], 2);
        close(pipefd[0]);
        if (chdir(pf->dir) != 0) _exit(126);
        execlp("gnuplot", "gnuplot", "-e", vars, b_gp, (char *)NULL);
        _exit(127);
    }
    close(pipefd[1]);
    char msg[4096];
    size_t got = 0;
    for (;;) {
        ssize_t r = read(pipefd[0], msg + got, sizeof msg - 1 - got);
        if (r < 0 && errno == EINTR) continue;
        if (r <= 0) break;
        got += (size_t)r;
        if (got == sizeof msg - 1) { /* keep draining, keep the start */
            char sink[512];
            while (read(pipefd[0], sink, sizeof sink) > 0) {}
            break;
        }
    }
    msg[got] = '\0';
    close(pipefd[0]);
    int status = 0;
    while (waitpid(pid, &status, 0) < 0)
        if (errno != EINTR) return eeh_fail(err, EEH_E_IO, "plot '%s': waitpid: %s", target, strerror(errno));
    if (WIFEXITED(status) && WEXITSTATUS(status) == 127)
        return eeh_fail(err, EEH_E_IO, "plot '%s': gnuplot not found (install gnuplot-nox, or leave out the plots)",
                        target);
    /* The first line that gnuplot flags as an error, else its last line. */
    const char *line = strstr(msg, "error");
    if (!line) line = msg;
    while (line > msg && line[-1] != '\n') line--;
    char first[200];
    snprintf(first, sizeof first, "%.*s", (int)strcspn(line, "\n"), line);
    if (!WIFEXITED(status) || WEXITSTATUS(status) != 0)
        return eeh_fail(err, EEH_E_IO, "plot '%s': gnuplot failed: %s", target, first[0] ? first : "(no message)");
    struct stat sb;
    if (stat(tmp_out, &sb) != 0 || sb.st_size == 0)
        return eeh_fail(err, EEH_E_IO, "plot '%s': gnuplot wrote nothing: %s", target, first);
    return EEH_OK;
}

typedef eeh_status (*write_fn)(FILE *dat, FILE *gp, const plot_files *pf, const void *ctx, eeh_error *err);

/* The common frame: files into a group, gnuplot, commit. */
static eeh_status make_plot(eeh_commit *g, const char *path, write_fn write, const void *ctx, eeh_error *err)
{
    plot_files pf;
    eeh_status st = split_path(path, &pf, err);
    if (st) return st;
    eeh_commit own;
    eeh_commit *grp = g ? g : &own;
    if (!g) eeh_commit_begin(&own);
    char dat_path[EEH_IO_PATH_MAX + 8], gp_path[EEH_IO_PATH_MAX + 8];
    char tmp_out[EEH_IO_PATH_MAX + 32], tmp_dat[EEH_IO_PATH_MAX + 32], tmp_gp[EEH_IO_PATH_MAX + 32];
    snprintf(dat_path, sizeof dat_path, "%s.dat", pf.stem);
    snprintf(gp_path, sizeof gp_path, "%s.gp", pf.stem);
    FILE *dat = NULL, *gp = NULL;
    st = eeh_commit_reserve(grp, path, tmp_out, sizeof tmp_out, err);
    if (!st) st = eeh_commit_open(grp, dat_path, &dat, err);
    if (!st) st = eeh_commit_open(grp, gp_path, &gp, err);
    if (!st) st = write(dat, gp, &pf, ctx, err);
    if (!st && (fflush(dat) != 0 || fflush(gp) != 0 || ferror(dat) || ferror(gp)))
        st = eeh_fail(err, EEH_E_IO, "plot '%s': cannot write its data or script", path);
    if (!st) {
        /* The group knows the temporary names; find them by target. */
        st = eeh_commit_tmpname(grp, dat_path, tmp_dat, sizeof tmp_dat, err);
        if (!st) st = eeh_commit_tmpname(grp, gp_path, tmp_gp, sizeof tmp_gp, err);
        if (!st) st = run_gnuplot(&pf, tmp_dat, tmp_gp, tmp_out, path, err);
    }
    if (st) {
        if (g) g->failed = 1;
        else eeh_commit_abort(&own);
        return st;
    }
    return g ? EEH_OK : eeh_commit_finish(&own, err);
}

int eeh_plot_gnuplot_found(void)
{
    const char *path = getenv("PATH");
    if (!path) path = "/bin:/usr/bin"; /* execlp's default */
    for (const char *p = path;;) {
        size_t n = strcspn(p, ":");
        char f[EEH_IO_PATH_MAX];
        if (n + 9 < sizeof f) {
            snprintf(f, sizeof f, "%.*s%sgnuplot", (int)n, n ? p : ".", "/");
            if (access(f, X_OK) == 0) return 1;
        }
        if (!p[n]) return 0;
        p += n + 1;
    }
}

int eeh_plot_format_ok(const char *fmt)
{
    return fmt && (!strcmp(fmt, "png") || !strcmp(fmt, "svg") || !strcmp(fmt, "pdf"));
}

typedef struct lines_ctx {
    const eeh_plot_style *style;
    const eeh_plot_series *s;
    size_t n;
} lines_ctx;

/* Range of the positive values of one coordinate (0 = x, 1 = y) of the
 * series [k0, k1); 0 if there is none. */
static int pos_range(const eeh_plot_series *s, size_t k0, size_t k1, int coord, double *lo, double *hi)
{
    int any = 0;
    for (size_t k = k0; k < k1; k++) {
        size_t stride = s[k].stride ? s[k].stride : 1;
        const double *v = coord ? s[k].y : s[k].x;
        for (size_t i = 0; i < s[k].n; i++) {
            double a = v[i * stride];
            if (!(isfinite(a) && a > 0)) continue;
            if (!any || a < *lo) *lo = a;
            if (!any || a > *hi) *hi = a;
            any = 1;
        }
    }
    return any;
}

/* set [xy]range fitted to the data on a log axis: 3 % of the span (in
 * log) on each side, instead of gnuplot's whole decades; tic labels 10^n
 * when it spans a decade. */
static void fit_log(FILE *gp, const eeh_plot_series *s, size_t k0, size_t k1, int coord)
{
    double lo = 0, hi = 0;
    if (!pos_range(s, k0, k1, coord, &lo, &hi)) return;
    double f = hi > lo ? pow(hi / lo, 0.03) : 1.2;
    fprintf(gp, "set %srange [%.9g:%.9g]\n", coord ? "y" : "x", lo / f, hi * f);
    log_format(gp, coord ? "y" : "x", lo, hi);
}

/* "using 1:2", or with the axes' SI factors "using ($1/fx):($2/fy)". */
static void put_using(FILE *gp, double fx, double fy)
{
    if (fx == 1.0 && fy == 1.0) {
        fputs("using 1:2", gp);
        return;
    }
    fputs("using ", gp);
    if (fx == 1.0) fputs("1", gp);
    else fprintf(gp, "($1/%.17g)", fx);
    if (fy == 1.0) fputs(":2", gp);
    else fprintf(gp, ":($2/%.17g)", fy);
}

/* The plot command of series [k0, k1); ref: also the reference line and
 * the shaded band's legend entry (the upper panel). fx, fy: the axes' SI
 * factors. */
static void plot_cmd(FILE *gp, const eeh_plot_style *st, const eeh_plot_series *s, size_t k0, size_t k1, int ref,
                     double fx, double fy)
{
    /* paper: each series' marker shape from its linetype (circle, square,
     * triangle, ...), not one filled circle in several greys */
    int paper = st && st->paper;
    const char *dflt = st && st->points ? (paper ? "linespoints ps 0.6 lw 1.5" : "linespoints pt 7 ps 0.6 lw 1.5")
                                        : "lines lw 1.5";
    int band = ref && st && st->has_xband && st->xband_label && st->xband_label[0];
    int labelled = band || (ref && st && st->has_ref && st->ref_label && st->ref_label[0]);
    for (size_t k = k0; k < k1; k++) labelled |= s[k].label && s[k].label[0];
    fputs(labelled ? "set key on\n" : "set key off\n", gp);
    fputs("plot ", gp);
    for (size_t k = k0; k < k1; k++) {
        const char *with = dflt;
        switch (st && st->draw ? st->draw[k] : EEH_DRAW_DEFAULT) {
        case EEH_DRAW_LINES: with = "lines lw 1.5"; break;
        case EEH_DRAW_POINTS: with = paper ? "points ps 0.5" : "points pt 7 ps 0.5"; break;
        case EEH_DRAW_LINESPOINTS: with = paper ? "linespoints ps 0.6 lw 1.5" : "linespoints pt 7 ps 0.6 lw 1.5"; break;
        case EEH_DRAW_STEPS: with = "steps lw 2"; break;
        case EEH_DRAW_MARKER: with = paper ? "points ps 1.6" : "points pt 7 ps 2"; break;
        default: break;
        }
        fprintf(gp, "%sdatafile index %zu ", k > k0 ? ", \\\n     " : "", k);
        put_using(gp, fx, fy);
        fprintf(gp, " with %s title ", with);
        put_text(gp, s[k].label ? s[k].label : "");
    }
    if (ref && st && st->has_ref) {
        fprintf(gp, "%s%.17g with lines dt 2 lw 1.5 lc rgb 'black' title ", k1 > k0 ? ", \\\n     " : "", st->yref / fy);
        put_text(gp, st->ref_label ? st->ref_label : "");
    }
    if (band) { /* the band's name in the legend, where it covers no data */
        fputs(", \\\n     NaN with boxes fs solid 1.0 noborder lc rgb '#e6e6e6' title ", gp);
        put_text(gp, st->xband_label);
    }
    fputc('\n', gp);
}

static eeh_status write_lines(FILE *dat, FILE *gp, const plot_files *pf, const void *vctx, eeh_error *err)
{
    const lines_ctx *c = vctx;
    (void)err;
    const eeh_plot_style *st0 = c->style;
    size_t lower0 = st0 && st0->lower_panel < c->n ? st0->lower_panel : 0, top0 = c->n - lower0;
    /* SI prefixes per axis (linear axes): x over every series, y over the
     * upper panel's series and reference line, y2 over the lower panel's */
    char xl[256], yl[256], yl2[256];
    double my = max_abs(c->s, 0, top0, 1);
    if (st0 && st0->has_ref && fabs(st0->yref) > my) my = fabs(st0->yref);
    double fx = st0 && st0->logx ? (snprintf(xl, sizeof xl, "%s", st0->xlabel ? st0->xlabel : ""), 1.0)
                                 : si_axis(st0 ? st0->xlabel : NULL, max_abs(c->s, 0, c->n, 0), xl, sizeof xl);
    double fy = st0 && st0->logy ? (snprintf(yl, sizeof yl, "%s", st0->ylabel ? st0->ylabel : ""), 1.0)
                                 : si_axis(st0 ? st0->ylabel : NULL, my, yl, sizeof yl);
    double fy2 = si_axis(st0 ? st0->ylabel2 : NULL, max_abs(c->s, top0, c->n, 1), yl2, sizeof yl2);
    script_head(gp, pf, st0, xl, yl);
    for (size_t k = 0; k < c->n; k++) {
        const eeh_plot_series *s = &c->s[k];
        size_t stride = s->stride ? s->stride : 1;
        fprintf(dat, "# %s\n", s->label ? s->label : "");
        for (size_t i = 0; i < s->n; i++) {
            put_num(dat, s->x[i * stride]);
            fputc(' ', dat);
            put_num(dat, s->y[i * stride]);
            fputc('\n', dat);
        }
        fputs("\n\n", dat);
    }
    const eeh_plot_style *st = c->style;
    size_t lower = st && st->lower_panel < c->n ? st->lower_panel : 0, top = c->n - lower;
    if (st && st->logx) fit_log(gp, c->s, 0, c->n, 0);
    if (st && st->has_xband)
        fprintf(gp, "set object 1 rect from %.17g, graph 0 to %.17g, graph 1 behind fc rgb '#e6e6e6' fs solid 1.0 noborder\n",
                st->xband0 / fx, st->xband1 / fx);
    if (!lower) {
        if (st && st->logy) fit_log(gp, c->s, 0, c->n, 1);
        plot_cmd(gp, st, c->s, 0, c->n, 1, fx, fy);
        return EEH_OK;
    }
    /* two panels on one x axis: the series above, the last `lower` below */
    fputs("set multiplot\nset lmargin 12\nset rmargin 4\n"
          "set size 1,0.64\nset origin 0,0.36\nset bmargin 1\nset format x ''\nset xlabel ''\n"
          "set key above horizontal\n", gp);
    if (st->logy) fit_log(gp, c->s, 0, top, 1);
    plot_cmd(gp, st, c->s, 0, top, 1, fx, fy);
    fputs("set size 1,0.36\nset origin 0,0\nset tmargin 0.5\nset bmargin\nset format x '% h'\nunset title\n"
          "unset logscale y\nset format y '% h'\nset autoscale y\n", gp);
    if (st->logx) fit_log(gp, c->s, 0, c->n, 0); /* its 10^n tic labels again */
    if (xl[0]) fputs("set xlabel ", gp), put_text(gp, xl), fputc('\n', gp);
    fputs("set ylabel ", gp), put_text(gp, yl2), fputc('\n', gp);
    plot_cmd(gp, st, c->s, top, c->n, 0, fx, fy2);
    fputs("unset multiplot\n", gp);
    return EEH_OK;
}

eeh_status eeh_plot_lines(eeh_commit *g, const char *path, const eeh_plot_style *style,
                          const eeh_plot_series *series, size_t n_series, eeh_error *err)
{
    if (n_series == 0 && !(style && style->has_ref))
        return eeh_fail(err, EEH_E_INPUT, "plot '%s': nothing to plot", path);
    for (size_t k = 0; k < n_series; k++)
        if (series[k].n == 0 || !series[k].x || !series[k].y)
            return eeh_fail(err, EEH_E_INPUT, "plot '%s': series '%s' has no points", path,
                            series[k].label ? series[k].label : "");
    lines_ctx c = {style, series, n_series};
    return make_plot(g, path, write_lines, &c, err);
}

typedef struct surf_ctx {
    const eeh_plot_style *style;
    const double *x, *y, *z;
    size_t nx, ny;
} surf_ctx;

/* Cell edges around grid values v[0..n-1] (n >= 2): midpoints between
 * neighbours (geometric on a log axis), mirrored at the ends. */
static double edge(const double *v, size_t n, size_t k, int logscale)
{
    size_t a = k == 0 ? 0 : k - 1, b = k == 0 ? 1 : k;
    if (k == n) a = n - 2, b = n - 1;
    double mid = logscale ? sqrt(v[a] * v[b]) : 0.5 * (v[a] + v[b]);
    if (k == 0) return logscale ? v[0] * v[0] / mid : 2 * v[0] - mid;
    if (k == n) return logscale ? v[n - 1] * v[n - 1] / mid : 2 * v[n - 1] - mid;
    return mid;
}

static double max_abs_v(const double *v, size_t n)
{
    double m = 0;
    for (size_t i = 0; i < n; i++)
        if (isfinite(v[i]) && fabs(v[i]) > m) m = fabs(v[i]);
    return m;
}

static eeh_status write_surface(FILE *dat, FILE *gp, const plot_files *pf, const void *vctx, eeh_error *err)
{
    const surf_ctx *c = vctx;
    (void)err;
    int lx = c->style && c->style->logx, ly = c->style && c->style->logy;
    char xl[256], yl[256], zl[256];
    const eeh_plot_style *sty = c->style;
    double fx = lx ? (snprintf(xl, sizeof xl, "%s", sty->xlabel ? sty->xlabel : ""), 1.0)
                   : si_axis(sty ? sty->xlabel : NULL, max_abs_v(c->x, c->nx), xl, sizeof xl);
    double fy = ly ? (snprintf(yl, sizeof yl, "%s", sty->ylabel ? sty->ylabel : ""), 1.0)
                   : si_axis(sty ? sty->ylabel : NULL, max_abs_v(c->y, c->ny), yl, sizeof yl);
    double fz = si_axis(sty ? sty->zlabel : NULL, max_abs_v(c->z, c->nx * c->ny), zl, sizeof zl);
    script_head(gp, pf, sty, xl, yl);
    if (lx) log_format(gp, "x", c->x[0] < c->x[c->nx - 1] ? c->x[0] : c->x[c->nx - 1],
                       c->x[0] < c->x[c->nx - 1] ? c->x[c->nx - 1] : c->x[0]);
    if (ly) log_format(gp, "y", c->y[0] < c->y[c->ny - 1] ? c->y[0] : c->y[c->ny - 1],
                       c->y[0] < c->y[c->ny - 1] ? c->y[c->ny - 1] : c->y[0]);
    /* One cell per grid point, centred on it and drawn in its own colour:
     * each cell is a data block of two scans of two corners, so pm3d
     * paints it flat (corners2color c1). Cells without a value are left
     * out. */
    for (size_t j = 0; j < c->ny; j++)
        for (size_t i = 0; i < c->nx; i++) {
            double v = c->z[j * c->nx + i];
            if (!isfinite(v)) continue;
            double x0 = edge(c->x, c->nx, i, lx), x1 = edge(c->x, c->nx, i + 1, lx);
            double y0 = edge(c->y, c->ny, j, ly), y1 = edge(c->y, c->ny, j + 1, ly);
            fprintf(dat, "%.9g %.9g %.9g\n%.9g %.9g %.9g\n\n%.9g %.9g %.9g\n%.9g %.9g %.9g\n\n\n", x0, y0, v, x1,
                    y0, v, x0, y1, v, x1, y1, v);
        }
    if (zl[0]) fputs("set cblabel ", gp), put_text(gp, zl), fputc('\n', gp);
    /* viridis: its lightness rises monotonically, so it reads in greyscale too */
    fputs("set view map\nset pm3d map corners2color c1\nset key off\nset grid front\n"
          "set autoscale xfix\nset autoscale yfix\n"
          "set palette defined (0 '#440154', 1 '#3b528b', 2 '#21918c', 3 '#5ec962', 4 '#fde725')\n"
          "splot datafile using ($1/",
          gp);
    fprintf(gp, "%.17g):($2/%.17g):($3/%.17g) with pm3d notitle\n", fx, fy, fz);
    return EEH_OK;
}

eeh_status eeh_plot_surface(eeh_commit *g, const char *path, const eeh_plot_style *style, const double *x,
                            size_t nx, const double *y, size_t ny, const double *z, eeh_error *err)
{
    if (nx < 2 || ny < 2) return eeh_fail(err, EEH_E_INPUT, "plot '%s': a surface needs at least 2 x 2 points", path);
    int lx = style && style->logx, ly = style && style->logy;
    for (size_t i = 0; i < nx; i++)
        if (!isfinite(x[i]) || (lx && !(x[i] > 0)))
            return eeh_fail(err, EEH_E_INPUT, "plot '%s': x value %g not allowed on this axis", path, x[i]);
    for (size_t j = 0; j < ny; j++)
        if (!isfinite(y[j]) || (ly && !(y[j] > 0)))
            return eeh_fail(err, EEH_E_INPUT, "plot '%s': y value %g not allowed on this axis", path, y[j]);
    int any = 0;
    for (size_t k = 0; k < nx * ny && !any; k++) any = isfinite(z[k]);
    if (!any) return eeh_fail(err, EEH_E_INPUT, "plot '%s': no finite value to plot", path);
    surf_ctx c = {style, x, y, z, nx, ny};
    return make_plot(g, path, write_surface, &c, err);
}
