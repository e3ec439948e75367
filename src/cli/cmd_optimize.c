/* cmd_optimize.c: `eeh optimize [PROBLEM]`, and the argument handling the
 * study runners share (`eeh scan`, `eeh pareto`).
 *
 *   eeh optimize|scan|pareto|calibrate [PROBLEM] [--out DIR] [--resume] [--quiet]
 *
 * Reports go to the working folder out/<problem name>/ (git-ignored)
 * unless --out says otherwise; results/ is written only by
 * .ci/regenerate-results (--out results/<name>).
 * Ctrl-C stops the study cleanly: the search is force-stopped, the
 * best-so-far report is written, the journal allows --resume. */
#include <math.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli/cli.h"
#include "cli/cmd_study.h"
#include "eeh/report.h"
#include "eeh/study.h"

/* The one piece of global state: a signal handler can only reach a global. */
static volatile sig_atomic_t interrupted;

static void on_sigint(int sig)
{
    (void)sig;
    interrupted = 1;
}

static const char *const names[] = {"optimize", "scan", "pareto", "calibrate"};

static int usage(int which)
{
    fprintf(stderr, "usage: eeh %s %s [--out DIR] [--resume] [--quiet] [--progress] [--format png|svg|pdf]\n", names[which],
            which == EEH_CMD_OPTIMIZE ? "[PROBLEM]" : "PROBLEM");
    return 2;
}

static const char *unit_of(const char *key)
{
    const char *u = eeh_param_unit(key);
    return strcmp(u, "1") ? u : "";
}

static int calibrate(const char *problem, const char *out, eeh_study_options *o);

int eeh_cmd_study_run(int which, int argc, char **argv)
{
    const char *problem = NULL, *out = NULL;
    eeh_study_options o = {0};
    for (int i = 1; i < argc; i++) {
        if (!strcmp(argv[i], "--resume")) o.resume = 1;
        else if (!strcmp(argv[i], "--quiet") || !strcmp(argv[i], "-q")) o.quiet = 1;
        else if (!strcmp(argv[i], "--progress")) o.progress = 1;
        else if (!strcmp(argv[i], "--format") && i + 1 < argc) o.plot_format = argv[++i];
        else if (!strcmp(argv[i], "--out") && i + 1 < argc) out = argv[++i];
        else if (!strcmp(argv[i], "--help") || !strcmp(argv[i], "-h")) return usage(which), 0;
        else if (argv[i][0] == '-') {
            fprintf(stderr, "eeh %s: unknown option '%s'\n", names[which], argv[i]);
            return usage(which);
        } else if (!problem) problem = argv[i];
        else return usage(which);
    }
    if (!problem && which != EEH_CMD_OPTIMIZE) return usage(which);
    if (o.plot_format && !eeh_plot_format_ok(o.plot_format))
        return eeh_cli_usage_error(names[which], "--format %s: allowed png, svg, pdf", o.plot_format);

    eeh_study st;
    eeh_error err = {0};
    if (which == EEH_CMD_CALIBRATE) return calibrate(problem, out, &o);
    if (eeh_study_load(&st, problem, &err)) return eeh_cli_error(&err);
    char dir[EEH_PATH_LEN + 16];
    if (out) snprintf(dir, sizeof dir, "%s", out);
    else eeh_cli_default_out(dir, sizeof dir, st.name, NULL);
    o.out_dir = dir;
    o.stop = &interrupted;

    struct sigaction sa, old;
    memset(&sa, 0, sizeof sa);
    sa.sa_handler = on_sigint;
    sa.sa_flags = (int)SA_RESETHAND; /* a second Ctrl-C ends the process */
    sigemptyset(&sa.sa_mask);
    sigaction(SIGINT, &sa, &old);

    eeh_study_result r;
    eeh_status s = which == EEH_CMD_OPTIMIZE ? eeh_study_optimize(&st, &o, &r, &err)
                   : which == EEH_CMD_SCAN   ? eeh_study_scan(&st, &o, &r, &err)
                                             : eeh_study_pareto(&st, &o, &r, &err);
    sigaction(SIGINT, &old, NULL);
    if (s) return eeh_cli_error(&err);
    if (o.quiet) {
        /* --quiet: nothing on success; an interruption or a study without a
         * successful evaluation is still said on stderr */
    } else if (which == EEH_CMD_PARETO) {
        printf("front: %zu non-dominated points (%ld dominated removed) between %s and %s\n", r.n_points,
               r.pareto_dominated, st.objective, st.objective2);
    } else if (r.found) {
        printf("%s%s:", which == EEH_CMD_SCAN ? "best scanned design" : "optimum",
               r.best.feasible ? "" : " (violates a constraint)");
        for (size_t i = 0; i < st.n_var; i++)
            printf("%s %s = %.8g%s%s", i ? "," : "", st.var[i].key, r.best.x[i], unit_of(st.var[i].key)[0] ? " " : "",
                   unit_of(st.var[i].key));
        printf("; %s = %.8g (%s)\n", st.objective, r.best.f, st.maximize ? "maximised" : "minimised");
        for (size_t k = 0; k < st.n_con; k++) printf("  %s = %.6g\n", st.con[k].figure, r.best.g[k]);
        for (size_t i = 0; i < st.n_var; i++) {
            int side = eeh_study_at_bound(&st, i, r.best.x[i]);
            char t[256];
            if (!side) continue;
            eeh_study_bound_text(&st, i, r.best.x[i], side, t, sizeof t);
            printf("  %s\n", t);
        }
    } else {
        printf("no successful evaluation before the interruption\n");
    }
    if (which == EEH_CMD_SCAN && !o.quiet) {
        long done = 0;
        for (size_t j = 0; j < r.n_points; j++) done += r.points[j].seq > 0;
        printf("%ld of %ld designs evaluated%s\n", done, r.planned, r.interrupted ? " (interrupted)" : "");
    }
    int wrote = r.found || which == EEH_CMD_PARETO;
    if (!o.quiet)
        printf("%ld evaluations simulated (%ld from the journal, %ld cache hits, %ld failed), %.2f s; %s%s%s\n",
               r.counts.simulated, r.counts.resumed, r.counts.cache_hits, r.counts.failed, r.wall_time,
               wrote ? "report in " : "no report written", wrote ? dir : "", wrote ? "/" : "");
    else if (!r.found)
        fprintf(stderr, "eeh %s: no successful evaluation; %s%s%s\n", names[which], wrote ? "report in " : "no report written",
                wrote ? dir : "", wrote ? "/" : "");
    int rc = r.interrupted ? 130 : (r.found ? 0 : 1);
    if (r.interrupted) fprintf(stderr, "eeh %s: interrupted; best so far reported; continue with --resume\n", names[which]);
    eeh_study_result_free(&r);
    return rc;
}

