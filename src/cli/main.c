/* main.c: `eeh COMMAND ...` dispatch, --help, --version; in builds with
 * -DEEH_MPI=ON started by mpirun/srun: MPI_Init, the workers' serve loop
 * (ranks > 0), MPI_Finalize (docs/cluster.md). */
#include <signal.h>
#include <stdio.h>
#include <string.h>
#include <unistd.h>

#include "cli/cli.h"
#include "eeh/api.h"
#include "study/core/backend.h"
#include "study/study.h"
#ifdef EEH_MPI
#include "study/core/backend_mpi.h"
#endif

void eeh_cli_overview(FILE *fp)
{
    fputs("eeh: vehicle-track simulation with an elastic-lever electromagnetic energy harvester\n\n"
          "usage: eeh COMMAND [ARGS...]\n"
          "       eeh help COMMAND | eeh --help | eeh --version\n\ncommands:\n",
          fp);
    for (const eeh_cli_command *c = eeh_cli_commands; c->name; c++) fprintf(fp, "  %-14s %s\n", c->name, c->summary);
    fputs("\nProblem files: docs/problem-format.md; parameter keys: `eeh keys`.\n"
          "Exit status: 0 success, 1 runtime failure, 2 bad input.\n",
          fp);
}

static int run(int argc, char **argv);

#ifdef EEH_MPI
/* The study command a worker rank takes part in (it then parses the same
 * problem and serves rank 0's jobs), or NULL: the command runs on rank 0
 * alone (help, simulate, ...) and the workers only wait for the stop. The
 * same choice run() makes on rank 0. */
static const eeh_cli_command *mpi_study_command(int argc, char **argv)
{
    if (argc < 2) return NULL;
    const eeh_cli_command *c = eeh_study_kind_find(argv[1]) ? eeh_cli_find(argv[1]) : NULL;
    for (int i = 2; c && i < argc && strcmp(argv[i], "--"); i++)
        if (eeh_cli_is_help(argv[i])) c = NULL;
    return c;
}

/* Under mpirun/srun (docs/cluster.md): rank 0 runs the command as a plain
 * `eeh` would, with the other ranks as its backend; each other rank
 * parses the same command line with its output thrown away (rank 0 says
 * everything once) and serves. */
static int mpi_main(int argc, char **argv)
{
    int provided = 0, rank = 0, size = 1;
    MPI_Init_thread(&argc, &argv, MPI_THREAD_MULTIPLE, &provided);
    MPI_Comm_rank(MPI_COMM_WORLD, &rank);
    MPI_Comm_size(MPI_COMM_WORLD, &size);
    eeh_error err = {0};
    int rc = EEH_EXIT_OK, tty = -1;
    /* mpirun forwards SIGUSR1 to every rank: a stop request, which rank 0's
     * study command takes (cmd_optimize.c); nobody dies of it */
    signal(SIGUSR1, SIG_IGN);
    if (rank > 0) {
        tty = dup(2);
        if (!freopen("/dev/null", "w", stdout) || !freopen("/dev/null", "w", stderr)) { /* output is lost anyway */ }
    }
    if (provided < MPI_THREAD_SERIALIZED) {
        if (rank == 0) eeh_cli_print_error("mpirun: this MPI library cannot be called from several threads "
                                           "(MPI_THREAD_SERIALIZED); eeh needs it");
        rc = EEH_EXIT_RUNTIME;
    } else if (study_mpi_begin(MPI_COMM_WORLD, tty, &err)) {
        rc = rank == 0 ? eeh_cli_error(&err) : EEH_EXIT_INPUT;
    } else if (rank > 0) {
        const eeh_cli_command *c = mpi_study_command(argc, argv);
        signal(SIGXFSZ, SIG_IGN);
        if (c ? c->run(argc - 1, argv + 1) : study_mpi_serve(NULL, MPI_COMM_WORLD)) {
            /* a message this rank did not understand: rank 0 would wait
             * for it forever, so the job ends */
            if (tty >= 0) dprintf(tty, "eeh: MPI rank %d: unexpected message from rank 0; ending the job\n", rank);
            MPI_Abort(MPI_COMM_WORLD, EEH_EXIT_RUNTIME);
        }
    } else {
        rc = run(argc, argv);
        study_mpi_stop_workers(MPI_COMM_WORLD);
    }
    int lost = study_mpi_end(MPI_COMM_WORLD);
    if (tty >= 0) close(tty);
    if (!lost) MPI_Finalize(); /* else it would wait for the lost rank */
    return rc;
}
#endif

