/* backend_mpi.c: the MPI backend (study/core/backend_mpi.h; compiled only with
 * -DEEH_MPI=ON). */
#include <errno.h>
#include <limits.h>
#include <math.h>
#include <pthread.h>
#include <stdio.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <sys/prctl.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

#include "eeh/api.h"
#include "study/core/backend_mpi.h"
#include "study/core/internal.h"

/* TAG_COMPANION: a companion run rank 0 has (computed on some rank), for
 * the workers' stores: the COMPANION study_job that names it, then
 * eeh_companions_export's bytes (a summary: ~3.7 kB, sent eagerly; a drive:
 * its trace too). */
enum { TAG_JOB = 1, TAG_RESULT = 2, TAG_STOP = 3, TAG_CANCEL = 4, TAG_ALIVE = 5, TAG_COMPANION = 6 };

/* The messages, sent as MPI_BYTE (one binary on every rank). */
typedef struct wire_job {
    int64_t seq; /* rank 0's job number, from 1 */
    study_job job;
} wire_job;

typedef struct wire_result {
    int64_t seq;
    study_result res;
} wire_result;

/* On the wire a result leaves out the unused ends of its two strings:
 * ~3.6 kB instead of 4.3 kB, under the 4 kB Open MPI sends at once
 * (eagerly) between ranks of one machine, so the worker's send returns
 * without waiting for rank 0 to take it. */
enum { PACK_MAX = sizeof(wire_result) + 8 };

static int pack_result(const wire_result *w, char *buf)
{
    const study_result *r = &w->res;
    uint16_t lm = (uint16_t)strnlen(r->msg, sizeof r->msg - 1), li = (uint16_t)strnlen(r->infeasible, sizeof r->infeasible - 1);
    char *p = buf;
#define PUT(x) (memcpy(p, &(x), sizeof(x)), p += sizeof(x))
    PUT(w->seq), PUT(r->ran), PUT(r->status), PUT(r->summary), PUT(r->value), PUT(r->runs), PUT(r->wall_time),
        PUT(r->companion_runs), PUT(lm), PUT(li);
#undef PUT
    memcpy(p, r->msg, lm), p += lm;
    memcpy(p, r->infeasible, li), p += li;
    return (int)(p - buf);
}

/* 1 if buf[0..n) is a packed result (then *w is it) */
static int unpack_result(const char *buf, int n, wire_result *w)
{
    study_result *r = &w->res;
    memset(w, 0, sizeof *w);
    const char *p = buf, *end = buf + n;
    uint16_t lm = 0, li = 0;
#define GET(x) (p + sizeof(x) <= end ? (memcpy(&(x), p, sizeof(x)), p += sizeof(x), 1) : 0)
    int ok = GET(w->seq) && GET(r->ran) && GET(r->status) && GET(r->summary) && GET(r->value) && GET(r->runs) &&
             GET(r->wall_time) && GET(r->companion_runs) && GET(lm) && GET(li);
#undef GET
    if (!ok || lm >= sizeof r->msg || li >= sizeof r->infeasible || p + lm + li != end) return 0;
    memcpy(r->msg, p, lm);
    memcpy(r->infeasible, p + lm, li);
    return 1;
}

int study_mpi_launched(void) { return study_launcher_env(NULL, NULL); }

/* ---- waiting: poll, sleeping between polls at most 1/200 of the time
 * waited so far (between 10 us and 5 ms), so the latency a wait adds stays
 * under 0.5 % of the job it waits for while an idle rank hardly runs.
 * Rank 0 sleeps longer while no answer is urgent (mpi_run): each wake-up
 * costs CPU time the jobs on the same cores would have had ---- */

typedef struct waiter {
    double t0;
    unsigned polls;
} waiter;

static void wait_init(waiter *w)
{
#ifdef PR_SET_TIMERSLACK
    /* sleeps of tens of microseconds: the default 50 us slack would double them */
    prctl(PR_SET_TIMERSLACK, 1000UL, 0UL, 0UL, 0UL);
#endif
    w->t0 = study_now();
    w->polls = 0;
}

static void sleep_for(double d)
{
    struct timespec ts = {(time_t)d, (long)((d - (double)(time_t)d) * 1e9)};
    while (nanosleep(&ts, &ts) && errno == EINTR) {}
}

/* The absolute CLOCK_REALTIME time d seconds from now, as
 * pthread_cond_timedwait takes it. */
static struct timespec realtime_in(double d)
{
    struct timespec until;
    clock_gettime(CLOCK_REALTIME, &until);
    double t = (double)until.tv_sec + until.tv_nsec * 1e-9 + d;
    until.tv_sec = (time_t)t;
    until.tv_nsec = (long)((t - (double)until.tv_sec) * 1e9);
    return until;
}

static void wait_some(waiter *w)
{
    if (++w->polls < 64) return; /* a message due within microseconds: spin a little */
    double d = (study_now() - w->t0) / 200;
    if (d < 10e-6) d = 10e-6;
    if (d > 5e-3) d = 5e-3; /* reached after 1 s of waiting */
    sleep_for(d);
}

/* ---- the ranks agree ---- */

static eeh_status check_ranks(MPI_Comm comm, eeh_error *err)
{
    const char *v = eeh_version();
    uint64_t h = eeh_fnv1a64(v, strlen(v), 0);
    const size_t sz[] = {sizeof(wire_job), sizeof(wire_result), sizeof(eeh_study), sizeof(eeh_summary),
                         sizeof(eeh_params), sizeof(long)};
    h = eeh_fnv1a64(sz, sizeof sz, h);
    const uint16_t one = 1; /* byte order */
    h = eeh_fnv1a64(&one, sizeof one, h);
    uint64_t lo = 0, hi = 0;
    MPI_Allreduce(&h, &lo, 1, MPI_UINT64_T, MPI_BAND, comm);
    MPI_Allreduce(&h, &hi, 1, MPI_UINT64_T, MPI_BOR, comm);
    if (lo != hi)
        return eeh_fail(err, EEH_E_INPUT,
                        "mpirun: the ranks do not all run this eeh (%s): another version or another architecture on "
                        "some node; every rank must run the same eeh binary",
                        v);
    return EEH_OK;
}


/* ---- the session: which ranks are alive (study/core/backend_mpi.h) ---- */

/* Who a rank is: enough for another rank on the same machine to tell from
 * /proc whether that process still lives (not a later one with its pid). */
typedef struct rank_id {
    char host[64];     /* MPI_Get_processor_name, for messages */
    char boot[40];     /* /proc/sys/kernel/random/boot_id: the machine (and its boot) */
    uint64_t pidns;    /* inode of /proc/self/ns/pid: the pid namespace */
    int64_t pid;
    uint64_t start;    /* start time of the process, clock ticks since boot (/proc/PID/stat field 22) */
} rank_id;

