/* test_plot.c: the gnuplot wrapper draws PNG/SVG line plots and heatmaps,
 * leaves its .dat/.gp beside them, and fails cleanly without gnuplot. */
#include <check.h>
#include <math.h>
#include <string.h>

#include "eeh/report.h"
#include "io/io_testutil.h"
#include "testutil.h"

static int is_png(const char *path)
{
    char *s = read_text(path);
    int ok = s && memcmp(s, "\x89PNG", 4) == 0;
    free(s);
    return ok;
}

START_TEST(lines_png_and_svg)
{
    const char *dir = tmp_path("lines");
    remove_tree(dir);
    /* series 0 interleaved (x, y) rows like a trace: stride 2; series 1
     * contiguous, with a missing value (NAN is allowed). */
    double x[50], xy[100];
    for (int i = 0; i < 50; i++) {
        x[i] = 1.0 + i;
        xy[2 * i] = x[i];
        xy[2 * i + 1] = sin(0.2 * i) + 2.0;
    }
    double y1[50];
    memcpy(y1, x, sizeof y1);
    y1[7] = NAN;
    eeh_plot_series s[2] = {{"sine", xy, xy + 1, 50, 2}, {"identity", x, y1, 50, 0}};
    eeh_plot_style st = {.title = "test \"quoted\"", .xlabel = "x [m]", .ylabel = "y [m/s^2]", .logx = 1, .logy = 1,
                         .has_ref = 1, .yref = 2.0, .ref_label = "reference"};
    char path[4200];
    snprintf(path, sizeof path, "%s/sub/plot.png", dir);
    eeh_error err = {0};
    ck_assert_msg(eeh_plot_lines(NULL, path, &st, s, 2, &err) == EEH_OK, "%s", err.msg);
    ck_assert(is_png(path));
    snprintf(path, sizeof path, "%s/sub/plot.gp", dir);
    ck_assert(path_exists(path));
    snprintf(path, sizeof path, "%s/sub/plot.dat", dir);
    ck_assert(path_exists(path));
    snprintf(path, sizeof path, "%s/sub", dir);
    ck_assert_int_eq(dir_entries(path), 3); /* png, dat, gp; no temporaries */

    snprintf(path, sizeof path, "%s/sub/plot.svg", dir);
    ck_assert_msg(eeh_plot_lines(NULL, path, &st, s, 1, &err) == EEH_OK, "%s", err.msg);
    char *svg = read_text(path);
    ck_assert_ptr_nonnull(strstr(svg, "<svg"));
    free(svg);
}
END_TEST

START_TEST(per_series_draw)
{
    /* a point cloud, a running best as steps, a highlighted design and a
     * default series side by side (the study reports' plots) */
    const char *dir = tmp_path("draw");
    remove_tree(dir);
    double x[5] = {1, 2, 3, 4, 5}, y[5] = {3, 1, 2, 0.5, 0.7}, b[5] = {3, 1, 1, 0.5, 0.5};
    eeh_plot_series s[4] = {{"evaluated", x, y, 5, 0}, {"best", x, b, 5, 0}, {"optimum", x + 3, y + 3, 1, 0},
                            {"plain", x, x, 5, 0}};
    const eeh_plot_draw draw[4] = {EEH_DRAW_POINTS, EEH_DRAW_STEPS, EEH_DRAW_MARKER, EEH_DRAW_DEFAULT};
    eeh_plot_style st = {.xlabel = "evaluation", .ylabel = "f [1]", .draw = draw};
    char path[4200];
    snprintf(path, sizeof path, "%s/d.png", dir);
    eeh_error err = {0};
    ck_assert_msg(eeh_plot_lines(NULL, path, &st, s, 4, &err) == EEH_OK, "%s", err.msg);
    ck_assert(is_png(path));
    snprintf(path, sizeof path, "%s/d.gp", dir);
    char *gp = read_text(path);
    ck_assert_ptr_nonnull(strstr(gp, "index 0 using 1:2 with points pt 7 ps 0.5 title"));
    ck_assert_ptr_nonnull(strstr(gp, "index 1 using 1:2 with steps"));
    ck_assert_ptr_nonnull(strstr(gp, "index 2 using 1:2 with points pt 7 ps 2 title"));
    ck_assert_ptr_nonnull(strstr(gp, "index 3 using 1:2 with lines lw 1.5 title"));
    free(gp);
}
END_TEST

