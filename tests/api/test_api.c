/* test_api.c: the stable API of eeh/api.h from C (the Python module's
 * tests cover it through ctypes, but not under the sanitizers): a case
 * opened, set by key (text, number, enum by index), read back, simulated,
 * its study run with and without an output directory; every refusal
 * changes nothing and names the key. Reference values: the shifted
 * Rastrigin function of run.kind = analytic in closed form
 * (src/sim/evaluate.c) and its optimum (0.3, -0.7), f = 0. */
#include <check.h>
#include <dirent.h>
#include <jansson.h>
#include <math.h>
#include <pthread.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>

#include "eeh/api.h"
#include "eeh/io.h"
#include "eeh/study.h"
#include "io/io_testutil.h"
#include "testutil.h"
#include "util/util.h"

#define RASTRIGIN EEH_SOURCE_DIR "/problems/analytic-rastrigin.ini"

static double rastrigin(double x, double y)
{
    double dx = x - 0.3, dy = y + 0.7;
    return dx * dx + dy * dy + 10.0 * (2.0 - cos(2 * EEHT_PI * dx) - cos(2 * EEHT_PI * dy));
}

static json_t *parse(char *text)
{
    ck_assert_ptr_nonnull(text);
    json_error_t je;
    json_t *j = json_loads(text, 0, &je);
    ck_assert_msg(j, "not JSON: %s", je.text);
    eeh_free(text);
    return j;
}

START_TEST(set_get_and_simulate)
{
    eeh_error err = {0};
    eeh_case *c = NULL;
    ck_assert_int_eq(eeh_case_create(&c, NULL, &err), EEH_OK);
    ck_assert_int_eq(eeh_case_set(c, "run.kind", "analytic", &err), EEH_OK);
    ck_assert_int_eq(eeh_case_set_number(c, "analytic.x", -1.25, &err), EEH_OK);
    ck_assert_int_eq(eeh_case_set(c, "analytic.y", "2.5", &err), EEH_OK);
    double v = 0;
    ck_assert_int_eq(eeh_case_get_number(c, "analytic.x", &v, &err), EEH_OK);
    ck_assert(v == -1.25);
    /* an enum by index is stored by its name */
    ck_assert_int_eq(eeh_case_set_number(c, "solver.integrator", 1, &err), EEH_OK);
    char *text = NULL;
    ck_assert_int_eq(eeh_case_get(c, "solver.integrator", &text, &err), EEH_OK);
    ck_assert_str_eq(text, "cvode");
    eeh_free(text);
    /* refusals change nothing and name the key */
    ck_assert_int_eq(eeh_case_set_number(c, "solver.integrator", 7, &err), EEH_E_INPUT);
    ck_assert_ptr_nonnull(strstr(err.msg, "solver.integrator"));
    ck_assert_int_eq(eeh_case_set(c, "analytic.x", "1e9", &err), EEH_E_INPUT);
    ck_assert_ptr_nonnull(strstr(err.msg, "analytic.x"));
    ck_assert_int_eq(eeh_case_set(c, "no.such", "1", &err), EEH_E_INPUT);
    ck_assert_int_eq(eeh_case_set(c, "study.algorithm", "GN_DIRECT_L", &err), EEH_E_INPUT);
    ck_assert_int_eq(eeh_case_set(c, "a=b", "1", &err), EEH_E_INPUT);
    ck_assert_int_eq(eeh_case_set_number(c, "irregularity.file", 1, &err), EEH_E_INPUT);
    ck_assert_int_eq(eeh_case_get_number(c, "analytic.x", &v, &err), EEH_OK);
    ck_assert(v == -1.25);
    text = NULL;
    ck_assert_int_eq(eeh_case_get(c, "no.such", &text, &err), EEH_E_INPUT);
    ck_assert_ptr_null(text);

    ck_assert_int_eq(eeh_case_params_json(c, &text, &err), EEH_OK);
    json_t *p = parse(text);
    ck_assert(json_real_value(json_object_get(p, "analytic.x")) == -1.25);
    ck_assert_str_eq(json_string_value(json_object_get(p, "solver.integrator")), "cvode");
    json_decref(p);

    ck_assert_int_eq(eeh_case_simulate(c, NULL, &text, &err), EEH_OK);
    json_t *doc = parse(text);
    double f = json_real_value(json_object_get(json_object_get(doc, "summary"), "analytic_f"));
    ck_assert_msg(fabs(f - rastrigin(-1.25, 2.5)) < 1e-12, "f = %.17g, closed form %.17g", f, rastrigin(-1.25, 2.5));
    ck_assert_str_eq(json_string_value(json_object_get(doc, "tool")), "eeh");
    ck_assert_str_eq(json_string_value(json_object_get(doc, "version")), eeh_version());
    json_decref(doc);
    eeh_case_destroy(c);
    eeh_case_destroy(NULL);
}
END_TEST

