/* bench_simulate.c: median wall time of the default simulation (one car at
 * 300 km/h crossing the observation point, default converged settings,
 * track only: eeh.mount = none) for each integrator, steps per second, and
 * the ratio CVODE / Newmark measured in the same run.
 * Usage: bench_simulate [newmark_runs [cvode_runs]]  (defaults 7 and 3). */
#include <stdio.h>
#include <stdlib.h>

#include "eeh/sim.h"

static int cmp(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

static int bench(int integrator, int runs, double *median, double *steps)
{
    eeh_params p;
    eeh_params_default(&p);
    p.mount = EEH_MOUNT_NONE;
    p.integrator = integrator;
    double *t = malloc((size_t)runs * sizeof *t);
    if (!t) return 1;
    for (int i = 0; i < runs; i++) {
        eeh_summary s;
        eeh_error err = {0};
        if (eeh_run(&p, NULL, &s, &err) != EEH_OK) {
            fprintf(stderr, "bench_simulate: %s\n", err.msg);
            free(t);
            return 1;
        }
        t[i] = s.wall_time;
        *steps = s.steps;
    }
    qsort(t, (size_t)runs, sizeof *t, cmp);
    *median = t[runs / 2];
    free(t);
    return 0;
}

int main(int argc, char **argv)
{
    int nn = argc > 1 ? atoi(argv[1]) : 7, nc = argc > 2 ? atoi(argv[2]) : 3;
    double tn, sn, tc = 0, sc = 0;
    if (nn < 1 || nc < 0 || bench(EEH_INT_NEWMARK, nn, &tn, &sn)) return 1;
    printf("newmark: median %.4f s over %d runs, %.0f steps, %.0f steps/s\n", tn, nn, sn, sn / tn);
    if (nc > 0) {
        if (bench(EEH_INT_CVODE, nc, &tc, &sc)) return 1;
        printf("cvode:   median %.4f s over %d runs, %.0f steps, %.0f steps/s, %.1fx newmark\n", tc, nc, sc, sc / tc,
               tc / tn);
    }
    return 0;
}
