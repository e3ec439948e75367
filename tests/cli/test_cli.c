/* test_cli.c: the `eeh` binary: keys, help, error discipline (one line,
 * exit 2 for bad input, nothing written on failure) and a real simulate. */
#include <check.h>
#include <fcntl.h>
#include <jansson.h>
#include <stdarg.h>
#include <string.h>
#include <sys/wait.h>
#include <unistd.h>

#include "eeh/params.h"
#include "cli/cli_testutil.h"
#include "testutil.h"

#define PROBLEMS EEH_SOURCE_DIR "/tests/problems/"

START_TEST(keys_lists_every_registry_key)
{
    const char *cwd = tmp_path("keys");
    run_result r = run_eeh(cwd, NULL, "keys", "--json", NULL);
    ck_assert_int_eq(r.code, 0);
    json_error_t je;
    json_t *arr = json_loads(r.out, 0, &je);
    ck_assert_msg(arr && json_is_array(arr), "%s", je.text);
    size_t n;
    const eeh_param_info *t = eeh_param_table(&n);
    size_t na;
    const eeh_param_alias *al = eeh_param_aliases(&na);
    ck_assert_uint_eq(json_array_size(arr), n); /* one entry per key; aliases inside their key's entry */
    for (size_t a = 0; a < na; a++) {
        const eeh_param_info *in = eeh_param_find(al[a].target);
        json_t *o = json_array_get(arr, (size_t)(in - t));
        json_t *aa = json_array_get(json_object_get(o, "aliases"), 0);
        ck_assert_msg(aa, "%s: no aliases", al[a].target);
        ck_assert_str_eq(json_string_value(json_object_get(aa, "key")), al[a].key);
        ck_assert_str_eq(json_string_value(json_object_get(aa, "unit")), al[a].unit);
    }
    for (size_t i = 0; i < n; i++) {
        json_t *o = json_array_get(arr, i);
        ck_assert_str_eq(json_string_value(json_object_get(o, "key")), t[i].key);
        ck_assert_str_eq(json_string_value(json_object_get(o, "unit")), t[i].unit);
        ck_assert_ptr_nonnull(json_object_get(o, "default"));
        ck_assert_ptr_nonnull(json_object_get(o, "allowed"));
        ck_assert_str_eq(json_string_value(json_object_get(o, "doc")), t[i].doc);
    }
    json_decref(arr);
    run_free(&r);

    /* the readable table: every key under its [section] */
    r = run_eeh(cwd, NULL, "keys", NULL);
    ck_assert_int_eq(r.code, 0);
    for (size_t i = 0; i < n; i++) {
        const char *dot = strchr(t[i].key, '.');
        char sec[80], line[160];
        snprintf(sec, sizeof sec, "\n[%.*s]\n", (int)(dot - t[i].key), t[i].key);
        snprintf(line, sizeof line, "\n  %s ", dot + 1);
        const char *at = strstr(r.out, sec);
        ck_assert_msg(at && strstr(at, line), "%s not listed", t[i].key);
    }
    /* the alias under its section, and what the abbreviated sources mean */
    ck_assert(strstr(r.out, "\n  speed_kmh ") && strstr(r.out, "alias of speed"));
    const char *abbrev[] = {"\n  TP ", "\n  MN ", "\n  Table 2 "};
    for (int k = 0; k < 3; k++) ck_assert_msg(strstr(r.out, abbrev[k]), "'%s' not explained", abbrev[k] + 3);
    run_free(&r);
}
END_TEST

