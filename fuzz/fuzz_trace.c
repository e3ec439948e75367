/* fuzz_trace.c: libFuzzer target for the measured-trace reader of a
 * calibration target (trace = CSV, column = NAME, statistic = ...:
 * study_cal_trace_stat in src/study/kinds/calibrate.c).
 *
 * Build: CC=clang cmake -S . -B build-fuzz -DEEH_FUZZ=ON && cmake --build build-fuzz --target fuzz_trace
 * Run:   build-fuzz/fuzz/fuzz_trace -max_total_time=30 fuzz/corpus-trace
 *
 * Each input is read as a trace (fmemopen) for column "v" with every
 * statistic. Properties checked besides memory safety: a failure has a
 * one-line message naming the file ("t.csv"), and a NUL byte is always a
 * failure; a success gives a finite value, with min <= mean <= max,
 * |mean| <= rms <= absmax, std <= rms, absmax = max(|min|, |max|) (exact:
 * the same numbers). */
#define _GNU_SOURCE /* fmemopen */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "study/core/internal.h"

static int stat_of(const uint8_t *data, size_t size, const char *stat, double *v)
{
    FILE *f = fmemopen((void *)data, size, "rb");
    if (!f) abort();
    char why[1024] = "";
    eeh_status s = study_cal_trace_stat(f, "t.csv", "v", stat, v, why, sizeof why);
    fclose(f);
    if (s) {
        if (!why[0] || strchr(why, '\n') || !strstr(why, "t.csv")) abort();
        return 0;
    }
    if (!isfinite(*v)) abort();
    return 1;
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    if (size == 0) return 0; /* fmemopen needs a buffer of at least one byte */
    static const char *const stats[] = {"rms", "mean", "std", "max", "min", "absmax"};
    double v[6];
    int ok = stat_of(data, size, stats[0], &v[0]);
    for (int k = 1; k < 6; k++)
        if (stat_of(data, size, stats[k], &v[k]) != ok) abort(); /* the statistic does not decide what is read */
    if (ok && memchr(data, '\0', size)) abort();
    if (!ok) return 0;
    double rms = v[0], mean = v[1], sd = v[2], mx = v[3], mn = v[4], amx = v[5];
    double tol = 1e-9 * fmax(1.0, amx);
    if (!(mn <= mx) || mean < mn - tol || mean > mx + tol) abort();
    if (fabs(mean) > rms + tol || rms > amx + tol || sd > rms + tol) abort();
    if (amx != fmax(fabs(mn), fabs(mx))) abort();
    return 0;
}