START_TEST(surface)
{
    const char *dir = tmp_path("surface");
    remove_tree(dir);
    double x[4] = {1, 10, 100, 1000}, y[3] = {0.1, 0.2, 0.4}, z[12];
    for (int j = 0; j < 3; j++)
        for (int i = 0; i < 4; i++) z[j * 4 + i] = log10(x[i]) * y[j];
    z[5] = NAN;
    eeh_plot_style st = {.xlabel = "lever.EI [N m^2]", .ylabel = "lever.lb [m]", .zlabel = "paf [1]", .logx = 1};
    char path[4200];
    snprintf(path, sizeof path, "%s/map.png", dir);
    eeh_error err = {0};
    ck_assert_msg(eeh_plot_surface(NULL, path, &st, x, 4, y, 3, z, &err) == EEH_OK, "%s", err.msg);
    ck_assert(is_png(path));
    ck_assert_int_eq(eeh_plot_surface(NULL, path, &st, x, 1, y, 3, z, &err), EEH_E_INPUT);
    /* the plot is left in the scratch directory for a look */
}
END_TEST

START_TEST(group_and_missing_gnuplot)
{
    const char *dir = tmp_path("nognuplot");
    remove_tree(dir);
    double x[3] = {0, 1, 2};
    eeh_plot_series s = {"y", x, x, 3, 0};
    eeh_plot_style st = {.xlabel = "x [1]", .ylabel = "y [1]"};
    char path[4200], other[4200];
    snprintf(path, sizeof path, "%s/out/p.png", dir);
    snprintf(other, sizeof other, "%s/out/data.txt", dir);
    /* Without gnuplot on PATH: a clear error, and the whole group (with
     * another file in it) leaves nothing behind. */
    const char *old = getenv("PATH");
    char *saved = old ? strdup(old) : NULL;
    setenv("PATH", "/nonexistent", 1);
    eeh_commit g;
    FILE *fp;
    eeh_error err = {0};
    eeh_commit_begin(&g);
    ck_assert_int_eq(eeh_commit_open(&g, other, &fp, &err), EEH_OK);
    fputs("x\n", fp);
    eeh_status rc = eeh_plot_lines(&g, path, &st, &s, 1, &err);
    if (saved) setenv("PATH", saved, 1);
    free(saved);
    ck_assert_int_eq(rc, EEH_E_IO);
    ck_assert_msg(strstr(err.msg, "gnuplot not found"), "%s", err.msg);
    ck_assert_int_ne(eeh_commit_finish(&g, &err), EEH_OK);
    ck_assert_int_eq(dir_entries(dir), -1); /* even the directory the group made is gone */
    remove_tree(dir);
}
END_TEST

/* Issue 22: labels for a paper. Expected script text from gnuplot's
 * documentation: enhanced-text subscripts X_{s}, "\\_" for a literal
 * underscore in a double-quoted string, "10^{%L}" for power-of-ten tics;
 * the SI prefix is the power of 1000 that puts the axis' largest magnitude
 * in [1, 1000): 2.4e4 N -> 24 kN (factor 1000), 0.39 s -> 390 ms (0.001). */
