/* common.c: helpers shared by the subcommands (errors, options, problem). */
#include <errno.h>
#include <getopt.h>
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
    /* The line is built whole and written with one fwrite: stderr is
     * unbuffered, so a character at a time was one write(2) each, and under
     * a launcher that forwards the streams (mpirun) its own lines could
     * land inside ours (tests/scripts/mpi_without_mpi.sh saw "eeh: " cut
     * from its message by mpirun's banner). */
    const unsigned char *m = (const unsigned char *)msg;
    size_t n = strlen(msg);
    char *line = malloc(4 * n + 8); /* each byte becomes at most \xNN (4), then "eeh: " and '\n' */
    if (!line) { /* no memory: the message unescaped rather than none */
        fprintf(stderr, "eeh: %s\n", msg);
        return;
    }
    memcpy(line, "eeh: ", 5);
    size_t k = 5;
    for (size_t i = 0; m[i]; i++) {
        /* C0 controls, DEL and the C1 controls (UTF-8 C2 80..C2 9F) are
         * shown as \xNN: an echoed value must not drive the terminal. */
        if (m[i] < 0x20 || m[i] == 0x7f) k += (size_t)snprintf(line + k, 5, "\\x%02x", m[i]);
        else if (m[i] == 0xc2 && m[i + 1] >= 0x80 && m[i + 1] <= 0x9f) {
            k += (size_t)snprintf(line + k, 9, "\\xc2\\x%02x", m[i + 1]);
            i++;
        } else if (m[i] == '\\' && m[i + 1] == 'x') {
            line[k++] = '\\'; /* keep \xNN unambiguous */
            line[k++] = '\\';
        } else line[k++] = (char)m[i];
    }
    line[k++] = '\n';
    fwrite(line, 1, k, stderr);
    free(line);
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

/* The getopt_long value of opts[k]: its letter, or 256 + k for a long-only
 * option ('h' is --help). */
#define OPT_HELP (-2)
static int opt_val(const eeh_cli_opt *opts, size_t k) { return opts[k].letter ? opts[k].letter : 256 + (int)k; }
static int opt_index(const eeh_cli_opt *opts, size_t n, int val)
{
    if (val == 'h') return OPT_HELP;
    for (size_t k = 0; k < n; k++)
        if (opt_val(opts, k) == val) return (int)k;
    return -1;
}

/* The message of a refused long option argv text a ("--pl" ambiguous, "--x" unknown). */
static int long_refused(const char *cmd, const char *a, const eeh_cli_opt *opts, size_t n)
{
    const char *name = a + 2;
    size_t len = strcspn(name, "=");
    char cand[400] = "";
    int hits = 0;
    for (size_t k = 0; k <= n; k++) {
        const char *o = k < n ? opts[k].name : "help";
        if (len && strncmp(o, name, len) == 0) {
            size_t u = strlen(cand);
            snprintf(cand + u, sizeof cand - u, "%s--%s", hits++ ? ", " : "", o);
        }
    }
    if (hits > 1) return eeh_cli_usage_error(cmd, "ambiguous option '%.*s' (could be %s)", (int)(len + 2), a, cand);
    return eeh_cli_usage_error(cmd, "unknown option '%s'", a);
}

int eeh_cli_parse(int argc, char **argv, const eeh_cli_opt *opts, size_t n, eeh_cli_opt_fn opt,
                  eeh_cli_operand_fn operand, void *user)
{
    const char *cmd = argv[0];
    /* getopt_long's tables: "-" = operands returned in order (code 1), ":" =
     * a missing value returned as ':' (messages are ours: opterr = 0) */
    char shorts[2 * 64 + 4] = "-:h";
    struct option *lo = calloc(n + 2, sizeof *lo);
    if (!lo) {
        eeh_cli_print_error("out of memory");
        return -1;
    }
    size_t ns = strlen(shorts);
    for (size_t k = 0; k < n; k++) {
        lo[k] = (struct option){opts[k].name, opts[k].value ? required_argument : no_argument, NULL, opt_val(opts, k)};
        if (opts[k].letter && ns + 2 < sizeof shorts) {
            shorts[ns++] = opts[k].letter;
            if (opts[k].value) shorts[ns++] = ':';
            shorts[ns] = '\0';
        }
    }
    lo[n] = (struct option){"help", no_argument, NULL, 'h'};
    int rc = 0, c;
    optind = 0; /* glibc: a full re-initialisation (a second parse in one process) */
    opterr = 0;
    while (rc == 0 && (c = getopt_long(argc, argv, shorts, lo, NULL)) != -1) {
        const char *prev = argv[optind - 1];
        int k = opt_index(opts, n, c == '?' || c == ':' ? optopt : c);
        if (c == 1) {
            rc = operand ? operand(user, optarg)
                         : -eeh_cli_usage_error(cmd, "unexpected argument '%s'", optarg);
        } else if (c == '?' && optopt == 0) {
            rc = -long_refused(cmd, prev, opts, n);
        } else if (c == '?' && k != -1) { /* --flag=VALUE */
            rc = -eeh_cli_usage_error(cmd, "option --%s takes no value", k == OPT_HELP ? "help" : opts[k].name);
        } else if (c == '?') {
            rc = -eeh_cli_usage_error(cmd, "unknown option '-%c'", optopt);
        } else if (c == ':' || (optarg && optarg == prev && strncmp(optarg, "--", 2) == 0)) {
            /* a missing value; "--out --resume" is one too, not a directory
             * named --resume (such a value can still be given as
             * --out=--resume). Named as it was given, long or short. */
            const char *given = c == ':' ? prev : argv[optind - 2];
            if (strncmp(given, "--", 2) == 0) rc = -eeh_cli_usage_error(cmd, "option --%s needs a value", opts[k].name);
            else rc = -eeh_cli_usage_error(cmd, "option -%c needs a value", opts[k].letter);
        } else if (k == OPT_HELP) {
            eeh_cli_print_usage(stdout, cmd);
            rc = 1;
        } else {
            rc = opt(user, k, optarg);
        }
    }
    for (int i = optind; rc == 0 && i < argc; i++) /* after "--" */
        rc = operand ? operand(user, argv[i]) : -eeh_cli_usage_error(cmd, "unexpected argument '%s'", argv[i]);
    free(lo);
    return rc > 0 ? 1 : rc < 0 ? -1 : 0;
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

int eeh_cli_problem_set(eeh_cli_problem *po, const char *value)
{
    const char **s = realloc(po->sets, (po->n_sets + 1) * sizeof *s);
    if (!s) {
        eeh_cli_print_error("out of memory");
        return -1;
    }
    po->sets = s;
    po->sets[po->n_sets++] = value;
    return 0;
}

int eeh_cli_problem_file(eeh_cli_problem *po, const char *cmd, const char *arg)
{
    if (po->file) return -eeh_cli_usage_error(cmd, "more than one problem file ('%s' and '%s')", po->file, arg);
    po->file = arg;
    return 0;
}

void eeh_cli_problem_free(eeh_cli_problem *po)
{
    free(po->sets);
    po->sets = NULL;
    po->n_sets = 0;
}

eeh_status eeh_cli_problem_load(const eeh_cli_problem *po, eeh_problem *pb, eeh_error *err)
{
    eeh_problem_create(pb);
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
