/* fuzz_problem.c: libFuzzer target for the problem-file parser.
 *
 * Build: CC=clang cmake -S . -B build-fuzz -DEEH_FUZZ=ON && cmake --build build-fuzz --target fuzz_problem
 * Run:   build-fuzz/fuzz/fuzz_problem -max_total_time=60 fuzz/corpus
 *
 * Each input is parsed as a problem file from memory (eeh_problem_parse,
 * the core of eeh_problem_read), then used as --set assignments line by
 * line. Properties checked besides memory safety: every failure has a
 * one-line message, and a failed parse leaves the problem unchanged. */
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "eeh/problem.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    eeh_problem pb;
    eeh_problem_create(&pb);
    eeh_params before = pb.params;
    eeh_error err = {0};
    eeh_status st = eeh_problem_parse(&pb, "fuzz/dir/f.ini", (const char *)data, size, &err);
    if (st != EEH_OK) {
        if (err.msg[0] == '\0' || strchr(err.msg, '\n')) abort();
        if (memcmp(&before, &pb.params, sizeof before) != 0 || pb.n_extra != 0) abort();
    } else {
        for (size_t i = 0; i < pb.n_extra; i++)
            if (pb.extra[i].line < 1) abort();
    }
    /* the same bytes, as --set assignments */
    char line[512];
    size_t k = 0;
    for (size_t i = 0; i <= size; i++) {
        if (i == size || data[i] == '\n' || k + 1 == sizeof line) {
            line[k] = '\0';
            eeh_params saved = pb.params;
            if (eeh_problem_set(&pb, line, &err) != EEH_OK) {
                if (strchr(err.msg, '\n') && !strchr(line, '\n')) abort();
                if (memcmp(&saved, &pb.params, sizeof saved) != 0) abort();
            }
            k = 0;
        } else if (data[i] != '\0') {
            line[k++] = (char)data[i];
        }
    }
    eeh_problem_destroy(&pb);
    return 0;
}
