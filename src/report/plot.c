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

/* A gnuplot double-quoted string. */
static void put_str(FILE *fp, const char *s)
{
    fputc('"', fp);
    for (; s && *s; s++) {
        if (*s == '"' || *s == '\\') fputc('\\', fp);
        fputc(*s == '\n' ? ' ' : *s, fp);
    }
    fputc('"', fp);
}

static void script_head(FILE *fp, const plot_files *pf, const eeh_plot_style *st)
{
    fprintf(fp, "# Written by eeh %s. Redraw with `gnuplot %s` in this directory.\n", eeh_version(), pf->gp_base);
    fprintf(fp, "if (!exists(\"outfile\")) outfile = '%s'\n", pf->out_base);
    fprintf(fp, "if (!exists(\"datafile\")) datafile = '%s'\n", pf->dat_base);
    int tall = st && st->lower_panel;
    if (pf->svg) fprintf(fp, "set terminal svg size 1000,%d dynamic noenhanced font 'sans,12'\n", tall ? 800 : 600);
    else if (pf->pdf) fprintf(fp, "set terminal pdfcairo size 10in,%din noenhanced font 'sans,10'\n", tall ? 8 : 6);
    else fprintf(fp, "set terminal pngcairo size 1000,%d noenhanced font 'sans,10'\n", tall ? 800 : 600);
    /* a compact legend in one row above the plot: it takes no width from the data */
    fputs("set output outfile\nset grid\nset key above horizontal samplen 2 spacing 1 font ',9'\n", fp);
    if (st && st->title) fputs("set title ", fp), put_str(fp, st->title), fputc('\n', fp);
    if (st && st->xlabel) fputs("set xlabel ", fp), put_str(fp, st->xlabel), fputc('\n', fp);
    if (st && st->ylabel) fputs("set ylabel ", fp), put_str(fp, st->ylabel), fputc('\n', fp);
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

typedef eeh_status (*write_fn)(FILE *dat, FILE *gp, const void *ctx, eeh_error *err);

/* The common frame: files into a group, gnuplot, commit. */
static eeh_status make_plot(eeh_commit *g, const char *path, const eeh_plot_style *style, write_fn write,
                            const void *ctx, eeh_error *err)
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
    if (!st) {
        script_head(gp, &pf, style);
        st = write(dat, gp, ctx, err);
    }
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
 * log) on each side, instead of gnuplot's whole decades. */
static void fit_log(FILE *gp, const eeh_plot_series *s, size_t k0, size_t k1, int coord)
{
    double lo = 0, hi = 0;
    if (!pos_range(s, k0, k1, coord, &lo, &hi)) return;
    double f = hi > lo ? pow(hi / lo, 0.03) : 1.2;
    fprintf(gp, "set %srange [%.9g:%.9g]\n", coord ? "y" : "x", lo / f, hi * f);
}

static void plot_cmd(FILE *gp, const eeh_plot_style *st, const eeh_plot_series *s, size_t k0, size_t k1, int ref)
{
    const char *dflt = st && st->points ? "linespoints pt 7 ps 0.6 lw 1.5" : "lines lw 1.5";
    int labelled = ref && st && st->has_ref && st->ref_label && st->ref_label[0];
    for (size_t k = k0; k < k1; k++) labelled |= s[k].label && s[k].label[0];
    fputs(labelled ? "set key on\n" : "set key off\n", gp);
    fputs("plot ", gp);
    for (size_t k = k0; k < k1; k++) {
        const char *with = dflt;
        switch (st && st->draw ? st->draw[k] : EEH_DRAW_DEFAULT) {
        case EEH_DRAW_LINES: with = "lines lw 1.5"; break;
        case EEH_DRAW_POINTS: with = "points pt 7 ps 0.5"; break;
        case EEH_DRAW_LINESPOINTS: with = "linespoints pt 7 ps 0.6 lw 1.5"; break;
        case EEH_DRAW_STEPS: with = "steps lw 2"; break;
        case EEH_DRAW_MARKER: with = "points pt 7 ps 2"; break;
        default: break;
        }
        fprintf(gp, "%sdatafile index %zu using 1:2 with %s title ", k > k0 ? ", \\\n     " : "", k, with);
        put_str(gp, s[k].label ? s[k].label : "");
    }
    if (ref && st && st->has_ref) {
        fprintf(gp, "%s%.17g with lines dt 2 lw 1.5 lc rgb 'black' title ", k1 > k0 ? ", \\\n     " : "", st->yref);
        put_str(gp, st->ref_label ? st->ref_label : "");
    }
    fputc('\n', gp);
}

static eeh_status write_lines(FILE *dat, FILE *gp, const void *vctx, eeh_error *err)
{
    const lines_ctx *c = vctx;
    (void)err;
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
    if (st && st->has_xband) {
        fprintf(gp, "set object 1 rect from %.17g, graph 0 to %.17g, graph 1 behind fc rgb '#e6e6e6' fs solid 1.0 noborder\n",
                st->xband0, st->xband1);
        if (st->xband_label) {
            fprintf(gp, "set label 1 ");
            put_str(gp, st->xband_label);
            fprintf(gp, " at %.17g, graph 0.96 offset 0.5,0 front font ',9'\n", st->xband0);
        }
    }
    if (!lower) {
        if (st && st->logy) fit_log(gp, c->s, 0, c->n, 1);
        plot_cmd(gp, st, c->s, 0, c->n, 1);
        return EEH_OK;
    }
    /* two panels on one x axis: the series above, the last `lower` below */
    fputs("set multiplot\nset lmargin 12\nset rmargin 4\n"
          "set size 1,0.64\nset origin 0,0.36\nset bmargin 1\nset format x ''\nset xlabel ''\n"
          "set key above horizontal\n", gp);
    if (st->logy) fit_log(gp, c->s, 0, top, 1);
    plot_cmd(gp, st, c->s, 0, top, 1);
    fputs("set size 1,0.36\nset origin 0,0\nset tmargin 0.5\nset bmargin\nset format x '% h'\nunset title\n"
          "unset label 1\nunset logscale y\nset autoscale y\n", gp);
    if (st->xlabel) fputs("set xlabel ", gp), put_str(gp, st->xlabel), fputc('\n', gp);
    fputs("set ylabel ", gp), put_str(gp, st->ylabel2 ? st->ylabel2 : ""), fputc('\n', gp);
    plot_cmd(gp, st, c->s, top, c->n, 0);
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
    return make_plot(g, path, style, write_lines, &c, err);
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

static eeh_status write_surface(FILE *dat, FILE *gp, const void *vctx, eeh_error *err)
{
    const surf_ctx *c = vctx;
    (void)err;
    int lx = c->style && c->style->logx, ly = c->style && c->style->logy;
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
    if (c->style && c->style->zlabel) fputs("set cblabel ", gp), put_str(gp, c->style->zlabel), fputc('\n', gp);
    fputs("set view map\nset pm3d map corners2color c1\nset key off\nset grid front\n"
          "set autoscale xfix\nset autoscale yfix\n"
          "set palette defined (0 '#440154', 1 '#3b528b', 2 '#21918c', 3 '#5ec962', 4 '#fde725')\n"
          "splot datafile using 1:2:3 with pm3d notitle\n",
          gp);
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
    return make_plot(g, path, style, write_surface, &c, err);
}