struct study_mpi_session {
    MPI_Comm comm;
    int rank, size;
    int tty;         /* a worker's stderr for its last word (-1: none) */
    double period;   /* s between heartbeats */
    double timeout;  /* s of silence after which a rank is given up */
    rank_id *id;     /* [size] */
    int *local;      /* [size] the rank runs on this machine: /proc says whether it lives */
    MPI_Request *alive_rq; /* [size] this rank's last heartbeat to it */
    pthread_t th;
    int th_ok;
    int64_t last_seq; /* rank 0: the last job number a backend on comm used: the next one goes on from it
                         (a worker remembers which job it was told to skip) */

    pthread_mutex_t mu; /* what follows */
    pthread_cond_t cv;
    int quit;
    int no_finalize; /* a rank was lost: MPI_Finalize would wait for it (Open MPI 4.1.4 does, forever) */
    int tolerate;    /* rank 0: a lost worker's jobs go to the others (a backend runs); before, the job ends */
    int keep_alive;  /* the launcher keeps the job alive when a process dies (not Open MPI's mpirun without
                        --enable-recovery, which ends the job itself) */
    double *heard;   /* [size] study_now() of the last message from it */
    int *lost;       /* [size] given up */
    char (*why)[96]; /* [size] why */
};

/* The attribute of the communicator that holds its session: MPI's own
 * per-communicator storage; the key is made once per process by the first
 * session (before any thread of ours runs). */
static int session_key = MPI_KEYVAL_INVALID;

static study_mpi_session *session_of(MPI_Comm comm)
{
    if (session_key == MPI_KEYVAL_INVALID) return NULL;
    void *v = NULL;
    int flag = 0;
    MPI_Comm_get_attr(comm, session_key, &v, &flag);
    return flag ? v : NULL;
}

/* Start time of process pid (field 22 of /proc/PID/stat) and its state
 * letter; 0 if there is no such process. */
static int proc_stat(int64_t pid, char *state, uint64_t *start)
{
    char path[64], buf[1024];
    snprintf(path, sizeof path, "/proc/%lld/stat", (long long)pid);
    FILE *f = fopen(path, "r");
    if (!f) return 0;
    size_t n = fread(buf, 1, sizeof buf - 1, f);
    fclose(f);
    buf[n] = '\0';
    char *p = strrchr(buf, ')'); /* the command name may hold spaces and parentheses */
    if (!p || p[1] != ' ') return 0;
    *state = p[2];
    p += 2;
    for (int field = 3; field < 22; field++) { /* p at field 3 (state): skip to field 22 */
        p = strchr(p, ' ');
        if (!p) return 0;
        p++;
    }
    *start = strtoull(p, NULL, 10);
    return 1;
}

static void read_line(const char *path, char *out, size_t n)
{
    out[0] = '\0';
    FILE *f = fopen(path, "r");
    if (!f) return;
    if (!fgets(out, (int)n, f)) out[0] = '\0';
    fclose(f);
    out[strcspn(out, "\n")] = '\0';
}

static void self_id(rank_id *me)
{
    memset(me, 0, sizeof *me);
    int len = 0;
    char name[MPI_MAX_PROCESSOR_NAME];
    MPI_Get_processor_name(name, &len);
    snprintf(me->host, sizeof me->host, "%.63s", name);
    read_line("/proc/sys/kernel/random/boot_id", me->boot, sizeof me->boot);
    struct stat sb;
    if (!stat("/proc/self/ns/pid", &sb)) me->pidns = (uint64_t)sb.st_ino;
    me->pid = (int64_t)getpid();
    char state;
    if (!proc_stat(me->pid, &state, &me->start)) me->boot[0] = '\0'; /* no /proc: never judged by it */
}

/* Rank k is known to have ended: on this machine and its process is gone
 * (or a zombie, or another process now has its pid). */
static int proc_gone(const study_mpi_session *s, int k)
{
    if (!s->local[k]) return 0;
    char state = 0;
    uint64_t start = 0;
    if (!proc_stat(s->id[k].pid, &state, &start)) return 1;
    return state == 'Z' || state == 'X' || start != s->id[k].start;
}

static void heard(study_mpi_session *s, int k)
{
    if (!s || k < 0 || k >= s->size) return;
    pthread_mutex_lock(&s->mu);
    s->heard[k] = study_now();
    pthread_mutex_unlock(&s->mu);
}

static int is_lost(study_mpi_session *s, int k)
{
    if (!s) return 0;
    pthread_mutex_lock(&s->mu);
    int l = s->lost[k];
    pthread_mutex_unlock(&s->mu);
    return l;
}

/* The watch thread: every period, a heartbeat to the ranks it talks to
 * (rank 0: every worker; a worker: rank 0), the heartbeats that came, and
 * a judgement: a rank on this machine whose process has ended, or any rank
 * silent for timeout, is lost. A lost worker is left to rank 0's backend
 * (its jobs run elsewhere) once a study has begun; a lost rank 0, or any
 * loss before, ends the job: nobody would be left to finish it. */
