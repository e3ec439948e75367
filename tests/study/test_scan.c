/* test_scan.c: on a 1-D problem `optimize` and a dense grid scan agree on
 * the optimum's location and value; Latin hypercube strata; 2-D grid.
 *
 * Reference: analytic_f along x with y = -0.7 is dx^2 + 10 (1 - cos 2 pi dx),
 * minimum 0 at x = 0.3, curvature f'' = 2 + 40 pi^2 = 396.8 there
 * (closed form). A grid of spacing h brackets the minimum within h/2, so the
 * scan's best is within h of the optimiser's and its value exceeds the
 * optimum by at most f'' (h/2)^2 / 2 (+ round-off).
 *
 * Report files: one commit group (all present, no temporaries left); the
 * plot is optional (without gnuplot the report is written without it and
 * says why); the [scan] reference line is drawn on the 1-D plot. */
#include <dirent.h>
#include <math.h>
#include <unistd.h>

#include "study_test.h"

static const char *one_d = "[run]\nkind = analytic\n[analytic]\ny = -0.7\n"
                           "[variable analytic.x]\nlower = -1\nupper = 1.5\n"
                           "[objective]\nminimize = analytic_f\n"
                           "[study]\nalgorithm = GN_DIRECT_L\nlocal = LN_BOBYQA\nmaxeval = 200\nxtol_rel = 1e-9\n"
                           "[scan]\nmethod = grid\npoints = 2501\n";

START_TEST(optimize_and_scan_agree)
{
    eeh_study st;
    load_text(&st, "scan1d.ini", one_d);
    char dir[512];
    eeh_study_result ro, rs;
    run_study(eeh_study_optimize, &st, "scan1d", NULL, &ro, dir);
    run_study(eeh_study_scan, &st, "scan1d", NULL, &rs, dir);
    ck_assert_int_eq(rs.n_points, 2501);
    double h = 2.5 / 2500, fpp = 2 + 40 * M_PI * M_PI;
    ck_assert_double_eq_tol(ro.best.x[0], 0.3, 1e-6);
    ck_assert_double_le(fabs(rs.best.x[0] - ro.best.x[0]), h);
    ck_assert_double_le(ro.best.f, rs.best.f + 1e-12);
    ck_assert_double_le(rs.best.f - ro.best.f, fpp * h * h / 8 + 1e-12);
    /* the scan table and plot are written */
    json_t *j = load_json(dir, "scan.json");
    ck_assert_int_eq(json_integer_value(json_object_get(j, "points")), 2501);
    json_decref(j);
    char p[600];
    struct stat sb;
    snprintf(p, sizeof p, "%s/scan.csv", dir);
    ck_assert_int_eq(stat(p, &sb), 0);
    snprintf(p, sizeof p, "%s/scan.md", dir);
    ck_assert_int_eq(stat(p, &sb), 0);
    eeh_study_result_destroy(&ro);
    eeh_study_result_destroy(&rs);
}
END_TEST

START_TEST(lhs_fills_every_stratum)
{
    /* Latin hypercube: each of the N strata of each variable holds exactly
     * one sample (definition of the design). Log-scale variable: strata
     * equal in log10. */
    const char *text = "[run]\nkind = analytic\n"
                       "[variable analytic.x]\nlower = 0.01\nupper = 100\nscale = log\n"
                       "[variable analytic.y]\nlower = -3\nupper = 3\n"
                       "[objective]\nminimize = analytic_f\n"
                       "[scan]\nmethod = lhs\nsamples = 50\n";
    eeh_study st;
    load_text(&st, "lhs.ini", text);
    eeh_study_result r;
    run_study(eeh_study_scan, &st, NULL, NULL, &r, NULL);
    ck_assert_int_eq(r.n_points, 50);
    int cx[50] = {0}, cy[50] = {0};
    for (size_t i = 0; i < 50; i++) {
        int kx = (int)floor((log10(r.points[i].x[0]) + 2) / 4 * 50);
        int ky = (int)floor((r.points[i].x[1] + 3) / 6 * 50);
        ck_assert(kx >= 0 && kx < 50 && ky >= 0 && ky < 50);
        cx[kx]++, cy[ky]++;
    }
    for (int k = 0; k < 50; k++) ck_assert(cx[k] == 1 && cy[k] == 1);
    eeh_study_result_destroy(&r);
}
END_TEST

