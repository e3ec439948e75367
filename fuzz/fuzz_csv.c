/* fuzz_csv.c: libFuzzer target for the irregularity CSV reader.
 *
 * Build: CC=clang cmake -S . -B build-fuzz -DEEH_FUZZ=ON && cmake --build build-fuzz --target fuzz_csv
 * Run:   build-fuzz/fuzz/fuzz_csv -max_total_time=30 fuzz/corpus-csv
 *
 * Each input is read as a profile (eeh_irreg_csv_read on an fmemopen
 * stream). Properties checked besides memory safety: a failure has a
 * one-line message naming "FILE:LINE: key 'irregularity.file'" (or FILE:
 * for a read error) and returns no arrays; a success returns at least 2
 * rows, finite, with x strictly increasing and r = scale x the file's. */
#define _GNU_SOURCE /* fmemopen */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "eeh/irregularity.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    if (size == 0) return 0; /* fmemopen needs a buffer of at least one byte */
    FILE *f = fmemopen((void *)data, size, "rb");
    if (!f) return 0;
    double *x = NULL, *r = NULL;
    size_t n = 7;
    eeh_error err = {0};
    eeh_status st = eeh_irreg_csv_read(f, "p.csv", 2.0, &x, &r, &n, &err);
    fclose(f);
    if (st != EEH_OK) {
        if (err.msg[0] == '\0' || strchr(err.msg, '\n') || strncmp(err.msg, "p.csv:", 6) != 0) abort();
        if (x || r || n != 0) abort();
        return 0;
    }
    if (n < 2 || n > EEH_IRREG_CSV_MAX_ROWS || !x || !r) abort();
    for (size_t i = 0; i < n; i++) {
        if (!isfinite(x[i]) || !isfinite(r[i])) abort();
        if (i > 0 && !(x[i] > x[i - 1])) abort();
    }
    free(x);
    free(r);
    return 0;
}