static void *watch_main(void *arg)
{
    study_mpi_session *s = arg;
    double stalled = 0; /* s this process stood still longest (SIGSTOP, a frozen node) between two looks */
    pthread_mutex_lock(&s->mu);
    for (;;) {
        struct timespec until = realtime_in(s->period);
        double t0 = study_now();
        while (!s->quit && pthread_cond_timedwait(&s->cv, &s->mu, &until) != ETIMEDOUT) {}
        if (s->quit) break;
        double woke = study_now(); /* the look's work takes milliseconds: more is standing still too */
        if (woke - t0 - s->period > stalled) stalled = woke - t0 - s->period;
        pthread_mutex_unlock(&s->mu);

        for (int k = 0; k < s->size; k++) {
            if (k == s->rank || (s->rank != 0 && k != 0) || is_lost(s, k)) continue;
            if (s->alive_rq[k] != MPI_REQUEST_NULL) {
                int done = 0;
                MPI_Test(&s->alive_rq[k], &done, MPI_STATUS_IGNORE);
                if (!done) continue; /* the last one has not left: no pile-up */
            }
            MPI_Isend(NULL, 0, MPI_BYTE, k, TAG_ALIVE, s->comm, &s->alive_rq[k]);
        }
        for (;;) {
            int flag = 0;
            MPI_Message m;
            MPI_Status ms;
            MPI_Improbe(MPI_ANY_SOURCE, TAG_ALIVE, s->comm, &flag, &m, &ms);
            if (!flag) break;
            MPI_Mrecv(NULL, 0, MPI_BYTE, &m, MPI_STATUS_IGNORE);
            heard(s, ms.MPI_SOURCE);
        }

        pthread_mutex_lock(&s->mu);
        double now = study_now();
        if (now - woke > stalled) stalled = now - woke;
        for (int k = 0; k < s->size; k++) {
            if (k == s->rank || (s->rank != 0 && k != 0) || s->lost[k]) continue;
            int gone = proc_gone(s, k);
            if (!gone && now - s->heard[k] <= s->timeout) continue;
            if (gone && !s->keep_alive) continue; /* the launcher is ending the job: not raced */
            s->lost[k] = 1;
            if (gone)
                snprintf(s->why[k], sizeof s->why[k], "its process ended");
            else
                snprintf(s->why[k], sizeof s->why[k], "silent for %.0f s", now - s->heard[k]);
            if (s->rank == 0 && s->tolerate && s->keep_alive) continue; /* the backend takes it from here */
            const rank_id *p = &s->id[k];
            if (s->rank != 0 && gone && s->keep_alive && stalled > s->timeout - 2 * s->period) {
                /* this rank stood still about as long as rank 0 waits (its last heartbeat left up to a period
                 * before it stopped, and a period passes between two looks): rank 0 gave it up (its jobs ran
                 * on the other ranks), and has ended since; nothing of this rank's is wanted */
                if (s->tty >= 0)
                    dprintf(s->tty, "eeh: MPI rank %d stood still for %.1f s (EEH_MPI_TIMEOUT: %.0f s): rank 0 (pid %lld on "
                                    "%s) gave it up and has ended since; exiting\n",
                            s->rank, stalled, s->timeout, (long long)p->pid, p->host);
                _exit(1);
            }
            if (s->rank == 0)
                fprintf(stderr, "eeh: MPI rank %d (pid %lld on %s) lost %s(%s); ending the job\n", k, (long long)p->pid,
                        p->host, s->tolerate ? "without mpirun --enable-recovery " : "before the study began ",
                        s->why[k]);
            else if (s->tty >= 0)
                dprintf(s->tty, "eeh: MPI rank %d: rank 0 (pid %lld on %s) lost (%s); ending the job\n", s->rank,
                        (long long)p->pid, p->host, s->why[k]);
            MPI_Abort(s->comm, 1); /* the exit status of a runtime failure */
        }
    }
    pthread_mutex_unlock(&s->mu);
    return NULL;
}

static void session_free(study_mpi_session *s)
{
    if (!s) return;
    if (s->th_ok) {
        pthread_mutex_lock(&s->mu);
        s->quit = 1;
        pthread_cond_broadcast(&s->cv);
        pthread_mutex_unlock(&s->mu);
        pthread_join(s->th, NULL);
    }
    if (s->alive_rq)
        for (int k = 0; k < s->size; k++)
            if (s->alive_rq[k] != MPI_REQUEST_NULL) MPI_Request_free(&s->alive_rq[k]); /* a lost rank's */
    pthread_mutex_destroy(&s->mu);
    pthread_cond_destroy(&s->cv);
    free(s->id), free(s->local), free(s->alive_rq), free(s->heard), free(s->lost), free(s->why);
    free(s);
}

static double env_seconds(const char *name, double def, double lo, double hi)
{
    const char *v = getenv(name);
    if (!v || !*v) return def;
    char *end = NULL;
    double x = strtod(v, &end);
    return end && !*end && x >= lo && x <= hi ? x : def;
}

eeh_status study_mpi_begin(MPI_Comm comm, int tty, eeh_error *err)
{
    eeh_status st = check_ranks(comm, err);
    if (st) return st;
    int provided = MPI_THREAD_SINGLE;
    MPI_Query_thread(&provided);
    study_mpi_session *s = calloc(1, sizeof *s);
    if (!s) return eeh_fail(err, EEH_E_NOMEM, "out of memory");
    s->comm = comm;
    s->tty = tty;
    MPI_Comm_rank(comm, &s->rank);
    MPI_Comm_size(comm, &s->size);
    pthread_mutex_init(&s->mu, NULL);
    pthread_cond_init(&s->cv, NULL);
    s->timeout = env_seconds("EEH_MPI_TIMEOUT", 60, 1, 1e7);
    /* Open MPI's mpirun passes --enable-recovery on as this variable; other
     * launchers (srun --no-kill -K0, MPICH's) are taken to keep the job */
    const char *rec = getenv("OMPI_MCA_orte_enable_recovery");
    s->keep_alive = !getenv("OMPI_COMM_WORLD_SIZE") ||
                    (rec && (!strcmp(rec, "1") || !strcmp(rec, "true") || !strcmp(rec, "yes")));
    s->period = s->timeout / 10 < 1 ? s->timeout / 10 : 1;
    size_t n = (size_t)s->size;
    s->id = calloc(n, sizeof *s->id);
    s->local = calloc(n, sizeof *s->local);
    s->alive_rq = malloc(n * sizeof *s->alive_rq);
    s->heard = calloc(n, sizeof *s->heard);
    s->lost = calloc(n, sizeof *s->lost);
    s->why = calloc(n, sizeof *s->why);
    int ok = s->id && s->local && s->alive_rq && s->heard && s->lost && s->why, all = 0;
    MPI_Allreduce(&ok, &all, 1, MPI_INT, MPI_LAND, comm);
    if (!all) {
        session_free(s);
        return eeh_fail(err, EEH_E_NOMEM, "out of memory");
    }
    rank_id me;
    self_id(&me);
    MPI_Allgather(&me, (int)sizeof me, MPI_BYTE, s->id, (int)sizeof me, MPI_BYTE, comm);
    double now = study_now();
    for (int k = 0; k < s->size; k++) {
        s->alive_rq[k] = MPI_REQUEST_NULL;
        s->heard[k] = now;
        s->local[k] = k != s->rank && me.boot[0] && !strcmp(me.boot, s->id[k].boot) && s->id[k].boot[0] &&
                      me.pidns == s->id[k].pidns;
    }
    if (session_key == MPI_KEYVAL_INVALID) MPI_Comm_create_keyval(MPI_COMM_NULL_COPY_FN, MPI_COMM_NULL_DELETE_FN,
                                                                   &session_key, NULL);
    MPI_Comm_set_attr(comm, session_key, s);
    /* the watch thread makes MPI calls of its own: only with an MPI that
     * allows calls from several threads at once (else no fault handling) */
    if (provided >= MPI_THREAD_MULTIPLE && s->size > 1 && pthread_create(&s->th, NULL, watch_main, s) == 0)
        s->th_ok = 1;
    return EEH_OK;
}

int study_mpi_end(MPI_Comm comm)
{
    study_mpi_session *s = session_of(comm);
    if (!s) return 0;
    MPI_Comm_delete_attr(comm, session_key);
    pthread_mutex_lock(&s->mu);
    int skip = s->no_finalize;
    pthread_mutex_unlock(&s->mu);
    session_free(s);
    return skip;
}

/* ---- workers ---- */

