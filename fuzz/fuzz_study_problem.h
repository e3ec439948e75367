/* fuzz_study_problem.h: the study the journal and report fuzz targets read
 * against (header-only, shared by fuzz_journal.c and fuzz_report.c): the
 * analytic problem, parsed once from memory as "fuzz.ini". The seed corpora
 * (fuzz/corpus-journal, fuzz/corpus-report) were written by
 * `eeh optimize fuzz.ini --out DIR` on exactly this text, so their hash and
 * columns match and mutations reach the record and member checks. */
#ifndef EEH_FUZZ_STUDY_PROBLEM_H
#define EEH_FUZZ_STUDY_PROBLEM_H

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "eeh/problem.h"
#include "eeh/study.h"
#include "util/util.h"

static const char fuzz_problem_text[] = "[run]\nkind = analytic\n"
                                        "[variable analytic.x]\nlower = -3\nupper = 3\n"
                                        "[variable analytic.y]\nlower = -3\nupper = 3\n"
                                        "[objective]\nminimize = analytic_f\n"
                                        "[constraint analytic_f]\nmax = 50\n"
                                        "[study]\nalgorithm = GN_DIRECT_L\nlocal = LN_BOBYQA\nmaxeval = 12\n"
                                        "local_maxeval = 6\nslice_points = 0\n";

static const eeh_study *fuzz_study(void)
{
    static eeh_study st;
    static int ready;
    if (!ready) {
        eeh_problem pb;
        eeh_problem_create(&pb);
        eeh_error err = {0};
        if (eeh_problem_parse(&pb, "fuzz.ini", fuzz_problem_text, sizeof fuzz_problem_text - 1, &err) ||
            eeh_study_from_problem(&st, &pb, &err))
            abort();
        st.problem_hash = eeh_fnv1a64(fuzz_problem_text, sizeof fuzz_problem_text - 1, 0);
        snprintf(st.name, sizeof st.name, "fuzz"); /* as eeh_problem_read names fuzz.ini */
        eeh_problem_destroy(&pb);
        ready = 1;
    }
    return &st;
}

/* The calibration the journal fuzz target reads calibrate journals against
 * (the same analytic problem with two targets instead of the objective),
 * loaded once from a file fuzz_cal.ini in a fresh temporary folder (a
 * calibration loads from a path). The seeds fuzz/corpus-journal/cal_*.tsv
 * were written by `eeh calibrate fuzz_cal.ini --out DIR` on exactly this
 * text. (mkdtemp: the includer defines _XOPEN_SOURCE 700 first.) */
static const char fuzz_cal_text[] = "[run]\nkind = analytic\n"
                                    "[variable analytic.x]\nlower = -3\nupper = 3\n"
                                    "[variable analytic.y]\nlower = -3\nupper = 3\n"
                                    "[target a]\nfigure = analytic_f\nvalue = 3\n"
                                    "[target b]\nfigure = analytic_q\nvalue = 0.5\nscale = log\n"
                                    "[constraint analytic_f]\nmax = 50\n"
                                    "[study]\nalgorithm = GN_DIRECT_L\nlocal = LN_BOBYQA\nmaxeval = 12\n"
                                    "local_maxeval = 6\n";

static const eeh_calibration *fuzz_calibration(void)
{
    static eeh_calibration *c;
    if (!c) {
        char dir[] = "/tmp/eeh-fuzz-XXXXXX", path[64];
        if (!mkdtemp(dir)) abort();
        snprintf(path, sizeof path, "%s/fuzz_cal.ini", dir);
        FILE *f = fopen(path, "wb");
        if (!f || fwrite(fuzz_cal_text, 1, sizeof fuzz_cal_text - 1, f) != sizeof fuzz_cal_text - 1) abort();
        fclose(f);
        eeh_error err = {0};
        if (eeh_calibration_create(&c, path, &err)) abort();
        remove(path);
        remove(dir);
    }
    return c;
}

#endif