START_TEST(help_and_version)
{
    const char *cwd = tmp_path("help");
    run_result r = run_eeh(cwd, NULL, "--version", NULL);
    ck_assert_int_eq(r.code, 0);
    ck_assert(strncmp(r.out, "eeh ", 4) == 0);
    run_free(&r);
    r = run_eeh(cwd, NULL, "--help", NULL);
    ck_assert_int_eq(r.code, 0);
    ck_assert(strstr(r.out, "simulate") && strstr(r.out, "keys"));
    run_free(&r);
    r = run_eeh(cwd, NULL, "help", "simulate", NULL);
    ck_assert_int_eq(r.code, 0);
    ck_assert(strstr(r.out, "--set") && strstr(r.out, "--out"));
    run_free(&r);
    r = run_eeh(cwd, NULL, "simulate", "--help", NULL);
    ck_assert_int_eq(r.code, 0);
    ck_assert(strstr(r.out, "usage: eeh simulate"));
    run_free(&r);
    r = run_eeh(cwd, NULL, "frobnicate", NULL);
    ck_assert_int_eq(r.code, 2);
    one_line_error(&r, "frobnicate");
    run_free(&r);
    r = run_eeh(cwd, NULL, "simulate", "--bogus", NULL);
    ck_assert_int_eq(r.code, 2);
    one_line_error(&r, "--bogus");
    run_free(&r);
}
END_TEST

START_TEST(bad_input_exit_2_nothing_written)
{
    const char *cwd = tmp_path("bad");
    remove_tree(cwd);
    run_result r = run_eeh(cwd, NULL, "simulate", "--set", "vehicle.sped=80", NULL);
    ck_assert_int_eq(r.code, 2);
    one_line_error(&r, "--set vehicle.sped=80: ");
    ck_assert(strstr(r.err, "'vehicle.sped'"));
    run_free(&r);
    r = run_eeh(cwd, NULL, "simulate", "--set=vehicle.speed=-3", "--out", "out", NULL);
    ck_assert_int_eq(r.code, 2);
    one_line_error(&r, "vehicle.speed");
    run_free(&r);
    r = run_eeh(cwd, NULL, "simulate", PROBLEMS "bad_key.ini", NULL);
    ck_assert_int_eq(r.code, 2);
    one_line_error(&r, "bad_key.ini:4: ");
    run_free(&r);
    r = run_eeh(cwd, NULL, "simulate", "--set", NULL);
    ck_assert_int_eq(r.code, 2);
    one_line_error(&r, "--set");
    run_free(&r);
    r = run_eeh(cwd, NULL, "modes", "--set", "lever.EI=-1", NULL);
    ck_assert_int_eq(r.code, 2);
    one_line_error(&r, "lever.EI");
    run_free(&r);
    /* a study file with lower > upper: exit 2, file:line, nothing written */
    r = run_eeh(cwd, NULL, "optimize", PROBLEMS "bad_bounds.ini", NULL);
    ck_assert_int_eq(r.code, 2);
    one_line_error(&r, "bad_bounds.ini:3: ");
    ck_assert(strstr(r.err, "lower < upper"));
    run_free(&r);
    ck_assert_int_eq(dir_entries(cwd), 0); /* no results/, no out/ */
}
END_TEST

START_TEST(simulate_writes_trace_and_summary)
{
    const char *cwd = tmp_path("sim");
    remove_tree(cwd);
    run_result r = run_eeh(cwd, NULL, "simulate", PROBLEMS "tiny.ini", "--json", "-", NULL);
    ck_assert_msg(r.code == 0, "exit %d: %s", r.code, r.err);
    json_error_t je;
    json_t *doc = json_loads(r.out, 0, &je);
    ck_assert_msg(doc, "stdout is not JSON: %s", je.text);
    ck_assert_str_eq(json_string_value(json_object_get(doc, "problem")), "tiny");
    json_t *fmax = json_object_get(json_object_get(doc, "summary"), "force_max");
    ck_assert_msg(json_is_real(fmax) && json_real_value(fmax) > 0, "force_max missing");
    json_decref(doc);
    run_free(&r);
    /* default output directory: the working folder out/<problem name>/simulate, never results/ */
    char p[4200];
    snprintf(p, sizeof p, "%s/out/tiny/simulate/summary.json", cwd);
    doc = json_load_file(p, 0, &je);
    ck_assert_msg(doc, "%s: %s", p, je.text);
    json_decref(doc);
    snprintf(p, sizeof p, "%s/out/tiny/simulate/trace.csv", cwd);
    char *csv = read_text(p);
    ck_assert_ptr_nonnull(csv);
    ck_assert_msg(strncmp(csv, "t [s],", 6) == 0, "header: %.80s", csv);
    free(csv);
    snprintf(p, sizeof p, "%s/out/tiny/simulate", cwd);
    ck_assert_int_eq(dir_entries(p), 2);

    /* the table form, with --set and --out */
    r = run_eeh(cwd, NULL, "simulate", PROBLEMS "tiny.ini", "--set", "vehicle.speed=50", "--out", "o2", NULL);
    ck_assert_msg(r.code == 0, "exit %d: %s", r.code, r.err);
    ck_assert(strstr(r.out, "force_max"));
    run_free(&r);
    snprintf(p, sizeof p, "%s/o2/summary.json", cwd);
    doc = json_load_file(p, 0, &je);
    ck_assert_msg(doc, "%s", je.text);
    ck_assert(json_real_value(json_object_get(json_object_get(doc, "params"), "vehicle.speed")) == 50.0);
    json_decref(doc);
}
END_TEST