int study_mpi_serve(const study_runner *r, MPI_Comm comm)
{
    study_mpi_session *ss = session_of(comm);
    int rank = 0;
    MPI_Comm_rank(comm, &rank);
    eeh_evaluator *ev = NULL;
    eeh_error everr = {0};
    eeh_status evs = r ? study_runner_evaluator(r, &ev, &everr) : EEH_OK;
    wire_result *out = malloc(sizeof *out);
    /* The answers leave by MPI_Isend from one of two buffers, so the next
     * job starts at once: a blocking send of an eager ~3.6 kB message still
     * waits until rank 0 takes it (Open MPI's shared-memory transport
     * completes it when the receiver hands the fragment back), which is
     * up to one of rank 0's sleeps between polls. A buffer is used again
     * only after its send has completed, one job later. */
    char *pk = malloc(2 * PACK_MAX);
    MPI_Request send_rq[2] = {MPI_REQUEST_NULL, MPI_REQUEST_NULL};
    int slot = 0;
    int rc = out && pk ? 0 : 1;
    int64_t skip = 0; /* the last job rank 0 said to skip */
    while (!rc) {
        MPI_Status ms;
        MPI_Message m;
        int flag = 0, n = 0;
        waiter w;
        wait_init(&w);
        for (;;) {
            /* a matched probe: the watch thread takes the heartbeats meanwhile */
            MPI_Improbe(0, MPI_ANY_TAG, comm, &flag, &m, &ms);
            if (flag) break;
            wait_some(&w);
        }
        heard(ss, 0);
        MPI_Get_count(&ms, MPI_BYTE, &n);
        if (ms.MPI_TAG == TAG_ALIVE) {
            MPI_Mrecv(NULL, 0, MPI_BYTE, &m, MPI_STATUS_IGNORE);
            continue;
        }
        if (ms.MPI_TAG == TAG_STOP) {
            int lost = 0; /* whether rank 0 lost a rank */
            MPI_Mrecv(&lost, n == (int)sizeof lost ? 1 : 0, MPI_INT, &m, MPI_STATUS_IGNORE);
            if (lost && ss) {
                pthread_mutex_lock(&ss->mu);
                ss->no_finalize = 1;
                pthread_mutex_unlock(&ss->mu);
            }
            break;
        }
        if (ms.MPI_TAG == TAG_CANCEL && n == (int)sizeof(int64_t)) {
            /* late: the job it names has run already */
            MPI_Mrecv(&skip, 1, MPI_INT64_T, &m, MPI_STATUS_IGNORE);
            continue;
        }
        if (ms.MPI_TAG == TAG_COMPANION && n >= (int)sizeof(study_job)) {
            /* a run the jobs to come share: into the store, where they find it (if
             * anything fails, they compute it) */
            char *msg = malloc((size_t)n);
            MPI_Mrecv(msg, msg ? n : 0, MPI_BYTE, &m, MPI_STATUS_IGNORE);
            study_job cj;
            eeh_params p;
            if (msg) memcpy(&cj, msg, sizeof cj);
            if (msg && r && !evs && ev && !study_runner_params(r, &cj, &p, NULL))
                eeh_companions_import(study_runner_companions(r), &p, study_job_companion(&cj), msg + sizeof cj,
                                      (size_t)n - sizeof cj, NULL);
            free(msg);
            continue;
        }
        if (ms.MPI_TAG != TAG_JOB || n != (int)sizeof(wire_job)) {
            rc = 1; /* not this build's message (the ranks were checked at start) */
            break;
        }
        wire_job in;
        MPI_Mrecv(&in, n, MPI_BYTE, &m, MPI_STATUS_IGNORE);
        memset(out, 0, sizeof *out);
        out->seq = in.seq;
        /* a job queued behind the last one may have been cancelled meanwhile */
        for (int f = 1; f;) {
            MPI_Improbe(0, TAG_CANCEL, comm, &f, &m, MPI_STATUS_IGNORE);
            if (f) MPI_Mrecv(&skip, 1, MPI_INT64_T, &m, MPI_STATUS_IGNORE);
        }
        if (skip == in.seq) {
            out->res.ran = 0; /* not started: rank 0 drops the answer */
        } else if (r && !evs) {
            study_runner_run(r, ev, &in.job, &out->res);
        } else {
            eeh_summary_clear(&out->res.summary);
            out->res.value = NAN;
            out->res.ran = 1;
            out->res.status = r ? evs : EEH_E_INPUT;
            snprintf(out->res.msg, sizeof out->res.msg, "MPI rank %d: %.400s", rank,
                     r ? everr.msg : "the problem did not load on this rank");
        }
        MPI_Wait(&send_rq[slot], MPI_STATUS_IGNORE);
        char *buf = pk + (size_t)slot * PACK_MAX;
        MPI_Isend(buf, pack_result(out, buf), MPI_BYTE, 0, TAG_RESULT, comm, &send_rq[slot]);
        slot ^= 1;
    }
    /* Rank 0 sent the STOP after taking every answer it waits for, so the
     * last sends complete at once; a rank given up as lost (stopped, then
     * continued) may have answers rank 0 no longer takes: after 1 s its
     * requests are let go, and their buffers with them (not freed). */
    double t_end = study_now() + 1.0;
    int sent = 0;
    waiter w;
    wait_init(&w);
    while (MPI_Testall(2, send_rq, &sent, MPI_STATUSES_IGNORE) == MPI_SUCCESS && !sent && study_now() < t_end)
        wait_some(&w);
    if (!sent) {
        for (int k = 0; k < 2; k++)
            if (send_rq[k] != MPI_REQUEST_NULL) MPI_Request_free(&send_rq[k]);
        pk = NULL;
    }
    eeh_evaluator_destroy(ev);
    free(out), free(pk);
    return rc;
}

void study_mpi_stop_workers(MPI_Comm comm)
{
    study_mpi_session *ss = session_of(comm);
    int size = 1;
    MPI_Comm_size(comm, &size);
    static const int lost_none = 0, lost_some = 1; /* the STOP says whether MPI_Finalize is safe */
    const int *lost = &lost_none;
    for (int r = 1; r < size; r++)
        if (is_lost(ss, r)) lost = &lost_some;
    if (ss && *lost) {
        pthread_mutex_lock(&ss->mu);
        ss->no_finalize = 1;
        pthread_mutex_unlock(&ss->mu);
    }
    for (int r = 1; r < size; r++) {
        if (!is_lost(ss, r)) {
            MPI_Send(lost, 1, MPI_INT, r, TAG_STOP, comm);
            continue;
        }
        /* given up, maybe alive (silent): told too, not waited for */
        MPI_Request rq;
        MPI_Isend(lost, 1, MPI_INT, r, TAG_STOP, comm, &rq);
        MPI_Request_free(&rq);
    }
}

/* ---- rank 0 ---- */

/* Jobs a worker rank holds at most: the one it runs and the next, so it
 * starts the next without waiting for rank 0 to see the answer (which on a
 * busy machine can take milliseconds: a polling process is woken by its
 * timer, not by the message). */
