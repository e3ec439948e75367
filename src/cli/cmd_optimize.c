/* cmd_optimize.c: `eeh optimize [PROBLEM]`, and the argument handling the
 * study runners share (`eeh scan`, `eeh pareto`).
 *
 *   eeh optimize|scan|pareto|calibrate [PROBLEM] [--out DIR] [--resume] [--quiet] [--set K=V]...
 *                                      [-j N] [--progress] [--format png|svg|pdf]
 * (the options are parsed by eeh_cli_study_args, study_args.c)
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
#ifdef EEH_MPI
#include "study/backend_mpi.h"
#endif

/* The one piece of global state: a signal handler can only reach a global. */
static volatile sig_atomic_t interrupted;

static void on_sigint(int sig)
{
    (void)sig;
    interrupted = 1;
}

static const char *const names[] = {"optimize", "scan", "pareto", "calibrate"};

static const char *unit_of(const char *key)
{
    const char *u = eeh_param_unit(key);
    return strcmp(u, "1") ? u : "";
}

static int calibrate(const eeh_cli_study *a, eeh_study_options *o);

#ifdef EEH_MPI
/* ---- under mpirun/srun (main.c, docs/cluster.md) ---- */

enum { MPI_NONE = 0, MPI_RANK0 = 1, MPI_WORKER = 2 };

/* This process's part: not under MPI or a single rank (MPI_NONE: the
 * threads of [study] threads / -j), rank 0 of several, or a worker. */
static int mpi_role(void)
{
    int on = 0, rank = 0, size = 1;
    MPI_Initialized(&on);
    if (!on) return MPI_NONE;
    MPI_Comm_rank(MPI_COMM_WORLD, &rank);
    MPI_Comm_size(MPI_COMM_WORLD, &size);
    return size < 2 ? MPI_NONE : rank ? MPI_WORKER : MPI_RANK0;
}

/* Collective: every rank loaded the problem (loaded) with the same
 * problem hash (--set list included). */
static int mpi_same_problem(int loaded, uint64_t hash)
{
    uint64_t v[2] = {(uint64_t)(loaded != 0), hash}, lo[2], hi[2];
    MPI_Allreduce(v, lo, 2, MPI_UINT64_T, MPI_BAND, MPI_COMM_WORLD);
    MPI_Allreduce(v, hi, 2, MPI_UINT64_T, MPI_BOR, MPI_COMM_WORLD);
    return lo[0] == 1 && lo[1] == hi[1];
}

/* A worker rank: serve rank 0's jobs with the runner of the problem (st or
 * cal; both NULL: the problem did not load, or not as on rank 0). Its
 * messages go nowhere: rank 0 has the same ones. */
static int mpi_serve(const eeh_study *st, const eeh_calibration *cal)
{
    study_runner *r = NULL;
    eeh_error err = {0};
    if ((st || cal) && study_runner_create(&r, st, cal, NULL, NULL, NULL, &err)) r = NULL;
    int rc = study_mpi_serve(r, MPI_COMM_WORLD);
    study_runner_destroy(r);
    return rc;
}

/* Rank 0: the study's backend over every rank. */
typedef struct cli_mpi {
    study_runner *r;
    study_backend *b;
} cli_mpi;

static eeh_status mpi_begin(cli_mpi *m, const eeh_study *st, const eeh_calibration *cal, eeh_study_options *o,
                            eeh_error *err)
{
    memset(m, 0, sizeof *m);
    eeh_status s = study_runner_create(&m->r, st, cal, NULL, NULL, NULL, err);
    if (!s) s = study_backend_mpi(&m->b, m->r, MPI_COMM_WORLD, 1, err);
    if (!s) o->backend = m->b;
    return s;
}

static void mpi_end(cli_mpi *m)
{
    study_backend_destroy(m->b);
    study_runner_destroy(m->r);
    memset(m, 0, sizeof *m);
}

static eeh_status mpi_differs(const char *problem, eeh_error *err)
{
    return eeh_fail(err, EEH_E_INPUT,
                    "%s: the problem is not the same on every MPI rank (a file missing or different on some node); "
                    "every rank must read the same files at the same paths",
                    problem ? problem : "(built-in problem)");
}
#endif

