/* common.c: helpers shared by the subcommands (errors, options, problem). */
#include <errno.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>
#include <sys/ioctl.h>
#include <time.h>
#include <unistd.h>

#include "cli/cli.h"
#include "eeh/report.h"
#include "report/json.h"

void eeh_cli_print_error(const char *msg)
{
    const unsigned char *m = (const unsigned char *)msg;
    fputs("eeh: ", stderr);
    for (size_t i = 0; m[i]; i++) {
        /* C0 controls, DEL and the C1 controls (UTF-8 C2 80..C2 9F) are
         * shown as \xNN: an echoed value must not drive the terminal. */
        if (m[i] < 0x20 || m[i] == 0x7f) fprintf(stderr, "\\x%02x", m[i]);
        else if (m[i] == 0xc2 && m[i + 1] >= 0x80 && m[i + 1] <= 0x9f) fprintf(stderr, "\\xc2\\x%02x", m[++i]);
        else if (m[i] == '\\' && m[i + 1] == 'x') fputs("\\\\", stderr); /* keep \xNN unambiguous */
        else fputc(m[i], stderr);
    }
    fputc('\n', stderr);
}

eeh_status eeh_cli_stdout_json(const json_t *doc, eeh_error *err)
{
    errno = 0;
    if (eeh_json_write(stdout, doc, err) || fflush(stdout) != 0)
        return eeh_fail(err, EEH_E_IO, "cannot write the JSON to stdout: %s", strerror(errno ? errno : EIO));
    return EEH_OK;
}
#include "eeh/sim.h"

int eeh_cli_error(const eeh_error *err)
{
    eeh_cli_print_error(err->msg[0] ? err->msg : eeh_status_name(err->status));
    return err->status == EEH_E_INPUT ? EEH_EXIT_INPUT : EEH_EXIT_RUNTIME;
}

int eeh_cli_usage_error(const char *cmd, const char *fmt, ...)
{
    char msg[512];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(msg, sizeof msg, fmt, ap);
    va_end(ap);
    char line[700];
    snprintf(line, sizeof line, "%s: %s (see `eeh help %s`)", cmd, msg, cmd);
    eeh_cli_print_error(line);
    return EEH_EXIT_INPUT;
}

int eeh_cli_flag(const char *arg, const char *name) { return strcmp(arg, name) == 0; }
int eeh_cli_width(FILE *fp)
{
    struct winsize ws;
    int fd = fileno(fp);
    if (fd >= 0 && isatty(fd) && ioctl(fd, TIOCGWINSZ, &ws) == 0 && ws.ws_col >= 40) return ws.ws_col;
    return 80;
}
void eeh_cli_wrap(FILE *fp, const char *text, int col, int indent, int width)
{
    int c = col, fresh = 1;
    for (const char *p = text ? text : ""; *p;) {
        while (*p == ' ') p++;
        size_t w = strcspn(p, " ");
        if (!w) break;
        int cols = 0; /* columns, not bytes: UTF-8 continuation bytes take none */
        for (size_t k = 0; k < w; k++) cols += ((unsigned char)p[k] & 0xc0) != 0x80;
        if (!fresh && c + 1 + cols > width) {
            fprintf(fp, "\n%*s", indent, "");
            c = indent;
            fresh = 1;
        }
        if (!fresh) fputc(' ', fp), c++;
        fwrite(p, 1, w, fp);
        c += cols;
        fresh = 0;
        p += w;
    }
    fputc('\n', fp);
}

int eeh_cli_style(const char *cmd, const char *value, int *paper)
{
    if (!strcmp(value, "paper") || !strcmp(value, "screen")) {
        *paper = !strcmp(value, "paper");
        return 1;
    }
    eeh_cli_usage_error(cmd, "--style %s: allowed paper, screen", value);
    return -1;
}
int eeh_cli_is_help(const char *arg) { return strcmp(arg, "-h") == 0 || strcmp(arg, "--help") == 0; }

int eeh_cli_value(int argc, char **argv, int *i, const char *name, const char **value)
{
    const char *a = argv[*i];
    size_t n = strlen(name);
    if (strncmp(a, name, n) != 0) return 0;
    if (a[n] == '=') {
        *value = a + n + 1;
        return 1;
    }
    if (a[n] != '\0') return 0;
    /* "--out --resume" is a missing value, not a directory named --resume
     * (such a value can still be given as --out=--resume) */
    if (*i + 1 >= argc || strncmp(argv[*i + 1], "--", 2) == 0) {
        eeh_cli_usage_error(argv[0], "option %s needs a value", name);
        return -1;
    }
    *value = argv[++*i];
    return 1;
}

int eeh_cli_default_out(char *dir, size_t n, const char *problem, const char *sub)
{
    int k = sub ? snprintf(dir, n, "%s/%s/%s", EEH_CLI_OUT_ROOT, problem, sub)
                : snprintf(dir, n, "%s/%s", EEH_CLI_OUT_ROOT, problem);
    return k < 0 || (size_t)k >= n ? -1 : 0;
}

void eeh_cli_print_usage(FILE *fp, const char *cmd)
{
    const eeh_cli_command *c = eeh_cli_find(cmd);
    if (c) fprintf(fp, "eeh %s: %s\n\n%s", c->name, c->summary, c->usage);
}