enum { DEPTH = 2 };

typedef struct inflight {
    int64_t seq; /* job number */
    size_t idx;  /* in the batch */
    int discard; /* queued when the batch was cancelled: not started as far as the study knows; its answer is dropped */
    wire_job msg;
    MPI_Request rq;
} inflight;

typedef struct wslot {
    inflight q[DEPTH]; /* a ring: q[head] the oldest, the one running; answers come in this order.
                          Entries never move: an Isend reads its message where it was put */
    int head, n;
    int64_t cancel_seq; /* the queued job it was told to skip */
    MPI_Request cancel_rq;
    int cancel_sent;
    int lost; /* given up (the session's watch): nothing more goes to it; what it held ran again elsewhere */
    double started; /* study_now() when (as far as rank 0 knows) its running job began */
} wslot;

/* companion runs shared per batch at most (share_companions) */
enum { SHARE_MAX = 64 };

typedef struct mpi_backend {
    study_backend base;
    const study_runner *r;
    MPI_Comm comm;
    int size;
    int64_t seq; /* last job number sent */

    /* the batch being run (under mu) */
    pthread_mutex_t mu;
    pthread_cond_t cv;
    int have_batch;
    const study_job *jobs;
    study_result *results;
    size_t n, next; /* jobs, handed out */
    long running;   /* handed out, neither answered nor dropped */
    study_done_fn done;
    void *user;
    int cancel;
    int quit;
    int local_started; /* rank 0's thread has taken a job of this batch */

    /* rank 0's own worker thread */
    pthread_t th;
    int th_ok;
    eeh_evaluator *ev;

    wslot *w;          /* per rank 1..size-1 (index 0 unused) */
    wire_result *recvbuf;
    char *pk; /* a packed result as received */

    study_mpi_session *ss; /* NULL: no watch, a lost rank is never noticed */
    size_t *redo;          /* (under mu) jobs of this batch a lost rank held, to be run again first */
    size_t n_redo;
    int ranks_lost;
    long rerun;            /* jobs handed out again because their rank was lost */
    double recent[8];      /* (under mu) s, wall times of the last jobs answered (a ring; 0: not yet) */

    /* companion runs shared by the ranks (share_companions) */
    uint64_t *shared;      /* eeh_companion_key of every run already handed to the workers (or failed) */
    size_t n_shared, cap_shared;
    char *out[SHARE_MAX];  /* the messages of the current batch's runs, [n_out] */
    MPI_Request *out_rq;   /* [n_out * size]: to worker k of message j at j * size + k */
    size_t n_out;
    eeh_evaluator *ev_share; /* rank 0's own for the drives it computes (share_companions) */
    unsigned long finished; /* (under mu) jobs finished so far: rank 0's thread wakes a napping rank 0 */
} mpi_backend;

/* A result has arrived (under mu): place it, count it, tell the study. */
static void finish(mpi_backend *b, size_t i, const study_result *res)
{
    if (res->ran && res->wall_time > 0) b->recent[b->finished % 8] = res->wall_time;
    b->finished++;
    b->results[i] = *res;
    b->running--;
    if (b->done && b->done(b->user, i, &b->results[i])) b->cancel = 1;
    pthread_cond_broadcast(&b->cv);
}

/* The next job to start (under mu), or (size_t)-1. */
static size_t take(mpi_backend *b)
{
    if (!b->have_batch || b->cancel) return (size_t)-1;
    if (b->n_redo) {
        b->running++;
        return b->redo[--b->n_redo];
    }
    if (b->next >= b->n) return (size_t)-1;
    b->running++;
    return b->next++;
}

static int live_workers(const mpi_backend *b)
{
    int n = 0;
    for (int k = 1; k < b->size; k++) n += !b->w[k].lost;
    return n;
}

static void *local_main(void *arg)
{
    mpi_backend *b = arg;
    study_result res;
    pthread_mutex_lock(&b->mu);
    while (!b->quit) {
        size_t i = take(b);
        if (i == (size_t)-1) {
            pthread_cond_wait(&b->cv, &b->mu);
            continue;
        }
        const study_job *job = &b->jobs[i];
        b->local_started = 1;
        pthread_mutex_unlock(&b->mu);
        study_runner_run(b->r, b->ev, job, &res);
        pthread_mutex_lock(&b->mu);
        finish(b, i, &res);
    }
    pthread_mutex_unlock(&b->mu);
    return NULL;
}

static int mpi_workers(const study_backend *base)
{
    const mpi_backend *b = (const mpi_backend *)base;
    return live_workers(b) + b->th_ok;
}

/* Hand worker k the next job if there is one for it (rank 0's own thread
 * first; a second job only while the batch has at least one job left per
 * worker, so its end is not left queued behind a busy rank). */
static int hand_out(mpi_backend *b, int k)
{
    wslot *ws = &b->w[k];
    if (ws->lost) return 0;
    pthread_mutex_lock(&b->mu);
    size_t i = (size_t)-1;
    if (!(b->th_ok && !b->local_started) &&
        (ws->n == 0 || (ws->n < DEPTH && b->n - b->next + b->n_redo >= (size_t)mpi_workers(&b->base))))
        i = take(b);
    pthread_mutex_unlock(&b->mu);
    if (i == (size_t)-1) return 0;
    if (ws->n == 0) ws->started = study_now();
    inflight *f = &ws->q[(ws->head + ws->n++) % DEPTH];
    f->seq = ++b->seq, f->idx = i, f->discard = 0;
    f->msg.seq = f->seq;
    f->msg.job = b->jobs[i];
    MPI_Isend(&f->msg, (int)sizeof f->msg, MPI_BYTE, k, TAG_JOB, b->comm, &f->rq);
    return 1;
}

/* The batch was cancelled: every job still queued behind a running one is
 * dropped, and its rank told to skip it. */
static void drop_queued(mpi_backend *b)
{
    for (int k = 1; k < b->size; k++) {
        wslot *ws = &b->w[k];
        if (ws->lost) continue;
        for (int j = 1; j < ws->n; j++) {
            inflight *f = &ws->q[(ws->head + j) % DEPTH];
            if (f->discard) continue;
            f->discard = 1;
            if (ws->cancel_sent) MPI_Wait(&ws->cancel_rq, MPI_STATUS_IGNORE);
            ws->cancel_seq = f->seq;
            MPI_Isend(&ws->cancel_seq, 1, MPI_INT64_T, k, TAG_CANCEL, b->comm, &ws->cancel_rq);
            ws->cancel_sent = 1;
        }
    }
}

/* The answer of worker k has arrived in b->recvbuf: it is the answer to
 * its oldest job. */