int eeh_cmd_study_run(int which, int argc, char **argv)
{
    eeh_cli_study a;
#ifdef EEH_MPI
    int role = mpi_role();
    int pr = eeh_cli_study_args(&a, names[which], which != EEH_CMD_OPTIMIZE, argc, argv);
    if (pr) return role == MPI_WORKER ? study_mpi_serve(NULL, MPI_COMM_WORLD) : pr > 0 ? EEH_EXIT_OK : EEH_EXIT_INPUT;
#else
    int pr = eeh_cli_study_args(&a, names[which], which != EEH_CMD_OPTIMIZE, argc, argv);
    if (pr) return pr > 0 ? EEH_EXIT_OK : EEH_EXIT_INPUT;
#endif
    eeh_study_options o = a.o;

    eeh_study st;
    eeh_error err = {0};
    if (which == EEH_CMD_CALIBRATE) {
        int rc = calibrate(&a, &o);
        eeh_cli_study_free(&a);
        return rc;
    }
    eeh_status ls = eeh_cli_study_load(&a, &st, &err);
#ifdef EEH_MPI
    cli_mpi mpi = {0};
    if (role != MPI_NONE) {
        int same = mpi_same_problem(!ls, ls ? 0 : st.problem_hash);
        if (role == MPI_WORKER) {
            eeh_cli_study_free(&a);
            return mpi_serve(same ? &st : NULL, NULL);
        }
        if (!ls && !same) ls = mpi_differs(a.po.file, &err);
        if (!ls) ls = mpi_begin(&mpi, &st, NULL, &o, &err);
    }
#endif
    if (ls) {
        eeh_cli_study_free(&a);
        return eeh_cli_error(&err);
    }
    eeh_cli_plots(1); /* the report's plots need gnuplot: said once if it is missing */
    char dir[EEH_PATH_LEN + 16];
    if (a.out) snprintf(dir, sizeof dir, "%s", a.out);
    else eeh_cli_default_out(dir, sizeof dir, st.name, NULL);
    o.out_dir = dir;
    o.stop = &interrupted;

    struct sigaction sa, old;
    memset(&sa, 0, sizeof sa);
    sa.sa_handler = on_sigint;
    sa.sa_flags = (int)SA_RESETHAND; /* a second Ctrl-C ends the process */
    sigemptyset(&sa.sa_mask);
    sigaction(SIGINT, &sa, &old);
#ifdef EEH_MPI
    /* mpirun turns Ctrl-C into SIGTERM (the job ends); it forwards SIGUSR1,
     * which stops the study as Ctrl-C stops a plain eeh */
    struct sigaction old_usr1;
    if (role == MPI_RANK0) sigaction(SIGUSR1, &sa, &old_usr1);
#endif

    eeh_study_result r;
    eeh_status s = which == EEH_CMD_OPTIMIZE ? eeh_study_optimize(&st, &o, &r, &err)
                   : which == EEH_CMD_SCAN   ? eeh_study_scan(&st, &o, &r, &err)
                                             : eeh_study_pareto(&st, &o, &r, &err);
    sigaction(SIGINT, &old, NULL);
#ifdef EEH_MPI
    if (role == MPI_RANK0) sigaction(SIGUSR1, &old_usr1, NULL);
    mpi_end(&mpi);
#endif
    if (s) {
        eeh_study_locate(&st, &err);
        eeh_cli_study_free(&a);
        return eeh_cli_error(&err);
    }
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
        printf("%ld evaluations simulated (%ld from the journal, %ld cache hits, %ld failed), %.2f s on %d %s; %s%s%s\n",
               r.counts.simulated, r.counts.resumed, r.counts.cache_hits, r.counts.failed, r.wall_time,
               r.counts.workers, !strcmp(r.counts.backend, "mpi") ? (r.counts.workers == 1 ? "MPI rank" : "MPI ranks")
                                 : r.counts.workers == 1 ? "thread" : "threads",
               wrote ? "report in " : "no report written", wrote ? dir : "", wrote ? "/" : "");
    else if (!r.found)
        fprintf(stderr, "eeh %s: no successful evaluation; %s%s%s\n", names[which], wrote ? "report in " : "no report written",
                wrote ? dir : "", wrote ? "/" : "");
    int rc = r.interrupted ? 130 : (r.found ? 0 : 1);
    if (r.interrupted) fprintf(stderr, "eeh %s: interrupted; best so far reported; continue with --resume\n", names[which]);
    eeh_study_result_free(&r);
    eeh_cli_study_free(&a);
    return rc;
}

int eeh_cmd_optimize(int argc, char **argv) { return eeh_cmd_study_run(EEH_CMD_OPTIMIZE, argc, argv); }

int eeh_cmd_calibrate(int argc, char **argv) { return eeh_cmd_study_run(EEH_CMD_CALIBRATE, argc, argv); }

