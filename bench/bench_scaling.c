/* bench_scaling.c: the thread pool's scaling (eeh scan -j1 vs -j2) against
 * the machine's own ceiling, measured in the same run.
 *
 * The study: issue 13's figure, a two-way scan of 32 designs (lever.ratio
 * 1..12 at lever.EI = 1000 N m^2, the rest the defaults; bench/mpi/
 * scaling.sh runs the same problem under mpirun). Each measurement is a
 * fresh child process (fork; nothing shared: no warm companion store, no
 * warmed allocator) running eeh_study_scan without an output folder, and
 * reporting the study's own wall time (r.wall_time) and its CPU time:
 *   one    one child, 1 thread, alone;
 *   pair   two such children at once: the wall time until both are done;
 *          2 x one / pair is the CEILING, what two independent
 *          single-thread processes get out of the machine (cores, caches,
 *          memory bandwidth, the other users of a shared machine);
 *   pool   one child with 2 threads (the pool): one / pool is the scaling.
 * The three run interleaved, the order rotating from round to round, R
 * rounds; medians of the times and of the per-round ratios. The pool's
 * scaling is the tool's figure only as far as the ceiling allows: the
 * last line gives pool / ceiling (1 = the pool gets whatever two processes
 * get).
 * Usage (from the repository root): build/bench/bench_scaling [rounds] [designs]. */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include "eeh/study.h"
#include "timing.h"

typedef struct child_out {
    int ok;
    double study, cpu; /* s: the study's wall time, the child's CPU time */
    double busy;       /* the study's workers: time in evaluations / (study x workers) */
    long simulated;
} child_out;

static const char *problem_text(int designs, char *buf, size_t n)
{
    snprintf(buf, n,
             "[lever]\nEI = 1000\n[variable lever.ratio]\nlower = 1\nupper = 12\n[objective]\nmaximize = paf\n"
             "[scan]\nmethod = grid\npoints = %d\n",
             designs);
    return buf;
}

/* In the child: the scan with `threads` workers; writes a child_out to fd. */
static void child(const char *path, int threads, int fd)
{
    child_out o = {0};
    eeh_study st;
    eeh_error err = {0};
    eeh_study_result r;
    if (eeh_study_load(&st, path, &err) == EEH_OK) {
        st.threads = threads;
        eeh_study_options opt = {0};
        opt.quiet = 1;
        if (eeh_study_scan(&st, &opt, &r, &err) == EEH_OK) {
            o.ok = r.found && r.counts.simulated > 0;
            o.study = r.wall_time;
            o.simulated = r.counts.simulated;
            o.busy = r.counts.job_time / (r.wall_time * (r.counts.workers > 0 ? r.counts.workers : 1));
            eeh_study_result_destroy(&r);
        }
    }
    if (!o.ok) fprintf(stderr, "bench_scaling: %s\n", err.msg[0] ? err.msg : "the scan found nothing");
    struct rusage ru;
    getrusage(RUSAGE_SELF, &ru);
    o.cpu = (double)ru.ru_utime.tv_sec + 1e-6 * (double)ru.ru_utime.tv_usec + (double)ru.ru_stime.tv_sec +
            1e-6 * (double)ru.ru_stime.tv_usec;
    if (write(fd, &o, sizeof o) != (ssize_t)sizeof o) _exit(1);
    _exit(o.ok ? 0 : 1);
}

/* Start k children (threads each) at once; wait for all; *wall: until the last is done. */
static int run_children(const char *path, int k, int threads, child_out *out, double *wall)
{
    int fds[2][2];
    pid_t pid[2];
    fflush(NULL);
    double t0 = bt_now();
    for (int i = 0; i < k; i++) {
        if (pipe(fds[i])) return -1;
        pid[i] = fork();
        if (pid[i] < 0) return -1;
        if (pid[i] == 0) {
            close(fds[i][0]);
            child(path, threads, fds[i][1]);
        }
        close(fds[i][1]);
    }
    int bad = 0;
    for (int i = 0; i < k; i++) {
        int status;
        if (read(fds[i][0], &out[i], sizeof out[i]) != (ssize_t)sizeof out[i]) bad = 1;
        close(fds[i][0]);
        if (waitpid(pid[i], &status, 0) < 0 || !WIFEXITED(status) || WEXITSTATUS(status)) bad = 1;
    }
    *wall = bt_now() - t0;
    return bad || !out[0].ok || (k > 1 && !out[1].ok) ? -1 : 0;
}