START_TEST(simulate_writes_trace_and_summary)
{
    const char *dir = tmp_path("simulate");
    remove_tree(dir);
    eeh_error err = {0};
    eeh_case *c = NULL;
    ck_assert_int_eq(eeh_case_create(&c, EEH_SOURCE_DIR "/tests/problems/tiny.ini", &err), EEH_OK);
    char *text = NULL;
    ck_assert_int_eq(eeh_case_simulate(c, dir, &text, &err), EEH_OK);
    json_t *doc = parse(text);
    char path[4400];
    snprintf(path, sizeof path, "%s/summary.json", dir);
    json_error_t je;
    json_t *file = json_load_file(path, 0, &je);
    ck_assert_msg(file, "%s: %s", path, je.text);
    ck_assert(json_equal(file, doc));
    snprintf(path, sizeof path, "%s/trace.csv", dir);
    char *csv = read_text(path);
    ck_assert_ptr_nonnull(csv);
    ck_assert(strncmp(csv, "t [s],", 6) == 0);
    free(csv);
    json_decref(file);
    json_decref(doc);
    /* a run that fails (its irregularity file is missing) writes nothing */
    remove_tree(dir);
    ck_assert_int_eq(eeh_case_set(c, "irregularity.kind", "csv", &err), EEH_OK);
    ck_assert_int_eq(eeh_case_set(c, "irregularity.file", EEH_SOURCE_DIR "/no/such.csv", &err), EEH_OK);
    text = NULL;
    ck_assert_int_eq(eeh_case_simulate(c, dir, &text, &err), EEH_E_IO);
    ck_assert_ptr_null(text);
    ck_assert_ptr_nonnull(strstr(err.msg, "such.csv"));
    struct stat sb;
    ck_assert_msg(stat(dir, &sb) != 0, "a failed run left %s", dir);
    eeh_case_destroy(c);
}
END_TEST

static size_t entries(const char *dir)
{
    DIR *d = opendir(dir);
    if (!d) return 0;
    size_t n = 0;
    struct dirent *e;
    while ((e = readdir(d)))
        if (strcmp(e->d_name, ".") && strcmp(e->d_name, "..")) n++;
    closedir(d);
    return n;
}