static eeh_status answer(mpi_backend *b, int k, int unpacked, eeh_error *err)
{
    wslot *ws = &b->w[k];
    MPI_Wait(&ws->q[ws->head].rq, MPI_STATUS_IGNORE); /* its job went out: it was answered */
    inflight f = ws->q[ws->head];                     /* the slot is free again */
    ws->head = (ws->head + 1) % DEPTH;
    ws->n--;
    if (ws->n > 0) ws->started = study_now(); /* the job queued behind began when this one ended */
    eeh_status rs = EEH_OK;
    study_result *res = &b->recvbuf->res;
    if (ws->n < 0 || !unpacked || b->recvbuf->seq != f.seq || (!res->ran && !f.discard)) {
        /* cannot happen between ranks of one binary: the job fails, and so does the batch */
        rs = eeh_fail(err, EEH_E_IO, "MPI rank %d: unexpected answer to job %lld", k, (long long)f.seq);
        memset(res, 0, sizeof *res);
        res->ran = 1;
        res->status = EEH_E_IO;
        res->value = NAN;
        eeh_summary_clear(&res->summary);
        snprintf(res->msg, sizeof res->msg, "%s", err ? err->msg : "MPI: unexpected answer");
        f.discard = 0;
    }
    res->msg[sizeof res->msg - 1] = '\0';
    pthread_mutex_lock(&b->mu);
    if (rs) b->cancel = 1;
    if (f.discard) {
        b->running--; /* ran = 0 stays in results[f.idx] */
        pthread_cond_broadcast(&b->cv);
    } else {
        finish(b, f.idx, res);
    }
    pthread_mutex_unlock(&b->mu);
    return rs;
}

/* The ranks the watch has given up since the last look: what each held
 * (the job it ran and the one queued behind) is handed out again, first,
 * to the ranks left (rank 0's thread included); one line says so. */
static void absorb_losses(mpi_backend *b)
{
    if (!b->ss) return;
    for (int k = 1; k < b->size; k++) {
        wslot *ws = &b->w[k];
        if (ws->lost || !is_lost(b->ss, k)) continue;
        ws->lost = 1;
        int again = 0;
        pthread_mutex_lock(&b->mu);
        for (int j = 0; j < ws->n; j++) {
            inflight *f = &ws->q[(ws->head + j) % DEPTH];
            if (f->rq != MPI_REQUEST_NULL) MPI_Request_free(&f->rq); /* never waited for */
            b->running--;
            if (f->discard) continue; /* cancelled already: stays not run */
            b->redo[b->n_redo++] = f->idx;
            again++;
        }
        pthread_cond_broadcast(&b->cv); /* rank 0's thread may take them */
        pthread_mutex_unlock(&b->mu);
        ws->n = 0;
        if (ws->cancel_sent) MPI_Request_free(&ws->cancel_rq);
        ws->cancel_sent = 0;
        b->ranks_lost++;
        b->rerun += again;
        const rank_id *p = &b->ss->id[k];
        pthread_mutex_lock(&b->ss->mu);
        fprintf(stderr, "eeh: MPI rank %d (pid %lld on %s) lost: %s; %d job%s it held run%s again on the other ranks\n",
                k, (long long)p->pid, p->host, b->ss->why[k], again, again == 1 ? "" : "s", again == 1 ? "s" : "");
        pthread_mutex_unlock(&b->ss->mu);
    }
}

/* Rank 0 with nothing to do: wait for the next answer. Each wake-up costs
 * CPU time that the jobs on the same cores would have had: polling every
 * millisecond or more often (~900 wake-ups per 70 ms job) slowed the
 * worker's jobs by ~25 % on the 2-core machine. So rank 0 sleeps as long
 * as no answer can be due, on its own thread's condition (a job that
 * thread finishes wakes it at once):
 * - every live worker holds a job queued behind the one it runs: no rank
 *   waits for rank 0 before its running job ends, so 1/8 of a job
 *   (between 0.1 and 20 ms; 1 ms before the first job is timed);
 * - else until 0.8 of a job after the earliest running job began (at most
 *   20 ms at a time): rank 0 sees a job begin when it sees the answer
 *   before it, at most 1/8 of a job late;
 * a job's time being the shortest of the last 8 (so a nap ends early
 * rather than late);
 * and polls finely (wait_some) once an answer may be due, or while no job
 * has been timed yet. */
static void nap(mpi_backend *b, waiter *w)
{
    int queued = 1, any = 0; /* queued: every live worker holds DEPTH jobs */
    double due = INFINITY, now = study_now();
    pthread_mutex_lock(&b->mu);
    double jt = 0; /* the shortest of the last jobs: a cold first job (companion runs) is not the rule */
    for (int k = 0; k < 8; k++)
        if (b->recent[k] > 0 && (jt == 0 || b->recent[k] < jt)) jt = b->recent[k];
    unsigned long seen = b->finished;
    pthread_mutex_unlock(&b->mu);
    for (int k = 1; k < b->size; k++) {
        const wslot *ws = &b->w[k];
        if (ws->lost) continue;
        if (ws->n > 0) {
            any = 1;
            if (ws->started + 0.8 * jt < due) due = ws->started + 0.8 * jt;
        }
        if (ws->n < DEPTH) queued = 0;
    }
    double d = 0;
    if (any && queued) d = jt > 0 ? fmax(0.1e-3, fmin(jt / 8, 20e-3)) : 1e-3;
    else if (jt > 0 && any && due - now > 0.2e-3) d = fmin(due - now, 20e-3);
    else if (jt > 0 && !any && b->th_ok) d = 20e-3; /* only rank 0's own thread runs: it wakes us */
    if (d <= 0) {
        wait_some(w);
        return;
    }
    struct timespec until = realtime_in(d);
    pthread_mutex_lock(&b->mu);
    while (b->finished == seen && pthread_cond_timedwait(&b->cv, &b->mu, &until) != ETIMEDOUT) {}
    pthread_mutex_unlock(&b->mu);
    wait_init(w); /* the fine polling, if it comes to that, starts again from here */
}

