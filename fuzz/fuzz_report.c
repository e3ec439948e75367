/* fuzz_report.c: libFuzzer target for the report reader of `eeh check`
 * (study_report_read, on the bytes of a report.json).
 *
 * Build: CC=clang cmake -S . -B build-fuzz -DEEH_FUZZ=ON && cmake --build build-fuzz --target fuzz_report
 * Run:   build-fuzz/fuzz/fuzz_report -max_total_time=30 fuzz/corpus-report
 *
 * Properties checked besides memory safety: an error is EEH_E_INPUT with a
 * non-empty message; a report that is read has every string
 * terminated inside its field, a hash "fnv1a64:" + 16 hex digits, at most
 * EEH_STUDY_MAX_VARS design values, all finite, and an objective value
 * that is either absent or a number. */
#define _XOPEN_SOURCE 700 /* mkdtemp (fuzz_study_problem.h) */
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "study/core/internal.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    study_report_ref ref;
    eeh_error err = {0};
    eeh_status s = study_report_read("fuzz/report.json", (const char *)data, size, &ref, &err);
    if (s) {
        if (s != EEH_E_INPUT && s != EEH_E_NOMEM) abort();
        /* A message may echo a control character of the report (a string
         * "\n..." in problem.hash); the CLI prints messages on one line
         * with such bytes escaped (eeh_cli_print_error, tests/cli corpus),
         * so here only an empty message is a defect. */
        if (!err.msg[0]) abort();
        return 0;
    }
    if (!memchr(ref.path, '\0', sizeof ref.path) || !memchr(ref.from_report, '\0', sizeof ref.from_report) ||
        !memchr(ref.absolute, '\0', sizeof ref.absolute) || !memchr(ref.figure, '\0', sizeof ref.figure))
        abort();
    if (strlen(ref.hash) != 24 || strncmp(ref.hash, "fnv1a64:", 8) || strspn(ref.hash + 8, "0123456789abcdef") != 16)
        abort();
    if (ref.n_x > EEH_STUDY_MAX_VARS) abort();
    for (size_t i = 0; i < ref.n_x; i++)
        if (!isfinite(ref.x[i]) || !memchr(ref.x_key[i], '\0', sizeof ref.x_key[i])) abort();
    if (ref.has_value ? !isfinite(ref.value) : !isnan(ref.value)) abort();
    return 0;
}