START_TEST(scan_says_what_it_does)
{
    /* A problem without [scan]: `eeh scan` announces the default design
     * (21 x 21 = 441 designs) and an estimate before running; --progress
     * gives log lines on a non-terminal (stderr is a file here) ending with
     * "done: 441 of 441 designs"; --quiet prints nothing at all. */
    const char *cwd = tmp_path("scanmsg");
    remove_tree(cwd);
    eeh_mkdir_p(cwd, NULL);
    char p[4200];
    snprintf(p, sizeof p, "%s/noscan.ini", cwd);
    FILE *f = fopen(p, "w");
    ck_assert_ptr_nonnull(f);
    fputs("[run]\nkind = analytic\n[variable analytic.x]\nlower = -1\nupper = 1\n"
          "[variable analytic.y]\nlower = -1\nupper = 1\n[objective]\nminimize = analytic_f\n",
          f);
    fclose(f);
    run_result r = run_eeh(cwd, NULL, "scan", "noscan.ini", "--progress", NULL);
    ck_assert_msg(r.code == 0, "exit %d: %s", r.code, r.err);
    ck_assert_msg(strstr(r.err, "noscan.ini has no [scan] section") && strstr(r.err, "= 441 designs") &&
                      strstr(r.err, "the first design took"),
                  "stderr: %s", r.err);
    ck_assert_msg(strstr(r.err, "scan: done: 441 of 441 designs"), "stderr: %s", r.err);
    ck_assert_msg(!strchr(r.err, '\r'), "a redrawn line on a non-terminal: %s", r.err);
    ck_assert_msg(strstr(r.out, "441 of 441 designs evaluated"), "stdout: %s", r.out);
    run_free(&r);
    r = run_eeh(cwd, NULL, "scan", "noscan.ini", "--quiet", "--progress", "--out", "q", NULL);
    ck_assert_msg(r.code == 0 && !r.out[0] && !r.err[0], "--quiet: exit %d, stdout '%s', stderr '%s'", r.code, r.out,
                  r.err);
    run_free(&r);
    r = run_eeh(cwd, NULL, "optimize", "noscan.ini", "--quiet", "--out", "o", NULL);
    ck_assert_msg(r.code == 0 && !r.out[0] && !r.err[0], "optimize --quiet: exit %d, stdout '%s', stderr '%s'", r.code,
                  r.out, r.err);
    run_free(&r);
    r = run_eeh(cwd, NULL, "simulate", "--quiet", "--out", "s", NULL);
    ck_assert_msg(r.code == 0 && !r.out[0] && !r.err[0], "simulate --quiet: stdout '%s', stderr '%s'", r.out, r.err);
    run_free(&r);
}
END_TEST