START_TEST(study_with_and_without_a_directory)
{
    char tmp[4096], out[4096]; /* tmp_path returns a static buffer */
    snprintf(tmp, sizeof tmp, "%s", tmp_path("tmpdir"));
    snprintf(out, sizeof out, "%s", tmp_path("optimize"));
    remove_tree(tmp);
    remove_tree(out);
    ck_assert_int_eq(eeh_mkdir_p(tmp, NULL), EEH_OK);
    setenv("TMPDIR", tmp, 1);
    eeh_error err = {0};
    eeh_case *c = NULL;
    ck_assert_int_eq(eeh_case_create(&c, RASTRIGIN, &err), EEH_OK);
    char *text = NULL;
    ck_assert_int_eq(eeh_case_study(c, "optimize", NULL, 0, &text, &err), EEH_OK);
    ck_assert_uint_eq(entries(tmp), 0); /* the temporary directory is gone */
    json_t *r1 = parse(text);
    json_t *x = json_object_get(json_object_get(r1, "optimum"), "x");
    /* the problem's [check] tolerance: 1e-5 in x */
    ck_assert(fabs(json_real_value(json_object_get(x, "analytic.x")) - 0.3) < 1e-5);
    ck_assert(fabs(json_real_value(json_object_get(x, "analytic.y")) + 0.7) < 1e-5);

    ck_assert_int_eq(eeh_case_study(c, "optimize", out, 0, &text, &err), EEH_OK);
    json_t *r2 = parse(text);
    ck_assert(json_equal(json_object_get(r1, "optimum"), json_object_get(r2, "optimum"))); /* deterministic */
    char path[4400];
    snprintf(path, sizeof path, "%s/report.json", out);
    json_error_t je;
    json_t *file = json_load_file(path, 0, &je);
    ck_assert_msg(file, "%s: %s", path, je.text);
    ck_assert(json_equal(file, r2));
    json_decref(file);
    /* resume: everything from the journal, same report optimum */
    ck_assert_int_eq(eeh_case_study(c, "optimize", out, 1, &text, &err), EEH_OK);
    json_t *r3 = parse(text);
    /* the same optimum, but for its evaluation's wall time: a design from
     * the journal has none (the journal holds results only; null) */
    json_t *o2 = json_deep_copy(json_object_get(r2, "optimum")), *o3 = json_deep_copy(json_object_get(r3, "optimum"));
    ck_assert(json_is_number(json_object_get(json_object_get(o2, "summary"), "wall_time")));
    ck_assert(json_is_null(json_object_get(json_object_get(o3, "summary"), "wall_time")));
    json_object_del(json_object_get(o2, "summary"), "wall_time");
    json_object_del(json_object_get(o3, "summary"), "wall_time");
    ck_assert(json_equal(o2, o3));
    json_decref(o2), json_decref(o3);
    ck_assert_int_eq(json_integer_value(json_object_get(json_object_get(r3, "evaluations"), "simulated")), 0);

    /* an assignment changes the problem hash */
    ck_assert_int_eq(eeh_case_set(c, "vehicle.speed", "40", &err), EEH_OK);
    ck_assert_int_eq(eeh_case_study(c, "optimize", NULL, 0, &text, &err), EEH_OK);
    json_t *r4 = parse(text);
    ck_assert_str_ne(json_string_value(json_object_get(json_object_get(r4, "problem"), "hash")),
                     json_string_value(json_object_get(json_object_get(r1, "problem"), "hash")));
    /* a scan: its own document */
    ck_assert_int_eq(eeh_case_study(c, "scan", NULL, 0, &text, &err), EEH_OK);
    json_t *sc = parse(text);
    ck_assert_str_eq(json_string_value(json_object_get(sc, "command")), "scan");
    ck_assert_uint_eq(entries(tmp), 0);

    text = NULL;
    /* calibrate is a study kind (issue 22): refused here only because the
     * problem has no [target] (see calibrate_by_the_api) */
    ck_assert_int_eq(eeh_case_study(c, "calibrate", NULL, 0, &text, &err), EEH_E_INPUT);
    ck_assert_msg(strstr(err.msg, "no target") != NULL, "%s", err.msg);
    ck_assert_int_eq(eeh_case_study(c, "tolerance", NULL, 0, &text, &err), EEH_E_INPUT);
    ck_assert_str_eq(err.msg, "study 'tolerance': one of optimize, scan, pareto, calibrate");
    ck_assert_int_eq(eeh_case_study(c, NULL, NULL, 0, &text, &err), EEH_E_INPUT);
    ck_assert_ptr_null(text);
    json_decref(r1);
    json_decref(r2);
    json_decref(r3);
    json_decref(r4);
    json_decref(sc);
    eeh_case_destroy(c);
    unsetenv("TMPDIR");
}
END_TEST

static void *interrupt_later(void *c)
{
    struct timespec ts = {1, 0};
    nanosleep(&ts, NULL);
    eeh_case_interrupt(c);
    return NULL;
}

/* A 400-point scan of track runs (~30 s on the 2-core CI machine) stopped
 * from another thread after 1 s: a clean early end with the best-so-far
 * report, as Ctrl-C gives the command; the case runs normally afterwards. */
