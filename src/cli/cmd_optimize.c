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
#include "study/study.h"
#ifdef EEH_MPI
#include "study/core/backend_mpi.h"
#endif

/* The one piece of global state: a signal handler can only reach a global. */
static volatile sig_atomic_t interrupted;

static void on_sigint(int sig)
{
    (void)sig;
    interrupted = 1;
}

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

/* A worker rank: serve rank 0's jobs with the runner of the problem (NULL:
 * the problem did not load, or not as on rank 0). Its messages go nowhere:
 * rank 0 has the same ones. */
static int mpi_serve(const study_problem *pb)
{
    study_runner *r = NULL;
    eeh_error err = {0};
    study_kind_jobs kj = pb ? eeh_study_problem_jobs(pb) : (study_kind_jobs){0};
    if (pb && study_runner_create(&r, pb->st, &kj, NULL, NULL, NULL, &err)) r = NULL;
    int rc = study_mpi_serve(r, MPI_COMM_WORLD);
    study_runner_destroy(r);
    return rc;
}

/* Rank 0: the study's backend over every rank. */
typedef struct cli_mpi {
    study_runner *r;
    study_backend *b;
} cli_mpi;

static eeh_status mpi_begin(cli_mpi *m, const study_problem *pb, eeh_study_options *o, eeh_error *err)
{
    memset(m, 0, sizeof *m);
    study_kind_jobs kj = eeh_study_problem_jobs(pb);
    eeh_status s = study_runner_create(&m->r, pb->st, &kj, NULL, NULL, NULL, err);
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

int eeh_cmd_study(int argc, char **argv)
{
    const eeh_study_kind *k = eeh_study_kind_find(argv[0]);
    if (!k) return eeh_cli_usage_error(argv[0], "not a study kind"), EEH_EXIT_INPUT;
    eeh_cli_study a;
#ifdef EEH_MPI
    int role = mpi_role();
    int pr = eeh_cli_study_args(&a, k->name, !k->builtin, argc, argv);
    if (pr) return role == MPI_WORKER ? study_mpi_serve(NULL, MPI_COMM_WORLD) : pr > 0 ? EEH_EXIT_OK : EEH_EXIT_INPUT;
#else
    int pr = eeh_cli_study_args(&a, k->name, !k->builtin, argc, argv);
    if (pr) return pr > 0 ? EEH_EXIT_OK : EEH_EXIT_INPUT;
#endif
    eeh_study_options o = a.o;

    study_problem pb;
    eeh_error err = {0};
    eeh_status ls = eeh_study_problem_load(&pb, k, a.po.file, (const char *const *)a.po.sets, a.po.n_sets, o.jobs, &err);
#ifdef EEH_MPI
    cli_mpi mpi = {0};
    if (role != MPI_NONE) {
        /* the hash covers the --set list: every rank must have the same one */
        int same = mpi_same_problem(!ls, ls ? 0 : pb.st->problem_hash);
        if (role == MPI_WORKER) {
            int rc = mpi_serve(!ls && same ? &pb : NULL);
            eeh_study_problem_free(&pb);
            eeh_cli_study_free(&a);
            return rc;
        }
        if (!ls && !same) ls = mpi_differs(a.po.file, &err);
        if (!ls) ls = mpi_begin(&mpi, &pb, &o, &err);
    }
#endif
    if (ls) {
        eeh_study_problem_free(&pb);
        eeh_cli_study_free(&a);
        return eeh_cli_error(&err);
    }
    eeh_cli_plots(1); /* the report's plots need gnuplot: said once if it is missing */
    char dir[EEH_PATH_LEN + 16];
    if (a.out) snprintf(dir, sizeof dir, "%s", a.out);
    else eeh_cli_default_out(dir, sizeof dir, pb.st->name, NULL);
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

    study_outcome oc;
    eeh_status s = eeh_study_run(&pb, &o, stdout, &oc, &err);
    sigaction(SIGINT, &old, NULL);
#ifdef EEH_MPI
    if (role == MPI_RANK0) sigaction(SIGUSR1, &old_usr1, NULL);
    mpi_end(&mpi);
#endif
    if (s) {
        if (k->locate) eeh_study_locate(pb.st, &err);
        eeh_study_problem_free(&pb);
        eeh_cli_study_free(&a);
        return eeh_cli_error(&err);
    }
    int rc = oc.interrupted ? 130 : (oc.found ? 0 : 1);
    if (oc.interrupted) fprintf(stderr, "eeh %s: interrupted; best so far reported; continue with --resume\n", k->name);
    eeh_study_problem_free(&pb);
    eeh_cli_study_free(&a);
    return rc;
}