START_TEST(runtime_failure_leaves_nothing)
{
    /* --plot without gnuplot on PATH: the one behaviour of every command
     * that plots (issue 20, item 20; it failed here with exit 1 while the
     * studies skipped their plots silently): the plots are left out, every
     * other file is written, one warning line, exit 0. A failure after the
     * run (a write error) leaves nothing: corpus rows out_json_dev_full,
     * out_summary_is_directory. */
    const char *cwd = tmp_path("nogp");
    remove_tree(cwd);
    run_result r = run_eeh(cwd, "/nonexistent", "simulate", PROBLEMS "tiny.ini", "--plot", "--quiet", "--out", "a/b",
                           NULL);
    ck_assert_int_eq(r.code, 0);
    one_line_error(&r, "warning: gnuplot not found in PATH: the plots are left out");
    run_free(&r);
    char p[4200];
    snprintf(p, sizeof p, "%s/a/b", cwd);
    ck_assert_int_eq(dir_entries(p), 2); /* trace.csv, summary.json */
}
END_TEST

/* Issue 7 item 11: a full disk gave "cannot write CSV" without the path or
 * the reason. With the file size limited (ulimit -f 10: 10 KiB; SIGXFSZ
 * ignored, so write() fails with EFBIG) the message names the file and
 * strerror, and nothing is left; the same for --json - on a full stdout. */
START_TEST(write_errors_name_path_and_reason)
{
    char cwd[4096];
    snprintf(cwd, sizeof cwd, "%s", tmp_path("fsize"));
    remove_tree(cwd);
    eeh_mkdir_p(cwd, NULL);
    char cmd[9000];
    snprintf(cmd, sizeof cmd,
             "cd '%s' && (trap '' XFSZ; ulimit -f 10; exec '%s' simulate --set vehicle.speed=0 --set "
             "solver.duration=0.05 --out D -q) 2>../fsize.err",
             cwd, EEH_BIN);
    int rc = system(cmd);
    ck_assert_int_eq(WEXITSTATUS(rc), 1);
    char errp[4200];
    snprintf(errp, sizeof errp, "%s/../fsize.err", cwd);
    char *e = read_text(errp);
    ck_assert_ptr_nonnull(e);
    ck_assert_msg(strcmp(e, "eeh: 'D/trace.csv': cannot write CSV: File too large\n") == 0, "%s", e);
    free(e);
    ck_assert_int_eq(dir_entries(cwd), 0);
    snprintf(cmd, sizeof cmd,
             "cd '%s' && '%s' simulate --set vehicle.speed=0 --set solver.duration=0.05 --out D --json - "
             ">/dev/full 2>../fsize.err",
             cwd, EEH_BIN);
    rc = system(cmd);
    ck_assert_int_eq(WEXITSTATUS(rc), 1);
    e = read_text(errp);
    ck_assert_msg(strcmp(e, "eeh: cannot write the JSON to stdout: No space left on device\n") == 0, "%s", e);
    free(e);
    ck_assert_int_eq(dir_entries(cwd), 0);
    remove_tree(cwd);
}
END_TEST

/* The uniform study options: -j changes the threads, never the result;
 * --set reaches the study's base parameters (after the file); --out=DIR. */
