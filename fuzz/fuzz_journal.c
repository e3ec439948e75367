/* fuzz_journal.c: libFuzzer target for the study journal reader
 * (study_journal_parse, what `--resume` runs on journal-COMMAND.tsv), for
 * a study's journal and for a calibration's (journal-calibrate.tsv: fitted
 * values instead of the summary figures, status ok|infeasible|failed):
 * every input is read by both.
 *
 * Build: CC=clang cmake -S . -B build-fuzz -DEEH_FUZZ=ON && cmake --build build-fuzz --target fuzz_journal
 * Run:   build-fuzz/fuzz/fuzz_journal -max_total_time=30 fuzz/corpus-journal
 *
 * Properties checked besides memory safety: an error is one line; the bytes
 * kept end at a line end; every complete record line is either loaded or
 * counted bad (none lost, none taken twice); every loaded design is finite
 * and distinct; and reading just the kept bytes loads the same records
 * with nothing cut (what resume leaves in the file reads back the same);
 * a calibration's loaded design has a finite cost unless it failed, and is
 * feasible only if it did not. */
#define _XOPEN_SOURCE 700 /* mkdtemp (fuzz_study_problem.h) */
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "fuzz_study_problem.h"
#include "study/core/internal.h"

static long parse(int cal, const uint8_t *data, size_t size, study_journal_scan *js, eeh_study_point **pts, size_t *n)
{
    study_engine *e;
    eeh_error err = {0};
    eeh_study_options o = {0};
    o.quiet = 1;
    if (cal ? study_cal_engine(&e, fuzz_calibration(), NULL, &o, "calibrate", &err)
            : study_engine_create(&e, fuzz_study(), &o, "optimize", NULL, 0, &err))
        abort();
    eeh_status s = study_journal_parse(e, "fuzz.tsv", (const char *)data, size, js, &err);
    long resumed = -1;
    if (s) {
        if (s != EEH_E_INPUT && s != EEH_E_NOMEM) abort();
        if (!err.msg[0] || strchr(err.msg, '\n')) abort();
    } else {
        resumed = study_counts(e).resumed;
        *pts = study_all_points(e, n);
    }
    study_engine_destroy(e);
    return resumed;
}

static void one(int cal, const uint8_t *data, size_t size)
{
    study_journal_scan js, js2;
    eeh_study_point *pts = NULL, *pts2 = NULL;
    size_t n = 0, n2 = 0;
    long resumed = parse(cal, data, size, &js, &pts, &n);
    if (resumed < 0) return;
    if (js.keep > size || (js.keep && data[js.keep - 1] != '\n')) abort();
    if ((size_t)resumed != n) abort();
    if (js.keep) {
        long lines = 0;
        for (size_t i = 0; i < js.keep; i++) lines += data[i] == '\n';
        if (resumed + js.bad != lines - 2) abort(); /* two header lines */
    } else if (resumed || js.bad) {
        abort();
    }
    const eeh_study *st = cal ? eeh_calibration_study(fuzz_calibration()) : fuzz_study();
    for (size_t i = 0; i < n; i++) {
        if (cal && pts[i].ok && !isfinite(pts[i].f)) abort();
        if (cal && !pts[i].ok && pts[i].feasible) abort();
        for (size_t k = 0; k < st->n_var; k++)
            if (!isfinite(pts[i].x[k])) abort();
        for (size_t j = 0; j < i; j++)
            if (!memcmp(pts[i].x, pts[j].x, st->n_var * sizeof(double))) abort();
    }
    if (parse(cal, data, js.keep, &js2, &pts2, &n2) != resumed || js2.cut || js2.bad != js.bad ||
        n2 != n)
        abort();
    for (size_t i = 0; i < n; i++)
        if (memcmp(pts[i].x, pts2[i].x, sizeof pts[i].x) || pts[i].seq != pts2[i].seq) abort();
    free(pts);
    free(pts2);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    one(0, data, size);
    one(1, data, size);
    return 0;
}