int main(int argc, char **argv)
{
    int R = argc > 1 ? atoi(argv[1]) : 5, N = argc > 2 ? atoi(argv[2]) : 32;
    if (R < 1 || R > 64 || N < 2 || N > 1000) {
        fprintf(stderr, "usage: bench_scaling [rounds 1..64] [designs 2..1000]\n");
        return 2;
    }
    char dir[] = "/tmp/bench_scaling_XXXXXX", path[64], text[512];
    if (!mkdtemp(dir)) return 1;
    snprintf(path, sizeof path, "%s/scan.ini", dir);
    FILE *f = fopen(path, "w");
    if (!f || fputs(problem_text(N, text, sizeof text), f) < 0 || fclose(f)) return 1;
    double load0 = bt_load();
    double one[64], pair[64], pool[64], ceil_r[64], pool_r[64], eff[64];
    double cpu1[64], cpu2[64], pair_each[128], busy1[64], busy2[64];
    long sims = 0;
    for (int r = 0; r < R; r++) {
        for (int step = 0; step < 3; step++) {
            child_out o[2];
            double w;
            int which = (step + r) % 3; /* rotate the order from round to round */
            int rc = which == 0 ? run_children(path, 1, 1, o, &w)
                     : which == 1 ? run_children(path, 2, 1, o, &w)
                                  : run_children(path, 1, 2, o, &w);
            if (rc) {
                unlink(path), rmdir(dir);
                return 1;
            }
            if (which == 0) one[r] = o[0].study, cpu1[r] = o[0].cpu, sims = o[0].simulated, busy1[r] = o[0].busy;
            /* the pair: until both are done, on the children's own clock
             * (both start within a fork of each other) */
            if (which == 1) pair[r] = fmax(o[0].study, o[1].study), pair_each[2 * r] = o[0].study,
                            pair_each[2 * r + 1] = o[1].study;
            if (which == 2) pool[r] = o[0].study, cpu2[r] = o[0].cpu, busy2[r] = o[0].busy;
        }
        ceil_r[r] = 2 * one[r] / pair[r];
        pool_r[r] = one[r] / pool[r];
        eff[r] = pool_r[r] / ceil_r[r];
    }
    unlink(path), rmdir(dir);
    double one_r[64], pair_r[64], pool_t[64], ceil_c[64], pool_c[64]; /* copies: bt_median sorts */
    memcpy(one_r, one, sizeof one), memcpy(pair_r, pair, sizeof pair), memcpy(pool_t, pool, sizeof pool);
    memcpy(ceil_c, ceil_r, sizeof ceil_r), memcpy(pool_c, pool_r, sizeof pool_r);
    double load1 = bt_load();
    printf("bench_scaling: two-way scan of %d designs (%ld simulated), %d rounds, %ld cores, load average %.2f before, "
           "%.2f after (medians)\n",
           N, sims, R, sysconf(_SC_NPROCESSORS_ONLN), load0, load1);
    printf("  1 thread alone                 %7.3f s  (CPU %.3f s)\n", bt_median(one, R), bt_median(cpu1, R));
    printf("  two 1-thread processes at once %7.3f s  (each %.3f s)  ceiling 2 x one / pair = %.2fx\n", bt_median(pair, R),
           bt_median(pair_each, 2 * R), bt_median(ceil_r, R));
    printf("  2 threads (the pool)           %7.3f s  (CPU %.3f s)  scaling one / pool = %.2fx\n", bt_median(pool, R),
           bt_median(cpu2, R), bt_median(pool_r, R));
    printf("  the pool against the ceiling   %7.2f   (1 = what two independent processes get)\n", bt_median(eff, R));
    printf("  workers busy (time in evaluations / (study x workers)): 1 thread %.1f %%, pool of 2 %.1f %%\n",
           100 * bt_median(busy1, R), 100 * bt_median(busy2, R));
    printf("  per round (one, pair, pool s; ceiling, scaling):");
    for (int r = 0; r < R; r++) printf(" [%.2f %.2f %.2f; %.2f %.2f]", one_r[r], pair_r[r], pool_t[r], ceil_c[r], pool_c[r]);
    printf("\n");
    return 0;
}
