/* test_figures_cli.c: `eeh figures` lists every summary figure of the
 * table (observe/summary.c) with its unit, in text and JSON. */
#include <jansson.h>

#include "cli/cli_testutil.h"
#include "eeh/sim.h"
#include "testutil.h"

START_TEST(every_figure_listed)
{
    size_t n;
    const eeh_summary_info *t = eeh_summary_table(&n);
    run_result r = run_eeh(tmp_path("figures_text"), NULL, "figures", (const char *)NULL);
    ck_assert_int_eq(r.code, 0);
    for (size_t i = 0; i < n; i++) {
        char line[256];
        snprintf(line, sizeof line, "\n%s ", t[i].name);
        const char *at = strstr(r.out, line);
        ck_assert_msg(at != NULL, "figure %s missing", t[i].name);
        const char *eol = strchr(at + 1, '\n');
        char unit[32];
        snprintf(unit, sizeof unit, " %s ", t[i].unit);
        const char *u = strstr(at, unit);
        ck_assert_msg(u && (!eol || u < eol), "figure %s: unit %s missing", t[i].name, t[i].unit);
    }
    run_free(&r);
    r = run_eeh(tmp_path("figures_json"), NULL, "figures", "--json", (const char *)NULL);
    ck_assert_int_eq(r.code, 0);
    json_error_t je;
    json_t *j = json_loads(r.out, 0, &je);
    ck_assert_msg(j && json_array_size(j) == n, "%s", je.text);
    for (size_t i = 0; i < n; i++) {
        json_t *o = json_array_get(j, i);
        ck_assert_str_eq(json_string_value(json_object_get(o, "name")), t[i].name);
        ck_assert_str_eq(json_string_value(json_object_get(o, "unit")), t[i].unit);
        ck_assert_str_eq(json_string_value(json_object_get(o, "doc")), t[i].doc);
    }
    json_decref(j);
    run_free(&r);
    r = run_eeh(tmp_path("figures_bad"), NULL, "figures", "--bogus", (const char *)NULL);
    ck_assert_int_eq(r.code, 2);
    one_line_error(&r, "unknown option '--bogus'");
    run_free(&r);
}
END_TEST

/* The widest line of text, in columns (UTF-8: continuation bytes take none). */
static size_t max_columns(const char *t)
{
    size_t m = 0, c = 0;
    for (const unsigned char *p = (const unsigned char *)t; *p; p++) {
        if (*p == '\n') c = 0;
        else if ((*p & 0xc0) != 0x80) c++;
        if (c > m) m = c;
    }
    return m;
}

/* Issue 22: the tables fit 80 columns when stdout is not a terminal (they
 * ran to 546); nothing is lost by the wrapping (every key, every figure
 * still listed, checked by every_figure_listed and test_cli). */
START_TEST(tables_fit_80_columns)
{
    const char *const cmds[] = {"keys", "figures", "problems"};
    for (int k = 0; k < 3; k++) {
        run_result r = run_eeh(EEH_SOURCE_DIR, NULL, cmds[k], (const char *)NULL);
        ck_assert_int_eq(r.code, 0);
        ck_assert_msg(max_columns(r.out) <= 80, "eeh %s: a line of %zu columns", cmds[k], max_columns(r.out));
        run_free(&r);
    }
}
END_TEST

/* GNU's "--" ends the options (issue 22: `eeh simulate --` was refused):
 * what follows is the PROBLEM, even a file whose name starts with '-'. */
START_TEST(double_dash_ends_the_options)
{
    const char *dir = tmp_path("dashdash");
    char cmd[16600];
    snprintf(cmd, sizeof cmd, "rm -rf '%s' && mkdir -p '%s' && cp '%s/tests/problems/tiny.ini' '%s/-tiny.ini'", dir, dir,
             EEH_SOURCE_DIR, dir);
    ck_assert_int_eq(system(cmd), 0);
    run_result r = run_eeh(dir, NULL, "simulate", "--quiet", "--out", "o1", "--", "-tiny.ini", (const char *)NULL);
    ck_assert_msg(r.code == 0, "%s", r.err);
    run_free(&r);
    r = run_eeh(dir, NULL, "modes", "--", "-tiny.ini", (const char *)NULL);
    ck_assert_msg(r.code == 0, "%s", r.err);
    run_free(&r);
    r = run_eeh(dir, NULL, "simulate", "-tiny.ini", (const char *)NULL); /* without "--": an option */
    ck_assert_int_eq(r.code, 2);
    run_free(&r);
    /* a second PROBLEM after "--" is still refused */
    r = run_eeh(dir, NULL, "simulate", "--", "-tiny.ini", "--plot", (const char *)NULL);
    ck_assert_int_eq(r.code, 2);
    one_line_error(&r, "more than one problem file ('-tiny.ini' and '--plot')");
    run_free(&r);
}
END_TEST

/* `eeh help help` is a question, not an error (issue 22): exit 0, the usage
 * of help on stdout, nothing on stderr; `eeh problems` lists the tree's
 * problems/ run from the source tree (one line each: name, description). */
START_TEST(help_help_and_problems)
{
    run_result r = run_eeh(tmp_path("help_help"), NULL, "help", "help", (const char *)NULL);
    ck_assert_int_eq(r.code, 0);
    ck_assert_ptr_nonnull(strstr(r.out, "usage: eeh help [COMMAND]"));
    ck_assert_str_eq(r.err, "");
    run_free(&r);
    r = run_eeh(EEH_SOURCE_DIR, NULL, "problems", (const char *)NULL);
    ck_assert_int_eq(r.code, 0);
    ck_assert_ptr_nonnull(strstr(r.out, "\nfig10b_ei_peak            the paper's resonance-peak search"));
    for (const char *p = r.out; *p;) { /* 80 columns when stdout is not a terminal */
        size_t l = strcspn(p, "\n");
        ck_assert_msg(l <= 80, "a line of %zu columns: %.*s", l, (int)l, p);
        p += l + (p[l] == '\n');
    }
    run_free(&r);
}
END_TEST

int main(void)
{
    Suite *s = suite_create("figures_cli");
    TCase *tc = tcase_create("core");
    tcase_add_test(tc, every_figure_listed);
    tcase_add_test(tc, help_help_and_problems);
    tcase_add_test(tc, tables_fit_80_columns);
    tcase_add_test(tc, double_dash_ends_the_options);
    suite_add_tcase(s, tc);
    return eeht_run_suite(s);
}