START_TEST(interrupt_from_another_thread)
{
    char dir[4096], problem[4200];
    snprintf(dir, sizeof dir, "%s", tmp_path("interrupt"));
    remove_tree(dir);
    ck_assert_int_eq(eeh_mkdir_p(dir, NULL), EEH_OK);
    snprintf(problem, sizeof problem, "%s/slow.ini", dir);
    write_text(problem, "[eeh]\nmount = none\n[irregularity]\nkind = none\n[solver]\nduration = 0.2\n"
                        "[variable vehicle.speed]\nlower = 20\nupper = 80\n[objective]\nmaximize = force_max\n"
                        "[scan]\npoints = 400\n[study]\nthreads = 1\n");
    eeh_error err = {0};
    eeh_case *c = NULL;
    ck_assert_int_eq(eeh_case_create(&c, problem, &err), EEH_OK);
    pthread_t th;
    ck_assert_int_eq(pthread_create(&th, NULL, interrupt_later, c), 0);
    char *text = NULL;
    ck_assert_int_eq(eeh_case_study(c, "scan", NULL, 0, &text, &err), EEH_OK);
    pthread_join(th, NULL);
    json_t *r = parse(text);
    ck_assert(json_is_true(json_object_get(r, "interrupted")));
    json_int_t n = json_integer_value(json_object_get(json_object_get(r, "evaluations"), "simulated"));
    ck_assert_msg(n > 0 && n < 400, "%lld simulated", (long long)n);
    json_decref(r);
    /* the request was cleared: the next study is not stopped (a quick one) */
    eeh_case_destroy(c);
    ck_assert_int_eq(eeh_case_create(&c, RASTRIGIN, &err), EEH_OK);
    /* made before a study begins: that study stops at once, with no report
     * (EEH_E_INTERRUPTED) or, if the engine evaluated a design first, with
     * an interrupted one */
    eeh_case_interrupt(c);
    text = NULL;
    eeh_status st = eeh_case_study(c, "optimize", NULL, 0, &text, &err);
    ck_assert_msg(st == EEH_OK || st == EEH_E_INTERRUPTED, "%s", err.msg);
    if (st == EEH_OK) {
        r = parse(text);
        ck_assert(json_is_true(json_object_get(r, "interrupted")));
        json_decref(r);
    } else {
        ck_assert_ptr_null(text);
        ck_assert_ptr_nonnull(strstr(err.msg, "interrupted"));
    }
    ck_assert_int_eq(eeh_case_study(c, "optimize", NULL, 0, &text, &err), EEH_OK);
    r = parse(text);
    ck_assert(json_is_false(json_object_get(r, "interrupted")));
    json_decref(r);
    eeh_case_destroy(c);
}
END_TEST

/* Issue 22: a C caller reads a run's figures and trace without JSON.
 * Reference: the same run's summary document (eeh_case_simulate) and its
 * trace.csv, which print the same doubles (%.17g in JSON, %.9g in the CSV:
 * equal to 1e-8 relative). */
