/* study/core/backend_mpi.h: the MPI backend of study/core/backend.h (built only with
 * -DEEH_MPI=ON; not public).
 *
 * Rank protocol (docs/cluster.md). Every rank runs the same command line.
 * Rank 0 runs the command as without MPI and alone owns the output folder
 * (lock, journal, cache, reports, messages). Every other rank parses the
 * same problem with the same options, builds the same runner from it
 * (study_runner_create) and then only serves: it receives jobs
 * (sequence number, study_job), runs each with study_runner_run on its one
 * evaluator, sends back (sequence number, study_result), and stops when rank
 * 0 says so. Workers write no file and print nothing; the error of a job on
 * a worker reaches rank 0 as that job's result (status, message: its
 * journal reason). Job and result travel as their bytes (plain data, one
 * binary: study_mpi_begin checks the ranks agree), so a result is
 * bit-identical wherever the job ran.
 *
 * Rank 0 runs jobs too, on one thread of its own, while the calling thread
 * hands jobs to the other ranks (one in flight per rank) and collects their
 * results: N ranks run N jobs at once; rank 0 takes the first job of each
 * batch, so a serial search runs there without a message. Only the calling thread makes MPI
 * calls of the backend (it need not be the main thread; the watch thread
 * makes its own). Waits
 * poll (MPI_Iprobe, MPI_Test) with a short sleep, so a waiting rank does not
 * spin a core that a busy one needs.
 *
 * Faults (docs/cluster.md): every rank watches the ranks it talks to (rank
 * 0 every worker, a worker rank 0) from a thread of its own: a heartbeat
 * every second, and a rank is lost when its process is seen to have ended
 * (same machine: /proc) or it has been silent for EEH_MPI_TIMEOUT seconds
 * (default 60). A lost worker's jobs (the one it ran, the one queued
 * behind) are handed out again to the ranks left, rank 0's thread
 * included, and the study goes on: the same journal, one line on stderr.
 * A lost rank 0, or a rank lost before the study's backend exists, ends
 * the job (MPI_Abort). Only if the launcher keeps the job alive when a
 * process dies: Open MPI's mpirun --enable-recovery, Slurm's srun
 * --no-kill (-k); by default both end the job, and the journal rank 0
 * wrote up to then is complete record by record, so `--resume` (under
 * mpirun again, or without) redoes nothing it holds. */
#ifndef EEH_STUDY_BACKEND_MPI_H
#define EEH_STUDY_BACKEND_MPI_H
#ifdef EEH_MPI

#include <mpi.h>

#include "study/core/backend.h"

/* The MPI launch environment of this process (mpirun/mpiexec of Open MPI,
 * PMI of MPICH or Slurm's srun, PMIx): only then does the CLI call MPI_Init,
 * so a plain `eeh ...` of an MPI build runs as the threaded one. */
int study_mpi_launched(void);

/* After MPI_Init_thread (MPI_THREAD_MULTIPLE for the watch; with less, no
 * rank is ever seen lost): EEH_OK if every rank runs the same eeh
 * (version, layout of the messages), else the one-line error; then the
 * session on comm (who is alive) and its watch thread. tty: where a worker
 * writes its last word when rank 0 is lost (-1: nowhere). Collective. */
eeh_status study_mpi_begin(MPI_Comm comm, int tty, eeh_error *err);
/* Before MPI_Finalize, every rank (rank 0 after study_mpi_stop_workers):
 * the watch ends. Returns 1 if a rank was lost: then do not call
 * MPI_Finalize (it waits for every rank, the lost one too: with Open MPI
 * 4.1.4 forever) but exit. */
int study_mpi_end(MPI_Comm comm);

typedef struct study_mpi_session study_mpi_session;

/* Rank 0: the backend over every rank of comm. local: rank 0 runs jobs
 * too, on its own thread with the runner r (it outlives the backend), and
 * takes the first job of every batch; 0: it only hands them out (a single
 * rank always runs its jobs). */
eeh_status study_backend_mpi(study_backend **out, const study_runner *r, MPI_Comm comm, int local, eeh_error *err);

/* Ranks > 0: run the jobs rank 0 sends with r until it says stop (r NULL:
 * the problem did not load here either; no job comes, only the stop).
 * Returns 0, or 1 if a message was not understood. */
int study_mpi_serve(const study_runner *r, MPI_Comm comm);
/* Rank 0, once the command is over, before MPI_Finalize: end every
 * worker's serve loop. */
void study_mpi_stop_workers(MPI_Comm comm);

#endif
#endif