START_TEST(study_jobs_and_set)
{
    char cwd[4096]; /* tmp_path's buffer is reused below */
    snprintf(cwd, sizeof cwd, "%s", tmp_path("studyopts"));
    remove_tree(cwd);
    eeh_mkdir_p(cwd, NULL);
    char prob[4200];
    snprintf(prob, sizeof prob, "%s/../studyopts.ini", cwd);
    write_text(prob, "[run]\nkind = analytic\n"
                     "[variable analytic.x]\nlower = -3\nupper = 3\n"
                     "[objective]\nminimize = analytic_f\n"
                     "[study]\nalgorithm = GN_CRS2_LM\nlocal = LN_BOBYQA\nmaxeval = 120\nstarts = 4\nthreads = 2\n"
                     "seed = 5\nslice_points = 0\nxtol_rel = 1e-10\n");
    run_result a = run_eeh(cwd, NULL, "optimize", prob, "--out=one", "-j", "1", NULL);
    ck_assert_msg(a.code == 0, "%s", a.err);
    run_result b = run_eeh(cwd, NULL, "optimize", prob, "--out", "three", "--jobs=3", NULL);
    ck_assert_msg(b.code == 0, "%s", b.err);
    /* the optimum line (%.8g of x and f) is the same */
    char *la = strstr(a.out, "optimum:"), *lb = strstr(b.out, "optimum:");
    ck_assert_ptr_nonnull(la);
    ck_assert_ptr_nonnull(lb);
    ck_assert_int_eq(strcspn(la, "\n"), strcspn(lb, "\n"));
    ck_assert_msg(strncmp(la, lb, strcspn(la, "\n")) == 0, "-j1: %s\n-j3: %s", la, lb);
    ck_assert_int_eq(dir_entries(tmp_path("studyopts/one")) > 0, 1);
    ck_assert_int_eq(dir_entries(tmp_path("studyopts/three")) > 0, 1);
    /* threads recorded as used */
    char *rep = read_text(tmp_path("studyopts/three/report.json"));
    ck_assert_ptr_nonnull(rep);
    ck_assert_msg(strstr(rep, "\"threads\": 3"), "%s", rep);
    free(rep);
    /* analytic.y is 2 by default (f >= 2.7^2 = 7.29 at best); --set
     * analytic.y=-0.7 moves the minimum to f = 0 at x = 0.3 (closed form,
     * src/sim/evaluate.c) */
    ck_assert_ptr_null(strstr(a.out, "analytic_f = 0 "));
    run_result c = run_eeh(cwd, NULL, "optimize", prob, "--out=set", "--set", "analytic.y=-0.7", NULL);
    ck_assert_msg(c.code == 0, "%s", c.err);
    char *lc = strstr(c.out, "optimum: analytic.x = ");
    ck_assert_ptr_nonnull(lc);
    double x = strtod(lc + strlen("optimum: analytic.x = "), NULL);
    ck_assert_double_eq_tol(x, 0.3, 1e-6);
    char *fc = strstr(lc, "analytic_f = ");
    ck_assert_ptr_nonnull(fc);
    ck_assert_double_le(strtod(fc + strlen("analytic_f = "), NULL), 1e-10);
    /* the --set is part of the problem: a journal made without it is not resumed */
    run_result d = run_eeh(cwd, NULL, "optimize", prob, "--out=one", "--resume", "--set", "analytic.y=-0.7", NULL);
    ck_assert_int_ne(d.code, 0);
    one_line_error(&d, "journal of another problem");
    run_free(&a);
    run_free(&b);
    run_free(&c);
    run_free(&d);
    remove_tree(cwd);
}
END_TEST

/* Issue 22 item 4: every command's help has a "usage: eeh NAME" line and
 * no line wider than 80 columns (the study texts ran to 103 and had no
 * "usage:" before). Columns counted as UTF-8 characters. */
START_TEST(help_texts_usage_and_80_columns)
{
    static const char *const cmds[] = {"simulate", "keys", "figures", "problems", "modes", "irregularity",
                                       "optimize", "scan", "pareto", "calibrate", "check"};
    const char *cwd = tmp_path("helpwidth");
    for (size_t k = 0; k < sizeof cmds / sizeof *cmds; k++) {
        run_result r = run_eeh(cwd, NULL, "help", cmds[k], NULL);
        ck_assert_int_eq(r.code, 0);
        char want[64];
        snprintf(want, sizeof want, "\nusage: eeh %s ", cmds[k]);
        ck_assert_msg(strstr(r.out, want), "eeh help %s: no '%s' line", cmds[k], want + 1);
        for (const char *l = r.out; *l;) {
            size_t n = strcspn(l, "\n");
            int cols = 0;
            for (size_t i = 0; i < n; i++) cols += ((unsigned char)l[i] & 0xc0) != 0x80;
            ck_assert_msg(cols <= 80, "eeh help %s: %d columns: %.*s", cmds[k], cols, (int)n, l);
            l += n + (l[n] == '\n');
        }
        run_free(&r);
    }
}
END_TEST

/* Issue 22 item 4: the one getopt_long parser: unique prefixes, bundled
 * short options, "--" ending the options for every command, --help by
 * prefix. Each case here was refused ("unknown option") before. */