START_TEST(results_as_values)
{
    const char *dir = tmp_path("result");
    remove_tree(dir);
    eeh_error err = {0};
    eeh_case *c = NULL;
    ck_assert_int_eq(eeh_case_create(&c, EEH_SOURCE_DIR "/tests/problems/tiny.ini", &err), EEH_OK);
    eeh_result *r = NULL;
    ck_assert_msg(eeh_case_run(c, &r, &err) == EEH_OK, "%s", err.msg);
    char *text = NULL;
    ck_assert_int_eq(eeh_case_simulate(c, dir, &text, &err), EEH_OK);
    json_t *doc = parse(text), *summary = json_object_get(doc, "summary"), *units = json_object_get(doc, "units");
    size_t n;
    const eeh_summary_info *t = eeh_summary_table(&n);
    for (size_t i = 0; i < n; i++) {
        double v;
        ck_assert_int_eq(eeh_result_number(r, t[i].name, &v, &err), EEH_OK);
        json_t *j = json_object_get(summary, t[i].name);
        if (!strcmp(t[i].name, "wall_time")) continue; /* the one figure two runs do not share */
        if (json_is_null(j)) ck_assert_msg(isnan(v), "%s: %g, null in the document", t[i].name, v);
        else ck_assert_msg(v == json_number_value(j), "%s: %.17g vs %.17g", t[i].name, v, json_number_value(j));
        ck_assert_str_eq(eeh_result_unit(r, t[i].name), json_string_value(json_object_get(units, t[i].name)));
    }
    double v = 0;
    ck_assert_int_eq(eeh_result_number(r, "pafx", &v, &err), EEH_E_INPUT);
    ck_assert(isnan(v));
    ck_assert_msg(strstr(err.msg, "'pafx'") && strstr(err.msg, "eeh_figures_json"), "%s", err.msg);
    ck_assert_ptr_null(eeh_result_unit(r, "pafx"));
    ck_assert_int_eq(eeh_result_valid(r), json_is_true(json_object_get(doc, "valid")));
    ck_assert_uint_eq(eeh_result_n_warnings(r), json_array_size(json_object_get(doc, "warnings")));
    ck_assert_ptr_null(eeh_result_warning(r, eeh_result_n_warnings(r)));
    ck_assert_ptr_null(eeh_result_estimate(r)); /* tiny.ini is two-way */
    double t0, t1;
    eeh_result_window(r, &t0, &t1);
    ck_assert(t0 == json_number_value(json_array_get(json_object_get(doc, "window"), 0)));
    ck_assert(t1 == json_number_value(json_array_get(json_object_get(doc, "window"), 1)));
    char *again = NULL;
    ck_assert_int_eq(eeh_result_json(r, &again, &err), EEH_OK);
    json_t *d2 = parse(again);
    json_object_del(json_object_get(d2, "summary"), "wall_time");
    json_object_del(summary, "wall_time");
    ck_assert(json_equal(d2, doc)); /* the same document as eeh_case_simulate's */
    json_decref(d2);
    /* the trace: as trace.csv has it */
    char path[4400];
    snprintf(path, sizeof path, "%s/trace.csv", dir);
    char *csv = read_text(path);
    ck_assert_ptr_nonnull(csv);
    size_t rows = 0;
    for (const char *p = csv; *p; p++) rows += *p == '\n';
    ck_assert_uint_eq(eeh_result_n_samples(r), rows - 1); /* less the header */
    ck_assert_str_eq(eeh_result_channel_name(r, 0), "t");
    ck_assert_str_eq(eeh_result_channel_unit(r, 0), "s");
    ck_assert_ptr_null(eeh_result_channel_name(r, eeh_result_n_channels(r)));
    int k = eeh_result_channel_index(r, "F_w1");
    ck_assert_int_gt(k, 0);
    ck_assert_int_eq(eeh_result_channel_index(r, "no_such"), -1);
    ck_assert_str_eq(eeh_result_channel_unit(r, (size_t)k), "N");
    size_t ns = eeh_result_n_samples(r);
    double *f = malloc(ns * sizeof *f);
    ck_assert_uint_eq(eeh_result_channel_copy(r, (size_t)k, f, ns), ns);
    /* the last row of trace.csv, column k */
    const char *last = csv + strlen(csv) - 1;
    while (last > csv && last[-1] != '\n') last--;
    for (int col = 0; col < k; col++) last = strchr(last, ',') + 1;
    double want = strtod(last, NULL);
    ck_assert_msg(fabs(f[ns - 1] - want) <= 1e-8 * fabs(want), "%.17g vs %.17g", f[ns - 1], want);
    free(f);
    free(csv);
    json_decref(doc);
    eeh_result_destroy(r);
    /* library terms, not the command line's: no "--set", no `eeh keys` */
    ck_assert_int_eq(eeh_case_set(c, "lever.EIx", "1", &err), EEH_E_INPUT);
    ck_assert_msg(!strncmp(err.msg, "lever.EIx=1: ", 13) && strstr(err.msg, "eeh_keys_json") && !strstr(err.msg, "--set") &&
                      !strstr(err.msg, "eeh keys"), "%s", err.msg);
    ck_assert_int_eq(eeh_case_get_number(c, "lever.EIx", &v, &err), EEH_E_INPUT);
    ck_assert_msg(strstr(err.msg, "eeh_keys_json") && !strstr(err.msg, "eeh keys"), "%s", err.msg);
    eeh_case_destroy(c);
    remove_tree(dir);
}
END_TEST

/* eeh_case_watch: the callback sees the designs done rising (a count that
 * only grows, up to the report's evaluation count) and a best that
 * never gets worse (minimised Rastrigin: non-increasing, ending at the
 * report's optimum exactly); a non-zero return stops the study after that
 * design with an "interrupted" best-so-far report. */
typedef struct watch_log {
    long calls, last, stop_at;
    double best;
    int ordered, monotone;
} watch_log;

