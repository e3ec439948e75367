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
    /* --plot without gnuplot on PATH fails after the run: exit 1, one line,
     * and none of trace.csv, summary.json or the directory remain. */
    const char *cwd = tmp_path("nogp");
    remove_tree(cwd);
    run_result r = run_eeh(cwd, "/nonexistent", "simulate", PROBLEMS "tiny.ini", "--plot", "--out", "a/b", NULL);
    ck_assert_int_eq(r.code, 1);
    one_line_error(&r, "gnuplot not found");
    run_free(&r);
    ck_assert_int_eq(dir_entries(cwd), 0);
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
    tcase_add_test(tc, scan_says_what_it_does);
    suite_add_tcase(s, tc);
    return eeht_run_suite(s);
}
