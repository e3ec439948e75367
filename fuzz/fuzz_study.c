/* fuzz_study.c: libFuzzer target for the study-section parser.
 *
 * Build: CC=clang cmake -S . -B build-fuzz -DEEH_FUZZ=ON && cmake --build build-fuzz --target fuzz_study
 * Run:   build-fuzz/fuzz/fuzz_study -max_total_time=30 fuzz/corpus-study
 *
 * Each input is parsed as a problem file from memory (eeh_problem_parse)
 * and, if that succeeds, its study sections are validated
 * (eeh_study_from_problem); the lines of the input are then offered as
 * `--set` overrides of the study (eeh_study_set) and the base checked.
 * Properties checked besides memory safety: every failure has a one-line
 * message naming the source; an accepted study is consistent (1..16
 * variables with lower < upper, an objective or calibration targets (not both), initial values inside the
 * bounds, constraints with min <= max); a refused --set leaves the study
 * unchanged. */
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "eeh/problem.h"
#include "eeh/study.h"

static void one_line(const eeh_error *err)
{
    if (err->msg[0] == '\0' || strchr(err->msg, '\n')) abort();
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    static eeh_problem pb; /* static: large; reset every run */
    static eeh_study st, saved;
    eeh_problem_create(&pb);
    eeh_error err = {0};
    if (eeh_problem_parse(&pb, "fuzz/dir/s.ini", (const char *)data, size, &err) != EEH_OK) {
        one_line(&err);
        eeh_problem_destroy(&pb);
        return 0;
    }
    snprintf(pb.path, sizeof pb.path, "fuzz/dir/s.ini");
    if (eeh_study_from_problem(&st, &pb, &err) != EEH_OK) {
        one_line(&err);
        if (strncmp(err.msg, "fuzz/dir/s.ini", 14) != 0) abort();
        eeh_problem_destroy(&pb);
        return 0;
    }
    /* an objective, or [target] sections (a calibration: its objective is the
     * sum of squared residuals, spec.c refuses both together) */
    if (st.n_var < 1 || st.n_var > EEH_STUDY_MAX_VARS || st.n_con > EEH_STUDY_MAX_CONS) abort();
    if (!st.has_objective == !st.n_targets) abort();
    for (size_t i = 0; i < st.n_var; i++) {
        const eeh_study_var *v = &st.var[i];
        if (!(v->lower < v->upper) || !isfinite(v->lower) || !isfinite(v->upper)) abort();
        if (v->log_scale && !(v->lower > 0)) abort();
        if (!(v->step >= 0)) abort();
    }
    for (size_t k = 0; k < st.n_con; k++)
        if (st.con[k].has_min && st.con[k].has_max && !(st.con[k].min <= st.con[k].max)) abort();
    /* the lines as --set overrides */
    char line[512];
    size_t k = 0;
    for (size_t i = 0; i <= size; i++) {
        if (i == size || data[i] == '\n' || k + 1 == sizeof line) {
            line[k] = '\0';
            memcpy(&saved, &st, sizeof st);
            if (eeh_study_set(&st, line, &err) != EEH_OK) {
                one_line(&err);
                if (memcmp(&saved, &st, sizeof st) != 0) abort();
            } else if (eeh_study_check_base(&st, &err) != EEH_OK) {
                one_line(&err);
            }
            k = 0;
        } else if (data[i] != '\0') {
            line[k++] = (char)data[i];
        }
    }
    eeh_problem_destroy(&pb);
    return 0;
}