static int watcher(void *user, long designs, double best)
{
    watch_log *w = user;
    w->calls++;
    if (designs <= w->last) w->ordered = 0; /* a batch may finish several designs at once */
    w->last = designs;
    if (!isnan(best) && !isnan(w->best) && best > w->best) w->monotone = 0;
    if (!isnan(best)) w->best = best;
    return w->stop_at > 0 && designs >= w->stop_at;
}

START_TEST(watch_a_study)
{
    eeh_error err = {0};
    eeh_case *c = NULL;
    ck_assert_int_eq(eeh_case_create(&c, RASTRIGIN, &err), EEH_OK);
    watch_log w = {0, 0, 0, NAN, 1, 1};
    eeh_case_watch(c, watcher, &w);
    char *text = NULL;
    ck_assert_msg(eeh_case_study(c, "optimize", NULL, 0, &text, &err) == EEH_OK, "%s", err.msg);
    json_t *r = parse(text);
    json_t *ev = json_object_get(r, "evaluations");
    long total = (long)json_integer_value(json_object_get(ev, "simulated")) +
                 (long)json_integer_value(json_object_get(ev, "cache_hits"));
    ck_assert_int_gt(w.calls, 10);
    ck_assert_msg(w.ordered, "the count of designs done did not only rise");
    ck_assert_msg(w.monotone, "the best got worse");
    ck_assert_int_eq(w.last, total);
    double opt = json_number_value(json_object_get(json_object_get(json_object_get(r, "optimum"), "objective"), "value"));
    ck_assert_msg(w.best == opt, "watch best %.17g, report %.17g", w.best, opt);
    json_decref(r);
    /* stop after 5 designs: the report says interrupted, with at most a
     * chunk of designs in flight more */
    watch_log w2 = {0, 0, 5, NAN, 1, 1};
    eeh_case_watch(c, watcher, &w2);
    ck_assert_msg(eeh_case_study(c, "optimize", NULL, 0, &text, &err) == EEH_OK, "%s", err.msg);
    r = parse(text);
    ck_assert(json_is_true(json_object_get(r, "interrupted")));
    ck_assert_int_lt(w2.last, total);
    json_decref(r);
    eeh_case_watch(c, NULL, NULL);
    eeh_case_destroy(c);
}
END_TEST

/* Every study kind through eeh_case_study: a calibration with a closed-form
 * answer, analytic_q = (x - s)^2 = 0.25 at s = 1 and at s = 0 only for
 * x = 0.5 (src/sim/evaluate.c); NLopt's tolerances and the polish: 1e-6.
 * Without a problem file only optimize runs (the command line's rule). */
START_TEST(calibrate_by_the_api)
{
    char dir[4096], path[4200];
    snprintf(dir, sizeof dir, "%s", tmp_path("calibrate"));
    remove_tree(dir);
    ck_assert_int_eq(eeh_mkdir_p(dir, NULL), EEH_OK);
    snprintf(path, sizeof path, "%s/cal.ini", dir);
    FILE *f = fopen(path, "w");
    ck_assert_ptr_nonnull(f);
    fputs("[run]\nkind = analytic\n[variable analytic.x]\nlower = -3\nupper = 3\n"
          "[target at_s1]\nset = analytic.s=1\nfigure = analytic_q\nvalue = 0.25\n"
          "[target at_s0]\nset = analytic.s=0\nfigure = analytic_q\nvalue = 0.25\n"
          "[study]\nalgorithm = GN_DIRECT_L\nmaxeval = 40\nlocal_maxeval = 40\n", f);
    ck_assert_int_eq(fclose(f), 0);
    eeh_error err = {0};
    eeh_case *c = NULL;
    char *text = NULL;
    ck_assert_int_eq(eeh_case_create(&c, path, &err), EEH_OK);
    ck_assert_msg(eeh_case_study(c, "calibrate", NULL, 0, &text, &err) == EEH_OK, "%s", err.msg);
    json_t *r = parse(text);
    ck_assert_str_eq(json_string_value(json_object_get(r, "command")), "calibrate");
    double x = json_number_value(json_object_get(json_object_get(r, "parameters"), "analytic.x"));
    ck_assert_msg(fabs(x - 0.5) < 1e-6, "x = %.17g", x);
    json_decref(r);
    eeh_case_destroy(c);
    const char *kinds[] = {"scan", "pareto", "calibrate"};
    ck_assert_int_eq(eeh_case_create(&c, NULL, &err), EEH_OK);
    for (int k = 0; k < 3; k++) {
        text = NULL;
        ck_assert_int_eq(eeh_case_study(c, kinds[k], NULL, 0, &text, &err), EEH_E_INPUT);
        ck_assert_msg(strstr(err.msg, "needs a problem file") != NULL, "%s", err.msg);
        ck_assert_ptr_null(text);
    }
    eeh_case_destroy(c);
    remove_tree(dir);
}
END_TEST

