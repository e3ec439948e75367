/* test_modes_cli.c: `eeh modes`, `eeh irregularity` and the paper-figure
 * plots of `eeh simulate --plot` through the binary: outputs present, JSON
 * layout, and nothing written on bad input. (The numbers are checked in
 * tests/model/test_modes.c and tests/model/test_irregularity.c.) */
#include <check.h>
#include <jansson.h>
#include <string.h>

#include "cli/cli_testutil.h"
#include "testutil.h"

#define PROBLEMS EEH_SOURCE_DIR "/tests/problems/"

static const char *in_dir(const char *dir, const char *name)
{
    static char buf[8400];
    snprintf(buf, sizeof buf, "%s/%s", dir, name);
    return buf;
}

START_TEST(modes_json_has_four_groups)
{
    const char *cwd = tmp_path("modes");
    remove_tree(cwd);
    run_result r = run_eeh(cwd, NULL, "modes", "--json", "-", NULL);
    ck_assert_msg(r.code == 0, "exit %d: %s", r.code, r.err);
    json_error_t je;
    json_t *doc = json_loads(r.out, 0, &je);
    ck_assert_msg(doc, "stdout is not JSON: %s", je.text);
    json_t *groups = json_object_get(doc, "groups");
    const char *names[4] = {"vehicle", "track", "excitation", "lever"};
    const size_t at_least[4] = {10, 3, 4, 3}; /* default: car, slab track, lever */
    for (int g = 0; g < 4; g++) {
        json_t *a = json_object_get(groups, names[g]);
        ck_assert_msg(json_is_array(a) && json_array_size(a) >= at_least[g], "group %s", names[g]);
        json_t *e = json_array_get(a, 0);
        ck_assert(json_is_string(json_object_get(e, "label")));
        ck_assert(json_is_real(json_object_get(e, "f")) && json_real_value(json_object_get(e, "f")) > 0);
    }
    ck_assert(json_real_value(json_object_get(doc, "point_stiffness")) > 0);
    json_decref(doc);
    run_free(&r);

    /* table form; without a lever the lever group is there but empty */
    r = run_eeh(cwd, NULL, "modes", "--set", "eeh.mount=none", "--json", "m.json", NULL);
    ck_assert_msg(r.code == 0, "exit %d: %s", r.code, r.err);
    ck_assert(strstr(r.out, "body bounce") && strstr(r.out, "pinned-pinned") && strstr(r.out, "axle passing"));
    run_free(&r);
    doc = json_load_file(in_dir(cwd, "m.json"), 0, &je);
    ck_assert_msg(doc, "%s", je.text);
    json_t *lever = json_object_get(json_object_get(doc, "groups"), "lever");
    ck_assert(json_is_array(lever) && json_array_size(lever) == 0);
    json_decref(doc);

    /* bad input: one line, exit 2, no file */
    remove_tree(cwd);
    r = run_eeh(cwd, NULL, "modes", "--set", "track.layers=7", "--json", "m.json", NULL);
    ck_assert_int_eq(r.code, 2);
    one_line_error(&r, "track.layers");
    run_free(&r);
    ck_assert_int_eq(dir_entries(cwd), 0);
}
END_TEST

START_TEST(irregularity_writes_its_files)
{
    const char *cwd = tmp_path("irr");
    remove_tree(cwd);
    run_result r = run_eeh(cwd, NULL, "irregularity", "--length", "3000", NULL);
    ck_assert_msg(r.code == 0, "exit %d: %s", r.code, r.err);
    ck_assert(strstr(r.out, "variance of the sample") && strstr(r.out, "target"));
    ck_assert_msg(strstr(r.out, ", 1024 components\n"), "%s", r.out); /* auto on the one-car track */
    run_free(&r);
    /* auto follows the problem's track: an 8-car train's 415.8 m need 2048, the simulation's sample */
    r = run_eeh(cwd, NULL, "irregularity", "--length", "300", "--set", "vehicle.cars=8", "--out", "t", NULL);
    ck_assert_msg(r.code == 0 && strstr(r.out, ", 2048 components\n"), "exit %d: %s%s", r.code, r.out, r.err);
    run_free(&r);
    char dir[4200];
    snprintf(dir, sizeof dir, "%s/out/default/irregularity", cwd);
    const char *files[] = {"irregularity_sample.csv", "irregularity_psd.csv", "irregularity_psd.png",
                           "irregularity_sample.png"};
    for (int k = 0; k < 4; k++) ck_assert_msg(path_exists(in_dir(dir, files[k])), "%s missing", files[k]);
    char *csv = read_text(in_dir(dir, "irregularity_psd.csv"));
    ck_assert_msg(strncmp(csv, "n [1/m],wavelength [m],G_est", 28) == 0, "%.80s", csv);
    free(csv);
    csv = read_text(in_dir(dir, "irregularity_sample.csv"));
    ck_assert_msg(strncmp(csv, "x [m],r [m]\n", 12) == 0, "%.80s", csv);
    free(csv);
    ck_assert_int_eq(dir_entries(dir), 8); /* + .dat and .gp of both plots */

    /* a non-random kind: sample only, and it says why */
    r = run_eeh(cwd, NULL, "irregularity", "--set", "irregularity.kind=harmonic", "--out", "h", NULL);
    ck_assert_msg(r.code == 0, "exit %d: %s", r.code, r.err);
    ck_assert(strstr(r.out, "no PSD"));
    run_free(&r);
    snprintf(dir, sizeof dir, "%s/h", cwd);
    ck_assert(path_exists(in_dir(dir, "irregularity_sample.csv")) && path_exists(in_dir(dir, "irregularity_sample.png")));
    ck_assert(!path_exists(in_dir(dir, "irregularity_psd.csv")));

    /* bad --set, bad --length: nothing written */
    remove_tree(cwd);
    r = run_eeh(cwd, NULL, "irregularity", "--set", "irregularity.seed=-4", NULL);
    ck_assert_int_eq(r.code, 2);
    one_line_error(&r, "irregularity.seed");
    run_free(&r);
    r = run_eeh(cwd, NULL, "irregularity", "--length", "0", "--out", "x", NULL);
    ck_assert_int_eq(r.code, 2);
    one_line_error(&r, "--length");
    run_free(&r);
    ck_assert_int_eq(dir_entries(cwd), 0);
}
END_TEST