START_TEST(labels_prefixes_and_log_tics)
{
    const char *dir = tmp_path("labels");
    remove_tree(dir);
    double t[4] = {0, 0.13, 0.26, 0.39}, f[4] = {1.2e4, 2.4e4, -1.8e4, 2.0e4};
    double e[4] = {1e2, 1e3, 1e4, 1e5}, p[4] = {1e-8, 3e-8, 2e-7, 1e-6};
    eeh_plot_series s1 = {"F_w1 of car_1", t, f, 4, 0};
    eeh_plot_style st = {.title = "a_title", .xlabel = "time [s]", .ylabel = "force on E_l I_l [N]",
                         .has_xband = 1, .xband0 = 0.1, .xband1 = 0.3, .xband_label = "evaluation window",
                         .has_ref = 1, .yref = 1e4, .ref_label = "static"};
    char path[4200];
    snprintf(path, sizeof path, "%s/a.png", dir);
    eeh_error err = {0};
    ck_assert_msg(eeh_plot_lines(NULL, path, &st, &s1, 1, &err) == EEH_OK, "%s", err.msg);
    ck_assert(is_png(path));
    snprintf(path, sizeof path, "%s/a.gp", dir);
    char *gp = read_text(path);
    ck_assert_ptr_nonnull(strstr(gp, "set xlabel \"time [ms]\"\n"));
    ck_assert_ptr_nonnull(strstr(gp, "set ylabel \"force on E_{l} I_{l} [kN]\"\n"));
    ck_assert_ptr_nonnull(strstr(gp, "index 0 using ($1/0.001):($2/1000) with lines lw 1.5 title \"F_{w1} of car\\\\_1\""));
    ck_assert_ptr_nonnull(strstr(gp, "10 with lines dt 2")); /* the reference line in kN */
    ck_assert_ptr_nonnull(strstr(gp, "rect from 100, graph 0 to 300, graph 1")); /* the band in ms */
    ck_assert_ptr_nonnull(strstr(gp, "NaN with boxes fs solid 1.0 noborder lc rgb '#e6e6e6' title \"evaluation window\""));
    ck_assert_ptr_null(strstr(gp, "set title")); /* the title is the report's caption */
    ck_assert_ptr_nonnull(strstr(gp, "# title: a_title\n"));
    ck_assert_ptr_nonnull(strstr(gp, " enhanced "));
    free(gp);

    /* a log axis over decades: 10^n tics and no prefix; a dimensionless
     * axis ("[–]", not an SI unit) keeps its numbers */
    eeh_plot_series s2 = {"", e, p, 4, 0};
    eeh_plot_style lg = {.xlabel = "stiffness [N m^2]", .ylabel = "power [W]", .logx = 1, .logy = 1, .paper = 1};
    snprintf(path, sizeof path, "%s/b.pdf", dir);
    ck_assert_msg(eeh_plot_lines(NULL, path, &lg, &s2, 1, &err) == EEH_OK, "%s", err.msg);
    snprintf(path, sizeof path, "%s/b.gp", dir);
    gp = read_text(path);
    ck_assert_ptr_nonnull(strstr(gp, "set format x '10^{%L}'"));
    ck_assert_ptr_nonnull(strstr(gp, "set format y '10^{%L}'"));
    ck_assert_ptr_nonnull(strstr(gp, "index 0 using 1:2 "));
    /* the paper style: one journal column, 8 pt, black and greys with dashes */
    ck_assert_ptr_nonnull(strstr(gp, "set terminal pdfcairo size 3.5in,2.4in enhanced font 'Helvetica,8'"));
    ck_assert_ptr_nonnull(strstr(gp, "set linetype 2 lc rgb '#555555' dt 2"));
    free(gp);
    /* no prefix for a squared unit (mm^2 is not 1e-3 m^2) */
    double small[4] = {1e-4, 2e-4, 3e-4, 4e-4};
    eeh_plot_series s3 = {"", small, small, 4, 0};
    eeh_plot_style sq = {.xlabel = "area [m\xc2\xb2]", .ylabel = "ratio [\xe2\x80\x93]"};
    snprintf(path, sizeof path, "%s/c.svg", dir);
    ck_assert_msg(eeh_plot_lines(NULL, path, &sq, &s3, 1, &err) == EEH_OK, "%s", err.msg);
    snprintf(path, sizeof path, "%s/c.gp", dir);
    gp = read_text(path);
    ck_assert_ptr_nonnull(strstr(gp, "index 0 using 1:2 "));
    ck_assert_ptr_nonnull(strstr(gp, "set xlabel \"area [m\xc2\xb2]\""));
    free(gp);
    remove_tree(dir);
}
END_TEST

int main(void)
{
    Suite *s = suite_create("plot");
    TCase *tc = tcase_create("core");
    tcase_add_test(tc, lines_png_and_svg);
    tcase_add_test(tc, per_series_draw);
    tcase_add_test(tc, surface);
    tcase_add_test(tc, labels_prefixes_and_log_tics);
    tcase_add_test(tc, group_and_missing_gnuplot);
    suite_add_tcase(s, tc);
    return eeht_run_suite(s);
}