START_TEST(open_failures)
{
    eeh_error err = {0};
    eeh_case *c = (eeh_case *)&err; /* must be reset to NULL */
    ck_assert_int_eq(eeh_case_create(&c, EEH_SOURCE_DIR "/no/such.ini", &err), EEH_E_IO);
    ck_assert_ptr_null(c);
    ck_assert_int_eq(eeh_case_create(&c, EEH_SOURCE_DIR "/tests/problems/bad_key.ini", &err), EEH_E_INPUT);
    ck_assert_ptr_null(c);
    ck_assert_ptr_nonnull(strstr(err.msg, "bad_key.ini:"));
}
END_TEST

START_TEST(registry_documents)
{
    json_t *keys = parse(eeh_keys_json()), *figs = parse(eeh_figures_json());
    size_t n;
    eeh_param_table(&n);
    ck_assert_uint_eq(json_array_size(keys), n);
    eeh_summary_table(&n);
    ck_assert_uint_eq(json_array_size(figs), n);
    json_decref(keys);
    json_decref(figs);
    ck_assert_ptr_nonnull(eeh_version());
    eeh_free(NULL);
}
END_TEST


/* Issue 20, item 11: a study run through the API keeps the case's
 * assignments in its report (problem.set), so `eeh check` re-runs the same
 * problem and passes (before: no problem.set, "changed since the report");
 * the list holds one assignment per parameter, the last (item 13: 1000
 * set() calls of one key left 1000 entries). And a study stopped before
 * its first evaluation, in a folder holding an earlier run's report,
 * fails EEH_E_INTERRUPTED instead of returning that stale report. */
START_TEST(study_report_keeps_the_sets)
{
    char out[4096];
    snprintf(out, sizeof out, "%s", tmp_path("sets"));
    remove_tree(out);
    eeh_error err = {0};
    eeh_case *c = NULL;
    ck_assert_int_eq(eeh_case_create(&c, RASTRIGIN, &err), EEH_OK);
    for (int i = 0; i < 1000; i++) ck_assert_int_eq(eeh_case_set_number(c, "vehicle.speed", 20 + i * 0.01, &err), EEH_OK);
    ck_assert_int_eq(eeh_case_set(c, "harvester.Cl", "50", &err), EEH_OK);
    ck_assert_int_eq(eeh_case_set(c, "vehicle.speed_kmh", "144", &err), EEH_OK); /* an alias: replaces vehicle.speed */
    double v;
    ck_assert_int_eq(eeh_case_get_number(c, "vehicle.speed", &v, &err), EEH_OK);
    ck_assert_double_eq_tol(v, 40, 1e-12);
    char *text = NULL;
    ck_assert_msg(eeh_case_study(c, "optimize", out, 0, &text, &err) == EEH_OK, "%s", err.msg);
    json_t *r = parse(text);
    json_t *set = json_object_get(json_object_get(r, "problem"), "set");
    ck_assert_msg(json_is_array(set) && json_array_size(set) == 2, "problem.set: %s",
                  set ? json_dumps(set, 0) : "absent");
    ck_assert_str_eq(json_string_value(json_array_get(set, 0)), "harvester.Cl=50");
    ck_assert_str_eq(json_string_value(json_array_get(set, 1)), "vehicle.speed_kmh=144");
    json_decref(r);
    char rep[4200];
    snprintf(rep, sizeof rep, "%s/report.json", out);
    int pass = 0;
    ck_assert_msg(eeh_study_check(rep, NULL, &pass, &err) == EEH_OK, "%s", err.msg);
    ck_assert(pass);

    /* stopped before anything was evaluated: not the report already there */
    eeh_case_interrupt(c);
    text = NULL;
    eeh_status st = eeh_case_study(c, "optimize", out, 0, &text, &err);
    ck_assert_msg(st == EEH_E_INTERRUPTED, "status %d: %s", st, st ? err.msg : "the earlier report returned");
    ck_assert_ptr_null(text);
    eeh_case_destroy(c);
}
END_TEST