static eeh_status run_batch(mpi_backend *b, const study_job *jobs, size_t n, study_result *results,
                            study_done_fn done, void *user, eeh_error *err)
{
    for (size_t i = 0; i < n; i++) results[i].ran = 0;
    pthread_mutex_lock(&b->mu);
    b->jobs = jobs, b->results = results, b->n = n, b->next = 0, b->running = 0;
    b->done = done, b->user = user, b->cancel = 0, b->have_batch = 1, b->local_started = 0, b->n_redo = 0;
    pthread_cond_broadcast(&b->cv);
    pthread_mutex_unlock(&b->mu);

    eeh_status rs = EEH_OK;
    int dropped = 0;
    waiter w;
    wait_init(&w);
    for (;;) {
        int busy = 0, active = 0;
        absorb_losses(b);
        if (!b->th_ok && !live_workers(b) && !rs)
            rs = eeh_fail(err, EEH_E_IO, "MPI: every worker rank was lost and rank 0 runs no job itself");
        /* every idle rank one job, then the second ones */
        for (int pass = 0; pass < DEPTH; pass++)
            for (int k = 1; k < b->size; k++)
                if (b->w[k].n == pass) busy |= hand_out(b, k);
        for (int k = 1; k < b->size; k++) active += b->w[k].n;
        /* collect what has come back */
        if (active) {
            int flag = 0;
            MPI_Status ms;
            MPI_Iprobe(MPI_ANY_SOURCE, TAG_RESULT, b->comm, &flag, &ms);
            if (flag) {
                int k = ms.MPI_SOURCE, cnt = 0;
                MPI_Get_count(&ms, MPI_BYTE, &cnt);
                if (cnt < 0 || cnt > PACK_MAX) cnt = 0; /* not a result of this build: refused below */
                /* not a blocking MPI_Recv: a result above the eager limit
                 * (a summary is ~5 kB, shared memory's limit 4 kB) travels by
                 * rendezvous, and a worker killed between the envelope
                 * Iprobe saw and its data held rank 0 in MPI_Recv forever
                 * (mpi_fault, kill -9); waiting while the rank is not
                 * judged lost, absorb_losses then re-runs its jobs */
                MPI_Request rq;
                MPI_Irecv(b->pk, cnt, MPI_BYTE, k, TAG_RESULT, b->comm, &rq);
                int got = 0;
                for (;;) {
                    MPI_Test(&rq, &got, MPI_STATUS_IGNORE);
                    if (got) break;
                    if (b->ss && is_lost(b->ss, k)) {
                        MPI_Request_free(&rq);
                        break;
                    }
                    sleep_for(1e-4);
                }
                if (!got) continue;
                int unpacked = unpack_result(b->pk, cnt, b->recvbuf);
                busy = 1;
                heard(b->ss, k);
                eeh_status as = k >= 1 && k < b->size && b->w[k].lost ? EEH_OK /* given up, then late: its jobs ran again */
                                : k >= 1 && k < b->size && b->w[k].n > 0
                                    ? answer(b, k, unpacked, err)
                                    : eeh_fail(err, EEH_E_IO, "MPI rank %d: an answer to no job", k);
                if (as && !rs) rs = as;
            }
        }
        pthread_mutex_lock(&b->mu);
        int cancel = b->cancel || rs;
        if (rs) b->cancel = 1;
        int over = b->running == 0 && ((b->next == b->n && b->n_redo == 0) || b->cancel);
        if (over) b->have_batch = 0; /* the local thread takes no job of a closed batch */
        pthread_mutex_unlock(&b->mu);
        if (cancel && !dropped) {
            drop_queued(b);
            dropped = 1;
        }
        if (over) break;
        if (busy) wait_init(&w);
        else nap(b, &w);
    }
    for (int k = 1; k < b->size; k++)
        if (b->w[k].cancel_sent) {
            MPI_Wait(&b->w[k].cancel_rq, MPI_STATUS_IGNORE);
            b->w[k].cancel_sent = 0;
        }
    return rs;
}

static int is_shared(const mpi_backend *b, uint64_t key)
{
    for (size_t i = 0; i < b->n_shared; i++)
        if (b->shared[i] == key) return 1;
    return 0;
}

static int add_shared(mpi_backend *b, uint64_t key)
{
    if (b->n_shared == b->cap_shared) {
        size_t cap = b->cap_shared ? 2 * b->cap_shared : 16;
        uint64_t *v = realloc(b->shared, cap * sizeof *v);
        if (!v) return 0;
        b->shared = v, b->cap_shared = cap;
    }
    b->shared[b->n_shared++] = key;
    return 1;
}

/* The companion runs a batch's jobs share (two-way: the no-EEH run and
 * the PAF reference; one-way: the drive, the no-EEH run and its trace; the
 * same for every design that varies only lever keys): each rank's store
 * would compute each of them on its first job that needs it, although
 * rank 0 may have it already (a serial phase before the batch), or every
 * rank at once (the cold start: on 2 ranks twice the runs of the thread
 * pool, whose threads share one store). Instead, of the runs the batch's
 * jobs need that the workers have not been given yet, those rank 0's store
 * has are sent as they are, and those two or more jobs need are computed
 * first (summaries as COMPANION jobs spread over the ranks; a drive by rank
 * 0, which sends its trace) and sent; rank 0 sends each one
 * (eeh_companions_export) to every worker (eeh_companions_import) before
 * the batch's jobs go out, and the jobs then find them in their stores.
 * The numbers are those of computing them anywhere (each run is
 * deterministic); a run that fails is left to the jobs (they fail with its
 * message). At most SHARE_MAX runs per batch (a batch whose designs vary
 * track keys has a run per design: nothing to share). */