START_TEST(grid_2d)
{
    /* 2-D grid 11 x 11 over [-0.7, 1.3] x [-1.7, 0.3] contains (0.3, -0.7)
     * exactly at its centre, where f = 0. */
    const char *text = "[run]\nkind = analytic\n"
                       "[variable analytic.x]\nlower = -0.7\nupper = 1.3\n"
                       "[variable analytic.y]\nlower = -1.7\nupper = 0.3\n"
                       "[objective]\nminimize = analytic_f\n"
                       "[scan]\npoints = 11\n";
    eeh_study st;
    load_text(&st, "grid2.ini", text);
    char dir[512];
    eeh_study_result r;
    run_study(eeh_study_scan, &st, "grid2", NULL, &r, dir);
    ck_assert_int_eq(r.n_points, 121);
    ck_assert_double_eq_tol(r.best.x[0], 0.3, 1e-12);
    ck_assert_double_eq_tol(r.best.x[1], -0.7, 1e-12);
    ck_assert_double_le(r.best.f, 1e-20);
    eeh_study_result_destroy(&r);
}
END_TEST

/* Number of entries of dir (without . and ..), none a temporary file; *has: must_have is one. */
static int entries(const char *dir, const char *must_have, int *has)
{
    DIR *d = opendir(dir);
    ck_assert_ptr_nonnull(d);
    int n = 0;
    *has = 0;
    struct dirent *e;
    while ((e = readdir(d))) {
        if (!strcmp(e->d_name, ".") || !strcmp(e->d_name, "..")) continue;
        ck_assert_msg(!strstr(e->d_name, ".tmp."), "temporary file left: %s", e->d_name);
        if (!strcmp(e->d_name, must_have)) *has = 1;
        n++;
    }
    closedir(d);
    return n;
}

static char *read_all(const char *dir, const char *name)
{
    char path[600];
    snprintf(path, sizeof path, "%s/%s", dir, name);
    FILE *f = fopen(path, "rb");
    ck_assert_msg(f != NULL, "%s missing", path);
    static char buf[65536];
    size_t n = fread(buf, 1, sizeof buf - 1, f);
    buf[n] = '\0';
    fclose(f);
    return buf;
}

START_TEST(interrupted_scan_says_how_far)
{
    /* A 9 x 9 grid stopped after 74 simulations (stop_after counts
     * simulations begun, exact across threads): the report says "74 of 81"
     * in its status (done, planned, message) and in the Markdown, is
     * marked interrupted with NLopt's FORCED_STOP, and names no optimiser
     * (a scan uses none). */
    const char *text = "[run]\nkind = analytic\n"
                       "[variable analytic.x]\nlower = -1\nupper = 1\n"
                       "[variable analytic.y]\nlower = -1\nupper = 1\n"
                       "[objective]\nminimize = analytic_f\n"
                       "[scan]\npoints = 9\n[study]\nthreads = 2\n";
    eeh_study st;
    load_text(&st, "stop81.ini", text);
    char dir[512];
    eeh_study_options o = {.stop_after = 74};
    eeh_study_result r;
    run_study(eeh_study_scan, &st, "stop81", &o, &r, dir);
    ck_assert(r.interrupted);
    ck_assert_int_eq(r.planned, 81);
    ck_assert_int_eq(r.status_code, -5);
    eeh_study_result_destroy(&r);
    json_t *j = load_json(dir, "scan.json");
    json_t *stj = json_object_get(j, "status");
    ck_assert_int_eq(json_integer_value(json_object_get(stj, "done")), 74);
    ck_assert_int_eq(json_integer_value(json_object_get(stj, "planned")), 81);
    ck_assert(json_is_false(json_object_get(stj, "success")));
    ck_assert_str_eq(json_string_value(json_object_get(stj, "name")), "FORCED_STOP");
    ck_assert(strstr(json_string_value(json_object_get(stj, "message")), "74 of 81 designs"));
    ck_assert_ptr_null(json_object_get(j, "algorithm"));
    ck_assert_ptr_null(json_object_get(j, "local"));
    json_decref(j);
    const char *md = read_all(dir, "scan.md");
    ck_assert_msg(strstr(md, "74 of 81 designs evaluated"), "%s", md);
    ck_assert_msg(!strstr(md, "GN_") && !strstr(md, "LN_") && !strstr(md, "algorithm"), "%s", md);
}
END_TEST

