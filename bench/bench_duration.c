/* bench_duration.c: cost against simulated duration, track only (issue 10:
 * a run 8x longer should cost <= 9x). The default run (0.3888 s) and one 8x
 * as long (the train running on past the observation point), on the full
 * rail and on the sliding rail (track.rail = sliding), both at
 * track.end_margin = 18 m (the margin docs/model.md asks of the sliding rail
 * for acceleration figures). Median process CPU time and wall time of each,
 * the 8x / 1x ratio of each rail, measured in the same process.
 * Usage: bench_duration [runs]  (default 3). */
#include <stdio.h>
#include <stdlib.h>
#include <time.h>

#include "eeh/sim.h"

static double clk(clockid_t c)
{
    struct timespec ts;
    clock_gettime(c, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static int cmp(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

static void set(eeh_params *p, const char *k, const char *v)
{
    eeh_error err = {0};
    if (eeh_params_set(p, k, v, &err) != EEH_OK) {
        fprintf(stderr, "bench_duration: %s\n", err.msg);
        exit(1);
    }
}

/* median CPU and wall time of `runs` runs */
static void bench(const char *rail, const char *duration, int runs, double *cpu, double *wall)
{
    eeh_params p;
    eeh_params_default(&p);
    set(&p, "eeh.mount", "none");
    set(&p, "track.end_margin", "18");
    set(&p, "irregularity.components", "2048");
    set(&p, "track.rail", rail);
    set(&p, "solver.duration", duration);
    double c[32], w[32];
    for (int i = 0; i < runs; i++) {
        eeh_summary s;
        eeh_error err = {0};
        double c0 = clk(CLOCK_PROCESS_CPUTIME_ID), w0 = clk(CLOCK_MONOTONIC);
        if (eeh_run(&p, NULL, &s, &err) != EEH_OK) {
            fprintf(stderr, "bench_duration: %s\n", err.msg);
            exit(1);
        }
        c[i] = clk(CLOCK_PROCESS_CPUTIME_ID) - c0;
        w[i] = clk(CLOCK_MONOTONIC) - w0;
    }
    qsort(c, (size_t)runs, sizeof *c, cmp);
    qsort(w, (size_t)runs, sizeof *w, cmp);
    *cpu = c[runs / 2];
    *wall = w[runs / 2];
}

int main(int argc, char **argv)
{
    int runs = argc > 1 ? atoi(argv[1]) : 3;
    if (runs < 1) runs = 1;
    if (runs > 32) runs = 32;
    const char *rails[2] = {"full", "sliding"};
    for (int r = 0; r < 2; r++) {
        double c1, w1, c8, w8;
        bench(rails[r], "0.3888", runs, &c1, &w1);
        bench(rails[r], "3.1104", runs, &c8, &w8);
        printf("%-7s rail: 1x %.3f s cpu (%.3f s wall), 8x %.3f s cpu (%.3f s wall): 8x costs %.1fx (cpu), %.1fx (wall)\n",
               rails[r], c1, w1, c8, w8, c8 / c1, w8 / w1);
    }
    return 0;
}