/* Issue 20, item 13: a case used from two threads. While a study runs on
 * it (a slow scan of track runs), eeh_case_set from another thread is
 * refused "case is busy" and changes nothing, and eeh_case_destroy stops the
 * study and leaves the freeing to it (before: heap-use-after-free under
 * ASan in engine.c / api.c, corrupted heap in Release). Run under ASan by
 * CI's sanitizer job. */
typedef struct busy_run {
    eeh_case *c;
    eeh_status st;
    char *text;
    eeh_error err;
} busy_run;

static void *study_thread(void *arg)
{
    busy_run *b = arg;
    b->st = eeh_case_study(b->c, "scan", NULL, 0, &b->text, &b->err);
    return NULL;
}

START_TEST(close_and_set_during_a_study)
{
    char dir[4096], problem[4200];
    snprintf(dir, sizeof dir, "%s", tmp_path("busy"));
    remove_tree(dir);
    ck_assert_int_eq(eeh_mkdir_p(dir, NULL), EEH_OK);
    snprintf(problem, sizeof problem, "%s/slow.ini", dir);
    write_text(problem, "[eeh]\nmount = none\n[irregularity]\nkind = none\n[solver]\nduration = 0.2\n"
                        "[variable vehicle.speed]\nlower = 20\nupper = 80\n[objective]\nmaximize = force_max\n"
                        "[scan]\npoints = 400\n[study]\nthreads = 1\n");
    for (int closing = 0; closing < 2; closing++) {
        busy_run b = {0};
        eeh_error err = {0};
        ck_assert_int_eq(eeh_case_create(&b.c, problem, &err), EEH_OK);
        pthread_t th;
        ck_assert_int_eq(pthread_create(&th, NULL, study_thread, &b), 0);
        struct timespec ts = {0, 300000000};
        nanosleep(&ts, NULL); /* the study is running (400 runs take ~30 s) */
        eeh_status st = eeh_case_set(b.c, "vehicle.speed", "30", &err);
        ck_assert_int_eq(st, EEH_E_INPUT);
        ck_assert_msg(strstr(err.msg, "case is busy"), "%s", err.msg);
        double v = 0;
        ck_assert_int_eq(eeh_case_get_number(b.c, "vehicle.speed", &v, &err), EEH_E_INPUT);
        if (closing) eeh_case_destroy(b.c); /* stops the study; the study thread frees the case */
        else eeh_case_interrupt(b.c);
        pthread_join(th, NULL);
        ck_assert_msg(b.st == EEH_OK, "%s", b.err.msg);
        json_t *r = parse(b.text);
        ck_assert(json_is_true(json_object_get(r, "interrupted")));
        json_decref(r);
        if (!closing) { /* free again: usable, and the refused set changed nothing */
            ck_assert_int_eq(eeh_case_get_number(b.c, "vehicle.speed", &v, &err), EEH_OK);
            ck_assert_double_ne(v, 30);
            ck_assert_int_eq(eeh_case_set(b.c, "vehicle.speed", "30", &err), EEH_OK);
            eeh_case_destroy(b.c);
        }
    }
}
END_TEST

static Suite *suite(void)
{
    Suite *s = suite_create("api");
    TCase *tc = tcase_create("api");
    tcase_set_timeout(tc, 600);
    tcase_add_test(tc, set_get_and_simulate);
    tcase_add_test(tc, simulate_writes_trace_and_summary);
    tcase_add_test(tc, study_with_and_without_a_directory);
    tcase_add_test(tc, interrupt_from_another_thread);
    tcase_add_test(tc, calibrate_by_the_api);
    tcase_add_test(tc, results_as_values);
    tcase_add_test(tc, watch_a_study);
    tcase_add_test(tc, open_failures);
    tcase_add_test(tc, registry_documents);
    tcase_add_test(tc, study_report_keeps_the_sets);
    tcase_add_test(tc, close_and_set_during_a_study);
    suite_add_tcase(s, tc);
    return s;
}

int main(void) { return eeht_run_suite(suite()); }
