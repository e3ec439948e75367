/* test_report.c: summary JSON, trace CSV, Markdown tables. */
#include <check.h>
#include <math.h>
#include <string.h>

#include "eeh/report.h"
#include "report/json.h"
#include "io/io_testutil.h"
#include "testutil.h"
#include "util/util.h"

START_TEST(json_doubles_round_trip)
{
    eeh_params p;
    eeh_params_default(&p);
    eeh_summary s;
    eeh_summary_clear(&s);
    s.force_max = 0.1 + 0.2; /* 0.30000000000000004: needs 17 digits */
    s.paf = 1.0 / 3.0;
    s.energy = 6.02214076e-23;
    s.window_start = 0.072;
    s.window_end = 0.3888;
    p.speed = 0.1 + 0.7;
    eeh_report_info info = {"demo", "problems/demo.ini", NULL};
    json_t *doc = eeh_summary_json(&p, &s, &info);
    ck_assert_ptr_nonnull(doc);
    char *text = json_dumps(doc, EEH_JSON_FLAGS);
    json_decref(doc);
    json_error_t je;
    json_t *back = json_loads(text, 0, &je);
    ck_assert_msg(back != NULL, "%s", je.text);
    free(text);
    json_t *sum = json_object_get(back, "summary");
    /* exact equality: the doubles must survive bit for bit */
    ck_assert(json_real_value(json_object_get(sum, "force_max")) == 0.1 + 0.2);
    ck_assert(json_real_value(json_object_get(sum, "paf")) == 1.0 / 3.0);
    ck_assert(json_real_value(json_object_get(sum, "energy")) == 6.02214076e-23);
    ck_assert(json_is_null(json_object_get(sum, "power_mean"))); /* NAN -> null */
    /* every summary figure, with its unit */
    size_t n;
    const eeh_summary_info *t = eeh_summary_table(&n);
    json_t *units = json_object_get(back, "units");
    ck_assert_uint_eq(json_object_size(sum), n);
    for (size_t i = 0; i < n; i++) {
        ck_assert_msg(json_object_get(sum, t[i].name), "%s missing", t[i].name);
        ck_assert_str_eq(json_string_value(json_object_get(units, t[i].name)), t[i].unit);
    }
    /* every registry key; numbers as numbers, enums as names */
    size_t np;
    eeh_param_table(&np);
    json_t *params = json_object_get(back, "params");
    ck_assert_uint_eq(json_object_size(params), np);
    ck_assert(json_real_value(json_object_get(params, "vehicle.speed")) == 0.1 + 0.7);
    ck_assert_str_eq(json_string_value(json_object_get(params, "solver.integrator")), "newmark");
    ck_assert(json_is_integer(json_object_get(params, "track.layers")));
    ck_assert_str_eq(json_string_value(json_object_get(back, "integrator")), "newmark");
    ck_assert_str_eq(json_string_value(json_object_get(back, "problem")), "demo");
    ck_assert_str_eq(json_string_value(json_object_get(back, "version")), eeh_version());
    json_t *w = json_object_get(back, "window");
    ck_assert_uint_eq(json_array_size(w), 2);
    ck_assert(json_real_value(json_array_get(w, 0)) == 0.072);
    json_decref(back);
}
END_TEST

START_TEST(csv_header_has_units)
{
    double data[] = {0.0, 1.5, 1e-4, 2.25};
    eeh_trace tr = {.n_samples = 2, .n_channels = 2, .names = {"t", "F_w1"}, .units = {"s", "N"}, .data = data};
    const char *path = tmp_path("trace.csv");
    FILE *fp = fopen(path, "w");
    eeh_error err = {0};
    ck_assert_int_eq(eeh_trace_write_csv(fp, &tr, &err), EEH_OK);
    fclose(fp);
    char *s = read_text(path);
    ck_assert_str_eq(s, "t [s],F_w1 [N]\n0,1.5\n0.0001,2.25\n");
    free(s);
}
END_TEST

START_TEST(markdown_table)
{
    const char *path = tmp_path("t.md");
    FILE *fp = fopen(path, "w");
    const char *head[] = {"name", "value"};
    const char *cells[] = {"paf", "12.5", "a|b", NULL};
    eeh_error err = {0};
    ck_assert_int_eq(eeh_md_table(fp, 2, head, 2, cells, &err), EEH_OK);
    fclose(fp);
    char *s = read_text(path);
    ck_assert_str_eq(s, "| name | value |\n|---|---|\n| paf | 12.5 |\n| a\\|b |  |\n");
    free(s);
}
END_TEST

int main(void)
{
    Suite *s = suite_create("report");
    TCase *tc = tcase_create("core");
    tcase_add_test(tc, json_doubles_round_trip);
    tcase_add_test(tc, csv_header_has_units);
    tcase_add_test(tc, markdown_table);
    suite_add_tcase(s, tc);
    return eeht_run_suite(s);
}