/* `eeh calibrate`: load (with --set, -j), fit, print the parameters and the target table. */
static int calibrate(const eeh_cli_study *a, eeh_study_options *o)
{
    eeh_error err = {0};
    eeh_calibration *c = NULL;
    const char *out = a->out, *problem = a->po.file;
    eeh_status ls = eeh_calibration_load(&c, problem, &err);
    for (size_t k = 0; ls == EEH_OK && k < a->po.n_sets; k++) ls = eeh_calibration_set(c, a->po.sets[k], &err);
    if (ls == EEH_OK && a->po.n_sets) ls = eeh_calibration_check_base(c, &err);
    if (ls == EEH_OK) eeh_calibration_set_threads(c, o->jobs);
#ifdef EEH_MPI
    cli_mpi mpi = {0};
    int role = mpi_role();
    if (role != MPI_NONE) {
        /* the hash covers the --set list: every rank must have the same one */
        int same = mpi_same_problem(!ls, ls ? 0 : eeh_calibration_study(c)->problem_hash);
        if (role == MPI_WORKER) {
            int rc = mpi_serve(NULL, same ? c : NULL);
            eeh_calibration_free(c);
            return rc;
        }
        if (!ls && !same) ls = mpi_differs(problem, &err);
        if (!ls) ls = mpi_begin(&mpi, NULL, c, o, &err);
    }
#endif
    if (ls) {
        eeh_calibration_free(c);
        return eeh_cli_error(&err);
    }
    eeh_cli_plots(1);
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
#ifdef EEH_MPI
    struct sigaction old_usr1;
    if (role == MPI_RANK0) sigaction(SIGUSR1, &sa, &old_usr1);
#endif
    eeh_calibration_result *r = malloc(sizeof *r);
    eeh_status s = r ? eeh_study_calibrate(c, o, r, &err) : eeh_fail(&err, EEH_E_NOMEM, "out of memory");
    sigaction(SIGINT, &old, NULL);
#ifdef EEH_MPI
    if (role == MPI_RANK0) sigaction(SIGUSR1, &old_usr1, NULL);
    mpi_end(&mpi);
#endif
    if (s) {
        free(r);
        eeh_calibration_free(c);
        return eeh_cli_error(&err);
    }
    if (o->quiet) {
        /* --quiet: nothing on success, as the other studies (no design at all
         * is an error, reported above; only a stop before the first can
         * leave nothing) */
    } else if (r->found) {
        printf("calibrated%s%s:", r->confirmed ? " (two-way confirmed)" : "", r->best.feasible ? "" : " (infeasible: contact lost or a constraint broken)");
        for (size_t i = 0; i < st->n_var; i++)
            printf("%s %s = %.8g%s%s", i ? "," : "", st->var[i].key, r->best.x[i], unit_of(st->var[i].key)[0] ? " " : "",
                   unit_of(st->var[i].key));
        printf("; cost = %.6g\n", r->best.cost);
        printf("  %-24s %-14s %-14s %-10s %s\n", "target", "value", "fitted", "error", "residual");
        for (size_t k = 0; k < eeh_calibration_n_targets(c); k++) {
            /* a weight-0 target is reported, not fitted: its miss is in the
             * error column, its residual (0, it adds nothing) is not shown */
            double v = eeh_calibration_target_value(c, k), miss = 100 * (r->best.fitted[k] / v - 1);
            char res[32], er[32];
            if (eeh_calibration_target_weight(c, k) > 0) snprintf(res, sizeof res, "%+.4f", r->best.residual[k]);
            else snprintf(res, sizeof res, "report only");
            snprintf(er, sizeof er, "%+.1f %%", miss);
            printf("  %-24s %-14.6g %-14.6g %-10s %s\n", eeh_calibration_target_name(c, k), v, r->best.fitted[k], er, res);
        }
        if (r->n_choices) { /* discrete variables: one fit per choice, the best is the fit */
            printf("  %-40s %-14s %-9s %s\n", "choice", "cost", "feasible", "designs");
            for (size_t q = 0; q < r->n_choices; q++) {
                const eeh_calibration_choice *h = &r->choices[q];
                char cost[32];
                if (h->found) snprintf(cost, sizeof cost, "%.6g", h->cost);
                else snprintf(cost, sizeof cost, "none");
                printf("  %-40s %-14s %-9s %ld%s\n", h->folder, cost, h->feasible ? "yes" : "no", h->designs,
                       (long)q == r->choice ? "  <- the fit" : "");
            }
        }
    } else {
        printf("no design evaluated (stopped before the first)\n");
    }
    if (!o->quiet)
        printf("%ld designs evaluated (%ld from the journal, %ld cache hits, %ld failed, %ld infeasible), %ld model runs, "
               "%.2f s; report in %s/\n",
               r->counts.simulated, r->counts.resumed, r->counts.cache_hits, r->counts.failed, r->infeasible, r->runs,
               r->wall_time, dir);
    int rc = r->interrupted ? 130 : (r->found ? 0 : 1);
    if (r->interrupted) fprintf(stderr, "eeh calibrate: interrupted; best so far reported; continue with --resume\n");
    eeh_calibration_result_free(r);
    free(r);
    eeh_calibration_free(c);
    return rc;
}