START_TEST(report_files_and_reference_line)
{
    const char *text = "[run]\nkind = analytic\n[analytic]\ny = -0.7\n"
                       "[variable analytic.x]\nlower = -1\nupper = 1.5\n"
                       "[objective]\nminimize = analytic_f\n"
                       "[scan]\npoints = 11\nreference = 12.5\nreference_label = level \"L\" = 12.5\n";
    eeh_study st;
    load_text(&st, "scanref.ini", text);
    char dir[512];
    eeh_study_result r;
    run_study(eeh_study_scan, &st, "scanref", NULL, &r, dir);
    eeh_study_result_destroy(&r);
    int has;
    /* journal, scan.json, scan.csv, scan.md, scan.png, scan.dat, scan.gp */
    ck_assert_int_eq(entries(dir, "scan.png", &has), 7);
    ck_assert(has);
    const char *gp = read_all(dir, "scan.gp");
    ck_assert_msg(strstr(gp, "12.5 with lines") && strstr(gp, "\"level \\\"L\\\" = 12.5\""), "%s", gp);
    /* the plot's title is its caption in the report (issue 22: not drawn in the figure) */
    ck_assert_ptr_nonnull(strstr(read_all(dir, "scan.md"), "![scan: analytic_f along analytic.x](scan.png)"));
    ck_assert_ptr_null(strstr(gp, "set title"));

    /* without gnuplot: the report is written without its plot, which the
     * Markdown explains; the old plot files are left as they were */
    char sub[512];
    tmp_dir(sub, sizeof sub, "scanref_nognuplot");
    eeh_study_options o = {.quiet = 1, .out_dir = sub};
    eeh_error err = {0};
    const char *old = getenv("PATH");
    char *saved = old ? strdup(old) : NULL;
    setenv("PATH", "/nonexistent", 1);
    eeh_status rc = eeh_study_scan(&st, &o, &r, &err);
    if (saved) setenv("PATH", saved, 1);
    free(saved);
    ck_assert_msg(rc == EEH_OK, "%s", err.msg);
    eeh_study_result_destroy(&r);
    ck_assert_int_eq(entries(sub, "scan.md", &has), 4); /* journal, scan.json, scan.csv, scan.md */
    ck_assert(has);
    ck_assert_ptr_nonnull(strstr(read_all(sub, "scan.md"), "(scan.png: plot '"));
    ck_assert_ptr_nonnull(strstr(read_all(sub, "scan.md"), "gnuplot not found"));

    /* one file of the report cannot be committed (a directory is in the
     * way of scan.json): none of the others appears either */
    char blocked[512], in_way[600];
    tmp_dir(blocked, sizeof blocked, "scanref_blocked");
    mkdir(blocked, 0777);
    snprintf(in_way, sizeof in_way, "%s/scan.json", blocked);
    mkdir(in_way, 0777);
    snprintf(in_way, sizeof in_way, "%s/scan.json/keep", blocked);
    FILE *f = fopen(in_way, "w");
    ck_assert_ptr_nonnull(f);
    fclose(f);
    o.out_dir = blocked;
    ck_assert_int_eq(eeh_study_scan(&st, &o, &r, &err), EEH_E_IO);
    ck_assert_msg(strstr(err.msg, "scan.json"), "%s", err.msg);
    eeh_study_result_destroy(&r);
    ck_assert_int_eq(entries(blocked, "scan.json", &has), 2); /* the journal and the directory in the way */
    ck_assert(has);
}
END_TEST

int main(void)
{
    Suite *s = suite_create("study_scan");
    TCase *tc = tcase_create("core");
    tcase_add_test(tc, optimize_and_scan_agree);
    tcase_add_test(tc, lhs_fills_every_stratum);
    tcase_add_test(tc, grid_2d);
    tcase_add_test(tc, report_files_and_reference_line);
    tcase_add_test(tc, interrupted_scan_says_how_far);
    suite_add_tcase(s, tc);
    SRunner *sr = srunner_create(s);
    srunner_run_all(sr, CK_NORMAL);
    int failed = srunner_ntests_failed(sr);
    srunner_free(sr);
    return failed ? 1 : 0;
}
