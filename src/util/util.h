/* util.h: the library's non-domain helpers (internal; not installed, not
 * exported from libeeh.so: cmake/EehExports.cmake exports only what
 * include/eeh/ declares, and tests/install/exports.sh fails if a function
 * declared here is exported or declared in a public header). A hash, a
 * PRNG, mkdir -p and a Markdown table writer serve eeh's own code, the
 * tests and the benchmarks; a program using libeeh brings its own.
 * Definitions: eeh_fnv1a64 src/study/engine.c, eeh_rng_* src/model/irregularity.c,
 * eeh_mkdir_p src/io/atomic.c, eeh_md_table src/report/markdown.c. */
#ifndef EEH_UTIL_H
#define EEH_UTIL_H

#include <stddef.h>
#include <stdint.h>
#include <stdio.h>

#include "eeh/status.h"

/* FNV-1a 64-bit hash (h = 0 starts a new hash). */
uint64_t eeh_fnv1a64(const void *data, size_t n, uint64_t h);

/* The project's deterministic PRNG (splitmix64-seeded xoshiro256**). */
typedef struct eeh_rng { uint64_t s[4]; } eeh_rng;
void eeh_rng_seed(eeh_rng *r, uint64_t seed);
uint64_t eeh_rng_next(eeh_rng *r);
double eeh_rng_uniform(eeh_rng *r); /* in [0, 1) */

/* mkdir -p (mode 0777 before umask). Existing directories are fine. */
eeh_status eeh_mkdir_p(const char *dir, eeh_error *err);

/* A Markdown table: header of ncols cells, then nrows rows of ncols cells
 * (cells row-major; NULL cell = empty). '|' in cells is escaped. */
eeh_status eeh_md_table(FILE *fp, size_t ncols, const char *const *header, size_t nrows, const char *const *cells,
                        eeh_error *err);

#endif