int eeh_cli_problem_arg(eeh_cli_problem *po, const char *cmd, int argc, char **argv, int *i)
{
    const char *v;
    if (!po->dashdash && strcmp(argv[*i], "--") == 0) return po->dashdash = 1;
    int r = po->dashdash ? 0 : eeh_cli_value(argc, argv, i, "--set", &v);
    if (r < 0) return -1;
    if (r > 0) {
        const char **s = realloc(po->sets, (po->n_sets + 1) * sizeof *s);
        if (!s) {
            fprintf(stderr, "eeh: out of memory\n");
            return -1;
        }
        po->sets = s;
        po->sets[po->n_sets++] = v;
        return 1;
    }
    if (!po->dashdash && argv[*i][0] == '-' && argv[*i][1] != '\0') return 0;
    if (po->file) {
        eeh_cli_usage_error(cmd, "more than one problem file ('%s' and '%s')", po->file, argv[*i]);
        return -1;
    }
    po->file = argv[*i];
    return 1;
}

void eeh_cli_problem_free(eeh_cli_problem *po)
{
    free(po->sets);
    po->sets = NULL;
    po->n_sets = 0;
}

eeh_status eeh_cli_problem_load(const eeh_cli_problem *po, eeh_problem *pb, eeh_error *err)
{
    eeh_problem_init(pb);
    eeh_status st;
    if (po->file && (st = eeh_problem_read(pb, po->file, err)) != EEH_OK) return st;
    for (size_t k = 0; k < po->n_sets; k++)
        if ((st = eeh_problem_set(pb, po->sets[k], err)) != EEH_OK) return st;
    if (po->n_sets && (st = eeh_params_check(&pb->params, err)) != EEH_OK) {
        char before[sizeof err->msg];
        memcpy(before, err->msg, sizeof before);
        eeh_problem_locate(pb, err);
        if (strcmp(before, err->msg) == 0) eeh_error_prefix(err, "after --set: ");
        return st;
    }
    return EEH_OK;
}

static double mono_now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

eeh_status eeh_cli_plan(const char *cmd, const eeh_params *p, int quiet, int *show_progress, eeh_error *err)
{
    *show_progress = 0;
    eeh_run_plan pl;
    eeh_status st = eeh_run_plan_get(p, &pl, err);
    if (st != EEH_OK || pl.runs == 0) return st;
    double steps = pl.steps * pl.runs;
    if (steps < EEH_CLI_LONG_STEPS && pl.seconds < EEH_CLI_LONG_SECONDS) return EEH_OK;
    if (quiet) return EEH_OK;
    /* every input error before the notice: build (and drop) the model, which
     * reads a csv profile and checks what only the mesh knows (a fraction of
     * a second against the run announced) */
    if ((st = eeh_run_check(p, err)) != EEH_OK) return st;
    fprintf(stderr,
            "eeh: %s: a long run: %.3g steps x %d run%s (%.3g s simulated each, ~%.0f DOFs), estimated %.0f s "
            "at %.2g s per DOF and step, %.2g GB of recorded trace per run (solver.max_memory %.2g GB)\n",
            cmd, pl.steps, pl.runs, pl.runs > 1 ? "s" : "", pl.t_end, pl.dofs, pl.seconds, EEH_SECONDS_PER_DOF_STEP,
            pl.trace_bytes / 1e9, p->max_memory / 1e9);
    *show_progress = isatty(STDERR_FILENO);
    return EEH_OK;
}

void eeh_cli_progress_draw(void *ctx, const char *run, double t, double t_end)
{
    eeh_cli_progress *pr = ctx;
    double now = mono_now();
    if (pr->t_start == 0) pr->t_start = pr->t_shown = now;
    if (now - pr->t_shown < 0.5) return;
    pr->t_shown = now;
    double f = t_end > 0 ? t / t_end : 0;
    if (pr->run != run) { /* a new run: its own clock */
        pr->run = run;
        pr->t_run = now;
    }
    double el = now - pr->t_run;
    fprintf(stderr, "\reeh: %s: %3.0f %% (t = %.4g of %.4g s), %.0f s elapsed, ~%.0f s left in this run\033[K", run,
            100 * f, t, t_end, el, f > 0 ? el * (1 - f) / f : 0.0);
    fflush(stderr);
    pr->shown = 1;
}

void eeh_cli_progress_end(eeh_cli_progress *pr)
{
    if (pr->shown) fprintf(stderr, "\r\033[K");
    pr->shown = 0;
}

int eeh_cli_plots(int wanted)
{
    if (!wanted || eeh_plot_gnuplot_found()) return wanted;
    fprintf(stderr, "eeh: warning: gnuplot not found in PATH: the plots are left out, every other file is written "
                    "(install gnuplot-nox for them)\n");
    return 0;
}

void eeh_cli_warnings(const eeh_summary *s)
{
    char w[8][EEH_WARNING_LEN];
    size_t n = eeh_summary_warnings(s, w, 8);
    for (size_t i = 0; i < n && i < 8; i++) fprintf(stderr, "eeh: warning: %s\n", w[i]);
}