START_TEST(gnu_option_habits)
{
    char cwd[4096];
    snprintf(cwd, sizeof cwd, "%s", tmp_path("gnuopts"));
    remove_tree(cwd);
    eeh_mkdir_p(cwd, NULL);
    /* prefixes with a value, separate and "=": --js (--json), --se (--set) */
    run_result r = run_eeh(cwd, NULL, "simulate", PROBLEMS "tiny.ini", "--js", "-", "--se=vehicle.speed=50", NULL);
    ck_assert_msg(r.code == 0, "exit %d: %s", r.code, r.err);
    json_t *doc = json_loads(r.out, 0, NULL);
    ck_assert_ptr_nonnull(doc);
    ck_assert(json_real_value(json_object_get(json_object_get(doc, "params"), "vehicle.speed")) == 50.0);
    json_decref(doc);
    run_free(&r);
    /* "--" ends the options of every command, also those without operands */
    r = run_eeh(cwd, NULL, "keys", "--", NULL);
    ck_assert_msg(r.code == 0 && strstr(r.out, "vehicle"), "keys --: exit %d: %s", r.code, r.err);
    run_free(&r);
    r = run_eeh(cwd, NULL, "figures", "--js", "--", NULL);
    ck_assert_msg(r.code == 0 && r.out[0] == '[', "figures --js --: exit %d: %s", r.code, r.err);
    run_free(&r);
    /* after "--" an argument starting with '-' is the PROBLEM */
    r = run_eeh(cwd, NULL, "modes", "--", "-nosuch.ini", NULL);
    ck_assert_int_ne(r.code, 0);
    one_line_error(&r, "-nosuch.ini");
    ck_assert_ptr_null(strstr(r.err, "option"));
    run_free(&r);
    /* --help by prefix */
    r = run_eeh(cwd, NULL, "scan", "--hel", NULL);
    ck_assert_int_eq(r.code, 0);
    ck_assert(strstr(r.out, "usage: eeh scan"));
    run_free(&r);
    /* bundled short options: -qj2 = --quiet --jobs 2 (nothing on stdout,
     * threads 2 recorded) on the analytic problem of study_jobs_and_set */
    char prob[4200];
    snprintf(prob, sizeof prob, "%s/../gnuopts.ini", cwd);
    write_text(prob, "[run]\nkind = analytic\n[variable analytic.x]\nlower = -3\nupper = 3\n"
                     "[objective]\nminimize = analytic_f\n[study]\nalgorithm = GN_CRS2_LM\nlocal = LN_BOBYQA\n"
                     "maxeval = 40\nstarts = 1\nthreads = 1\nseed = 5\nslice_points = 0\n");
    r = run_eeh(cwd, NULL, "optimize", "-qj2", "--ou=b", "--", prob, NULL);
    ck_assert_msg(r.code == 0, "exit %d: %s", r.code, r.err);
    ck_assert_str_eq(r.out, "");
    run_free(&r);
    char *rep = read_text(tmp_path("gnuopts/b/report.json"));
    ck_assert_ptr_nonnull(rep);
    ck_assert_msg(strstr(rep, "\"threads\": 2"), "%s", rep);
    free(rep);
    remove_tree(cwd);
}
END_TEST

int main(void)
{
    Suite *s = suite_create("cli");
    TCase *tc = tcase_create("core");
    tcase_set_timeout(tc, 300);
    tcase_add_test(tc, keys_lists_every_registry_key);
    tcase_add_test(tc, help_and_version);
    tcase_add_test(tc, bad_input_exit_2_nothing_written);
    tcase_add_test(tc, simulate_writes_trace_and_summary);
    tcase_add_test(tc, runtime_failure_leaves_nothing);
    tcase_add_test(tc, study_jobs_and_set);
    tcase_add_test(tc, write_errors_name_path_and_reason);
    tcase_add_test(tc, scan_says_what_it_does);
    tcase_add_test(tc, help_texts_usage_and_80_columns);
    tcase_add_test(tc, gnu_option_habits);
    suite_add_tcase(s, tc);
    return eeht_run_suite(s);
}
