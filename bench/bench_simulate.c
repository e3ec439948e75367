/* bench_simulate.c: median wall time of the default simulation (one car at
 * 300 km/h crossing the observation point, default converged settings,
 * track only: eeh.mount = none) for each integrator, steps per second, and
 * the ratio CVODE / Newmark measured in the same run, in wall time and in
 * process CPU time (on a shared machine the CPU time is the steadier one).
 * Usage: bench_simulate [newmark_runs [cvode_runs]]  (defaults 7 and 3). */
#include <stdio.h>
#include <stdlib.h>
#include <time.h>

#include "eeh/sim.h"

static int cmp(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

static double cpu(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static int bench(int integrator, int runs, double *median, double *cmedian, double *steps)
{
    eeh_params p;
    eeh_params_default(&p);
    p.mount = EEH_MOUNT_NONE;
    p.integrator = integrator;
    double *t = malloc(2 * (size_t)runs * sizeof *t), *c = t + runs;
    if (!t) return 1;
    for (int i = 0; i < runs; i++) {
        eeh_summary s;
        eeh_error err = {0};
        double c0 = cpu();
        if (eeh_run(&p, NULL, &s, &err) != EEH_OK) {
            fprintf(stderr, "bench_simulate: %s\n", err.msg);
            free(t);
            return 1;
        }
        c[i] = cpu() - c0;
        t[i] = s.wall_time;
        *steps = s.steps;
    }
    qsort(t, (size_t)runs, sizeof *t, cmp);
    qsort(c, (size_t)runs, sizeof *c, cmp);
    *median = t[runs / 2];
    *cmedian = c[runs / 2];
    free(t);
    return 0;
}

int main(int argc, char **argv)
{
    int nn = argc > 1 ? atoi(argv[1]) : 7, nc = argc > 2 ? atoi(argv[2]) : 3;
    double tn, cn, sn, tc = 0, cc = 0, sc = 0;
    if (nn < 1 || nc < 0 || bench(EEH_INT_NEWMARK, nn, &tn, &cn, &sn)) return 1;
    printf("newmark: median %.4f s (cpu %.4f s) over %d runs, %.0f steps, %.0f steps/s\n", tn, cn, nn, sn, sn / tn);
    if (nc > 0) {
        if (bench(EEH_INT_CVODE, nc, &tc, &cc, &sc)) return 1;
        printf("cvode:   median %.4f s (cpu %.4f s) over %d runs, %.0f steps, %.0f steps/s, %.1fx newmark (cpu %.1fx)\n",
               tc, cc, nc, sc, sc / tc, tc / tn, cc / cn);
    }
    return 0;
}