int main(int argc, char **argv)
{
#ifdef EEH_MPI
    /* only when started by mpirun/srun: a plain `eeh ...` of an MPI build
     * does not touch MPI */
    if (study_mpi_launched()) return mpi_main(argc, argv);
#else
    /* several ranks of a build without MPI would each run the whole
     * command and race for the output folder: say what is wrong (rank 0
     * says it, or every rank if the launcher does not say which it is) */
    int rank = -1, size = -1;
    int version = argc >= 2 && (!strcmp(argv[1], "--version") || !strcmp(argv[1], "-V"));
    if (study_launcher_env(&rank, &size) && size != 1 && !version) {
        if (rank <= 0) {
            char msg[400], of[48] = "";
            if (size > 1) snprintf(of, sizeof of, " (rank %d of %d)", rank < 0 ? 0 : rank, size);
            snprintf(msg, sizeof msg,
                     "this eeh was built without MPI but runs under an MPI launcher%s, where each rank would run the "
                     "whole command; run it without mpirun (-j N for threads), or build with -DEEH_MPI=ON "
                     "(docs/cluster.md)",
                     of);
            eeh_cli_print_error(msg);
        }
        return EEH_EXIT_INPUT;
    }
#endif
    return run(argc, argv);
}

static int run(int argc, char **argv)
{
    /* a write past a file-size limit (ulimit -f) fails with EFBIG and is
     * reported with the file's name, instead of killing eeh mid-record */
    signal(SIGXFSZ, SIG_IGN);
    if (argc < 2) {
        eeh_cli_overview(stderr);
        return EEH_EXIT_INPUT;
    }
    const char *cmd = argv[1];
    if (eeh_cli_is_help(cmd)) {
        eeh_cli_overview(stdout);
        return EEH_EXIT_OK;
    }
    if (strcmp(cmd, "--version") == 0 || strcmp(cmd, "-V") == 0) {
        char b[400];
        study_backends_text(b, sizeof b);
        printf("eeh %s\n%s\n", eeh_version(), b);
        return EEH_EXIT_OK;
    }
    if (strcmp(cmd, "help") == 0) {
        if (argc == 2) {
            eeh_cli_overview(stdout);
            return EEH_EXIT_OK;
        }
        /* hidden: the generators of the man page and the bash completion (gendoc.c) */
        if (argc == 3 && strcmp(argv[2], "--man") == 0) return eeh_cli_man(stdout);
        if (argc == 3 && strcmp(argv[2], "--bash-completion") == 0) return eeh_cli_bash_completion(stdout);
        if (strcmp(argv[2], "help") == 0) { /* help about help: a question, not an error */
            fputs("usage: eeh help [COMMAND]\n\nPrints the usage of COMMAND (as `eeh COMMAND --help`), or without\n"
                  "COMMAND the list of commands (as `eeh --help`). `man eeh` has them all.\n",
                  stdout);
            return EEH_EXIT_OK;
        }
        if (!eeh_cli_find(argv[2])) {
            char msg[400];
            snprintf(msg, sizeof msg, "help: unknown command '%.300s' (see `eeh --help`)", argv[2]);
            eeh_cli_print_error(msg);
            return EEH_EXIT_INPUT;
        }
        eeh_cli_print_usage(stdout, argv[2]);
        return EEH_EXIT_OK;
    }
    const eeh_cli_command *c = eeh_cli_find(cmd);
    if (!c) {
        char msg[400];
        snprintf(msg, sizeof msg, "unknown command '%.300s' (see `eeh --help`)", cmd);
        eeh_cli_print_error(msg);
        return EEH_EXIT_INPUT;
    }
    for (int i = 2; i < argc; i++) {
        if (strcmp(argv[i], "--") == 0) break;
        if (eeh_cli_is_help(argv[i])) {
            eeh_cli_print_usage(stdout, cmd);
            return EEH_EXIT_OK;
        }
    }
    return c->run(argc - 1, argv + 1);
}