int eeh_cmd_optimize(int argc, char **argv) { return eeh_cmd_study_run(EEH_CMD_OPTIMIZE, argc, argv); }

int eeh_cmd_calibrate(int argc, char **argv) { return eeh_cmd_study_run(EEH_CMD_CALIBRATE, argc, argv); }

/* `eeh calibrate`: load, fit, print the parameters and the target table. */
static int calibrate(const char *problem, const char *out, eeh_study_options *o)
{
    eeh_error err = {0};
    eeh_calibration *c;
    if (eeh_calibration_load(&c, problem, &err)) return eeh_cli_error(&err);
    const eeh_study *st = eeh_calibration_study(c);
    char dir[EEH_PATH_LEN + 16];
    if (out) snprintf(dir, sizeof dir, "%s", out);
    else eeh_cli_default_out(dir, sizeof dir, st->name, NULL);
    o->out_dir = dir;
    o->stop = &interrupted;
    struct sigaction sa, old;
    memset(&sa, 0, sizeof sa);
    sa.sa_handler = on_sigint;
    sa.sa_flags = (int)SA_RESETHAND;
    sigemptyset(&sa.sa_mask);
    sigaction(SIGINT, &sa, &old);
    eeh_calibration_result *r = malloc(sizeof *r);
    eeh_status s = r ? eeh_study_calibrate(c, o, r, &err) : eeh_fail(&err, EEH_E_NOMEM, "out of memory");
    sigaction(SIGINT, &old, NULL);
    if (s) {
        free(r);
        eeh_calibration_free(c);
        return eeh_cli_error(&err);
    }
    if (r->found) {
        printf("calibrated%s:", r->confirmed ? " (two-way confirmed)" : "");
        for (size_t i = 0; i < st->n_var; i++)
            printf("%s %s = %.8g%s%s", i ? "," : "", st->var[i].key, r->best.x[i], unit_of(st->var[i].key)[0] ? " " : "",
                   unit_of(st->var[i].key));
        printf("; cost = %.6g\n", r->best.cost);
        printf("  %-24s %-14s %-14s %s\n", "target", "value", "fitted", "residual");
        for (size_t k = 0; k < eeh_calibration_n_targets(c); k++)
            printf("  %-24s %-14.6g %-14.6g %+.4f\n", eeh_calibration_target_name(c, k), eeh_calibration_target_value(c, k), r->best.fitted[k], r->best.residual[k]);
    } else {
        printf("no successful evaluation\n");
    }
    printf("%ld designs evaluated (%ld from the journal, %ld cache hits, %ld failed), %ld model runs, %.2f s; report in %s/\n",
           r->counts.simulated, r->counts.resumed, r->counts.cache_hits, r->counts.failed, r->runs, r->wall_time, dir);
    int rc = r->interrupted ? 130 : (r->found ? 0 : 1);
    if (r->interrupted) fprintf(stderr, "eeh calibrate: interrupted; best so far reported; continue with --resume\n");
    eeh_calibration_result_free(r);
    free(r);
    eeh_calibration_free(c);
    return rc;
}