START_TEST(simulate_plot_with_eeh_writes_fig8_fig12)
{
    const char *cwd = tmp_path("figs");
    remove_tree(cwd);
    run_result r = run_eeh(cwd, NULL, "simulate", PROBLEMS "tiny.ini", "--set", "eeh.mount=lever", "--plot", "--out",
                           "o", "--quiet", NULL);
    ck_assert_msg(r.code == 0, "exit %d: %s", r.code, r.err);
    run_free(&r);
    char dir[4200];
    snprintf(dir, sizeof dir, "%s/o", cwd);
    const char *figs[] = {"fig8_velocities.png", "fig12_wheel_rail_force.png", "fig12_rail_acceleration.png",
                          "fig12_wheel_rail_force.dat"};
    for (int k = 0; k < 4; k++) ck_assert_msg(path_exists(in_dir(dir, figs[k])), "%s missing", figs[k]);
    /* the with/without data file has both curves */
    char *dat = read_text(in_dir(dir, "fig12_wheel_rail_force.dat"));
    ck_assert(strstr(dat, "# with EEH") && strstr(dat, "# without EEH"));
    free(dat);
    /* trace.csv carries the far-end channels */
    char *csv = read_text(in_dir(dir, "trace.csv"));
    char *nl = strchr(csv, '\n');
    *nl = '\0';
    ck_assert_msg(strstr(csv, "z_tip [m]") && strstr(csv, "v_tip [m/s]") && strstr(csv, "U_load [V]"), "%s", csv);
    free(csv);

    /* without an EEH: no paper-figure plots */
    r = run_eeh(cwd, NULL, "simulate", PROBLEMS "tiny.ini", "--plot", "--out", "n", "--quiet", NULL);
    ck_assert_msg(r.code == 0, "exit %d: %s", r.code, r.err);
    run_free(&r);
    snprintf(dir, sizeof dir, "%s/n", cwd);
    ck_assert(path_exists(in_dir(dir, "rail_velocity.png")) && !path_exists(in_dir(dir, "fig8_velocities.png")) &&
              !path_exists(in_dir(dir, "fig12_rail_acceleration.png")));
}
END_TEST

/* count of lines starting with "# " (one per curve) in a plot's .dat, and its size */
static int dat_curves(const char *path, long *bytes)
{
    char *d = read_text(path);
    ck_assert_msg(d != NULL, "%s missing", path);
    int n = strncmp(d, "# ", 2) == 0;
    for (const char *c = d; (c = strstr(c, "\n# ")) != NULL; c++) n++;
    *bytes = (long)strlen(d);
    free(d);
    return n;
}

START_TEST(train_wheel_plot_stays_bounded)
{
    /* eeh simulate --plot of a train draws the lead car's 4 wheels and the
     * max and min over all wheels: 6 curves whatever the train, so the .dat
     * grows with the samples only (an 8-car default run drew 32 curves, 28 MB
     * of .dat; now 6 curves). One car: its 4 wheels, as before. Bound: 6
     * curves x (samples + 3 lines) x 48 bytes (two %.9g numbers a line). */
    const char *cwd = tmp_path("trainplot");
    remove_tree(cwd);
    const char *cars[] = {"vehicle.cars=1", "vehicle.cars=3", "vehicle.cars=8"};
    const int curves[] = {4, 6, 6};
    const long samples = 201; /* tiny.ini: 0.02 s at solver.dt = 1e-4, t = 0 included */
    for (int k = 0; k < 3; k++) {
        run_result r = run_eeh(cwd, NULL, "simulate", PROBLEMS "tiny.ini", "--set", cars[k], "--plot", "--out", "o",
                               "--quiet", NULL);
        ck_assert_msg(r.code == 0, "%s: exit %d: %s", cars[k], r.code, r.err);
        run_free(&r);
        char dir[4200];
        snprintf(dir, sizeof dir, "%s/o", cwd);
        long bytes = 0;
        int n = dat_curves(in_dir(dir, "wheel_rail_forces.dat"), &bytes);
        printf("%s: wheel_rail_forces.dat %d curves, %ld bytes\n", cars[k], n, bytes);
        ck_assert_msg(n == curves[k], "%s: %d curves", cars[k], n);
        ck_assert_msg(bytes <= 6 * (samples + 3) * 48, "%s: %ld bytes", cars[k], bytes);
        remove_tree(cwd);
    }
}
END_TEST

int main(void)
{
    Suite *s = suite_create("modes_cli");
    TCase *tc = tcase_create("core");
    tcase_set_timeout(tc, 300);
    tcase_add_test(tc, modes_json_has_four_groups);
    tcase_add_test(tc, irregularity_writes_its_files);
    tcase_add_test(tc, simulate_plot_with_eeh_writes_fig8_fig12);
    tcase_add_test(tc, train_wheel_plot_stays_bounded);
    suite_add_tcase(s, tc);
    return eeht_run_suite(s);
}