static eeh_status share_companions(mpi_backend *b, const study_job *jobs, size_t n, eeh_error *err)
{
    b->n_out = 0;
    eeh_companions *cc = study_runner_companions(b->r);
    if (!b->ev || !cc || !live_workers(b) || n < 2) return EEH_OK;
    study_job cand[SHARE_MAX];
    uint64_t key[SHARE_MAX];
    size_t uses[SHARE_MAX], nc = 0;
    for (size_t i = 0; i < n; i++) {
        if (jobs[i].kind != STUDY_JOB_DESIGN && jobs[i].kind != STUDY_JOB_SCENARIO) continue;
        eeh_params p;
        int kinds[2];
        if (study_runner_params(b->r, &jobs[i], &p, NULL)) continue; /* the job fails on its own */
        int m = eeh_companions_shareable(&p, kinds);
        for (int k = 0; k < m; k++) {
            uint64_t h = eeh_companion_key(&p, kinds[k]);
            if (is_shared(b, h)) continue;
            size_t c = 0;
            while (c < nc && key[c] != h) c++;
            if (c < nc) {
                uses[c]++;
                continue;
            }
            if (nc == SHARE_MAX) continue;
            cand[nc] = jobs[i];
            cand[nc].kind = STUDY_JOB_COMPANION;
            cand[nc].index = jobs[i].kind == STUDY_JOB_SCENARIO ? jobs[i].index : -1;
            cand[nc].flags = jobs[i].flags | study_job_companion_flag(kinds[k]);
            key[nc] = h, uses[nc] = 1;
            nc++;
        }
    }
    MPI_Request *out_rq = realloc(b->out_rq, (nc ? nc : 1) * (size_t)b->size * sizeof *out_rq);
    if (!out_rq) return EEH_OK; /* no sharing: each rank computes the runs itself */
    b->out_rq = out_rq;
    /* kept: the runs rank 0's store has (sent as they are) and the others
     * two or more jobs need: a summary is computed first as a COMPANION job
     * on any rank (a batch of them), a drive by rank 0 (it sends the trace) */
    study_job todo[SHARE_MAX];
    size_t keep = 0, nt = 0;
    eeh_status rs = EEH_OK;
    for (size_t c = 0; c < nc && !rs; c++) {
        eeh_params p;
        int kind = study_job_companion(&cand[c]);
        if (study_runner_params(b->r, &cand[c], &p, NULL)) continue;
        int have = eeh_companions_find(cc, &p, kind, NULL);
        if (!have && uses[c] < 2) continue;
        if (!have && kind == EEH_COMPANION_DRIVE) {
            eeh_summary s;
            eeh_error e = {0};
            if (!b->ev_share && study_runner_evaluator(b->r, &b->ev_share, &e)) b->ev_share = NULL;
            if (!b->ev_share || eeh_companion_run(b->ev_share, &p, kind, &s, &e)) {
                add_shared(b, key[c]); /* failed: left to the jobs (they fail with its message) */
                continue;
            }
            b->base.tally.companion_runs++;
        } else if (!have) {
            todo[nt++] = cand[c];
        }
        cand[keep] = cand[c], key[keep] = key[c];
        keep++;
    }
    if (nt) {
        study_result tres[SHARE_MAX];
        rs = run_batch(b, todo, nt, tres, NULL, NULL, err);
        for (size_t t = 0; t < nt && !rs; t++) {
            if (!tres[t].ran) continue;
            b->base.tally.companion_runs += tres[t].companion_runs, b->base.tally.job_time += tres[t].wall_time;
            eeh_params p;
            if (tres[t].status == EEH_OK && !study_runner_params(b->r, &todo[t], &p, NULL)) /* rank 0's threads need it too */
                eeh_companions_put(cc, &p, study_job_companion(&todo[t]), &tres[t].summary, NULL);
        }
    }
    for (size_t c = 0; c < keep && !rs; c++) {
        add_shared(b, key[c]); /* sent or failed: not tried again */
        eeh_params p;
        void *blob = NULL;
        size_t len = 0;
        if (study_runner_params(b->r, &cand[c], &p, NULL) ||
            eeh_companions_export(cc, &p, study_job_companion(&cand[c]), &blob, &len, NULL))
            continue; /* failed (its jobs fail with the message), or evicted already */
        char *msg = malloc(sizeof cand[c] + len);
        if (!msg || sizeof cand[c] + len > (size_t)INT_MAX) {
            free(msg), free(blob);
            continue;
        }
        memcpy(msg, &cand[c], sizeof cand[c]);
        memcpy(msg + sizeof cand[c], blob, len);
        free(blob);
        b->out[b->n_out] = msg;
        for (int k = 0; k < b->size; k++) {
            MPI_Request *rq = &b->out_rq[b->n_out * (size_t)b->size + (size_t)k];
            *rq = MPI_REQUEST_NULL;
            if (k > 0 && !b->w[k].lost) MPI_Isend(msg, (int)(sizeof cand[c] + len), MPI_BYTE, k, TAG_COMPANION, b->comm, rq);
        }
        b->n_out++;
    }
    return rs;
}

/* The companion messages of this batch have left (or their rank was lost). */
static void share_done(mpi_backend *b)
{
    for (size_t j = 0; j < b->n_out; j++)
        for (int k = 1; k < b->size; k++) {
            MPI_Request *rq = &b->out_rq[j * (size_t)b->size + (size_t)k];
            if (*rq == MPI_REQUEST_NULL) continue;
            if (b->w[k].lost) MPI_Request_free(rq);
            else MPI_Wait(rq, MPI_STATUS_IGNORE);
        }
    for (size_t j = 0; j < b->n_out; j++) {
        int freed = 1; /* a buffer a lost rank's send may still read stays (not freed) */
        for (int k = 1; k < b->size; k++) freed &= !b->w[k].lost;
        if (freed) free(b->out[j]);
    }
    b->n_out = 0;
}

static eeh_status mpi_run(study_backend *base, const study_job *jobs, size_t n, study_result *results,
                          study_done_fn done, void *user, eeh_error *err)
{
    mpi_backend *b = (mpi_backend *)base;
    eeh_status rs = share_companions(b, jobs, n, err);
    if (!rs) rs = run_batch(b, jobs, n, results, done, user, err);
    else
        for (size_t i = 0; i < n; i++) results[i].ran = 0;
    share_done(b);
    return rs;
}

static void mpi_destroy(study_backend *base)
{
    mpi_backend *b = (mpi_backend *)base;
    if (b->ss) b->ss->last_seq = b->seq;
    if (b->th_ok) {
        pthread_mutex_lock(&b->mu);
        b->quit = 1;
        pthread_cond_broadcast(&b->cv);
        pthread_mutex_unlock(&b->mu);
        pthread_join(b->th, NULL);
    }
    eeh_evaluator_destroy(b->ev);
    pthread_mutex_destroy(&b->mu);
    pthread_cond_destroy(&b->cv);
    eeh_evaluator_destroy(b->ev_share);
    free(b->w), free(b->recvbuf), free(b->pk), free(b->redo), free(b->shared), free(b->out_rq);
    free(b);
}

static const study_backend_ops mpi_ops = {"mpi", mpi_run, mpi_workers, mpi_destroy};

eeh_status study_backend_mpi(study_backend **out, const study_runner *r, MPI_Comm comm, int local, eeh_error *err)
{
    mpi_backend *b = calloc(1, sizeof *b);
    if (!b) return eeh_fail(err, EEH_E_NOMEM, "out of memory");
    b->base.ops = &mpi_ops;
    b->r = r;
    b->comm = comm;
    MPI_Comm_size(comm, &b->size);
    pthread_mutex_init(&b->mu, NULL);
    pthread_cond_init(&b->cv, NULL);
    b->w = calloc((size_t)b->size, sizeof *b->w);
    b->recvbuf = calloc(1, sizeof *b->recvbuf);
    b->pk = malloc(PACK_MAX);
    b->redo = calloc((size_t)b->size * DEPTH, sizeof *b->redo);
    b->ss = session_of(comm);
    if (b->ss) {
        b->seq = b->ss->last_seq;
        pthread_mutex_lock(&b->ss->mu);
        b->ss->tolerate = 1; /* from now on a lost worker's jobs run elsewhere */
        pthread_mutex_unlock(&b->ss->mu);
    }
    eeh_status s = !b->w || !b->recvbuf || !b->pk || !b->redo ? eeh_fail(err, EEH_E_NOMEM, "out of memory")
                       : study_runner_evaluator(r, &b->ev, err);
    if (!s && (local || b->size < 2)) {
        if (pthread_create(&b->th, NULL, local_main, b) == 0) b->th_ok = 1;
        else if (b->size < 2) s = eeh_fail(err, EEH_E_NOMEM, "cannot start a thread");
        /* else: rank 0 only hands out jobs */
    }
    if (s) {
        mpi_destroy(&b->base);
        return s;
    }
    *out = &b->base;
    return EEH_OK;
}
