/* test_parallel.c: a study gives the same journal, byte for byte, and the
 * same optimum, bit for bit, whatever the number of worker threads (1, 2,
 * 4): multi-start optimisation (lockstep starts), a robust optimisation
 * over scenarios (the scenarios as separate jobs) with its nominal
 * comparison, a Latin-hypercube scan, a Pareto front (ends and epsilon
 * levels together) and a calibration (the targets as jobs). The analytic
 * run kind has no timing figure (wall_time = 0), so the whole journal is
 * comparable. Before the one backend (src/study/core/backend.h) the journal of a
 * multi-start study followed the threads' timing. */
#include "study_test.h"

/* dirs[0..3) hold the same journal `name`, of more than min_lines records */
static void same_journal(char dirs[3][512], const char *name, int min_lines)
{
    char *a = dir_text(dirs[0], name); /* a journal is text: no NUL byte */
    size_t n0 = strlen(a);
    int lines = 0;
    for (size_t i = 0; i < n0; i++) lines += a[i] == '\n';
    ck_assert_msg(lines > min_lines + 2, "%s: %d lines", name, lines);
    for (int t = 1; t < 3; t++) {
        char *b = dir_text(dirs[t], name);
        ck_assert_msg(strlen(b) == n0 && !memcmp(a, b, n0), "%s: %s differs from %s", name, dirs[t], dirs[0]);
        free(b);
    }
    free(a);
}

static void same_point(const eeh_study_point *a, const eeh_study_point *b, size_t nv)
{
    ck_assert_int_eq(a->ok, b->ok);
    ck_assert_int_eq(a->seq, b->seq);
    ck_assert(!memcmp(a->x, b->x, nv * sizeof *a->x));
    ck_assert(!memcmp(&a->f, &b->f, sizeof a->f));
}

static void same_counts(const eeh_study_counts *a, const eeh_study_counts *b)
{
    ck_assert_int_eq(a->simulated, b->simulated);
    ck_assert_int_eq(a->cache_hits, b->cache_hits);
    ck_assert_int_eq(a->failed, b->failed);
}

/* r[1], r[2] (2 and 4 threads) are r[0] (1 thread): the best design, or
 * with points every point of the front or scan, and the counts. */
static void same_results(const eeh_study_result r[3], size_t nv, int points)
{
    for (int t = 1; t < 3; t++) {
        if (points) {
            ck_assert_int_eq(r[0].n_points, r[t].n_points);
            for (size_t i = 0; i < r[0].n_points; i++) same_point(&r[0].points[i], &r[t].points[i], nv);
        } else {
            same_point(&r[0].best, &r[t].best, nv);
        }
        same_counts(&r[0].counts, &r[t].counts);
    }
}

static const int threads[3] = {1, 2, 4};

/* The study kind of problem text (file EEH_TEST_TMP/TAG.ini) with 1, 2
 * and 4 threads, into EEH_TEST_TMP/TAG_jN: results r[0..3), directories
 * dirs[0..3). */
static void run_threads(study_kind_fn kind, const char *tag, const char *text, const eeh_study_options *o,
                        eeh_study_result r[3], char dirs[3][512])
{
    char ini[64];
    snprintf(ini, sizeof ini, "%s.ini", tag);
    for (int t = 0; t < 3; t++) {
        eeh_study st;
        load_text(&st, ini, text);
        st.threads = threads[t];
        char name[64];
        snprintf(name, sizeof name, "%s_j%d", tag, threads[t]);
        run_study(kind, &st, name, o, &r[t], dirs[t]);
    }
}

START_TEST(multistart_optimize)
{
    const char *text = "[run]\nkind = analytic\n"
                       "[variable analytic.x]\nlower = -3\nupper = 3\n"
                       "[variable analytic.y]\nlower = -3\nupper = 3\n"
                       "[objective]\nminimize = analytic_f\n"
                       "[study]\nalgorithm = GN_CRS2_LM\nlocal = LN_BOBYQA\nmaxeval = 300\nstarts = 6\n"
                       "seed = 3\nslice_points = 5\n";
    eeh_study_result r[3];
    char dirs[3][512];
    run_threads(eeh_study_optimize, "par_ms", text, NULL, r, dirs);
    same_journal(dirs, "journal-optimize.tsv", 1000);
    same_results(r, 2, 0);
    for (int t = 1; t < 3; t++) ck_assert_int_eq(r[0].search_evals, r[t].search_evals);
    /* the six starts found the global minimum 0 of the analytic objective, at (0.3, -0.7) */
    ck_assert_double_le(r[0].best.f, 1e-8);
    for (int t = 0; t < 3; t++) eeh_study_result_destroy(&r[t]);
}
END_TEST

START_TEST(robust_optimize_with_nominal)
{
    const char *text = "[run]\nkind = analytic\n"
                       "[variable analytic.x]\nlower = -3\nupper = 3\n"
                       "[objective]\nminimize = analytic_q\naggregate = mean\n"
                       "[scenario a]\nset = analytic.s=-1\n"
                       "[scenario b]\nset = analytic.s=0.5\nweight = 2\n"
                       "[scenario c]\nset = analytic.s=2\n"
                       "[scenarios]\nnominal = yes\n"
                       "[study]\nalgorithm = GN_DIRECT_L\nlocal = LN_BOBYQA\nmaxeval = 40\nstarts = 3\n"
                       "xtol_rel = 1e-10\nslice_points = 4\n";
    eeh_study_result r[3];
    char dirs[3][512];
    run_threads(eeh_study_optimize, "par_robust", text, NULL, r, dirs);
    same_journal(dirs, "journal-optimize.tsv", 40);
    same_results(r, 1, 0);
    for (int t = 1; t < 3; t++) {
        same_point(&r[0].nominal, &r[t].nominal, 1);
        for (int j = 0; j < 3; j++) ck_assert(r[0].scen_best[j].analytic_q == r[t].scen_best[j].analytic_q);
    }
    /* mean of (x - s)^2 with weights 1, 2, 1 is least at the weighted mean
     * of s: (-1 + 2 * 0.5 + 2) / 4 = 0.5 */
    ck_assert_double_eq_tol(r[0].best.x[0], 0.5, 1e-6);
    for (int t = 0; t < 3; t++) eeh_study_result_destroy(&r[t]);
}
END_TEST

START_TEST(lhs_scan)
{
    const char *text = "[run]\nkind = analytic\n"
                       "[variable analytic.x]\nlower = -3\nupper = 3\n"
                       "[variable analytic.y]\nlower = -3\nupper = 3\nstep = 0.5\n"
                       "[objective]\nminimize = analytic_f\n"
                       "[scan]\nmethod = lhs\nsamples = 700\n[study]\nseed = 5\n"; /* chunks of 256 or 512 designs */
    eeh_study_result r[3];
    char dirs[3][512];
    run_threads(eeh_study_scan, "par_scan", text, NULL, r, dirs);
    same_journal(dirs, "journal-scan.tsv", 690);
    same_results(r, 2, 1);
    for (int t = 0; t < 3; t++) eeh_study_result_destroy(&r[t]);
}
END_TEST

/* f1 = (x - 1)^2 + y^2 as analytic_f, f2 = (x + 1)^2 + y^2 as power_mean
 * (as test_pareto.c) */
static eeh_status two(void *user, const eeh_params *p, eeh_summary *s, eeh_error *err)
{
    (void)user, (void)err;
    eeh_summary_clear(s);
    double x = p->analytic_x, y = p->analytic_y;
    s->analytic_f = (x - 1) * (x - 1) + y * y;
    s->power_mean = (x + 1) * (x + 1) + y * y;
    s->wall_time = 0;
    return EEH_OK;
}

START_TEST(pareto_front)
{
    const char *text = "[run]\nkind = analytic\n"
                       "[variable analytic.x]\nlower = -2\nupper = 2\n"
                       "[variable analytic.y]\nlower = -2\nupper = 2\ninitial = 1\n"
                       "[objective]\nminimize = analytic_f\n"
                       "[pareto]\nobjective2 = power_mean\nsense = minimize\npoints = 6\n"
                       "[study]\nalgorithm = none\nlocal = LN_COBYLA\nlocal_maxeval = 200\nxtol_rel = 1e-9\n"
                       "local_step = 0.1\nstarts = 2\n";
    eeh_study_result r[3];
    char dirs[3][512];
    eeh_study_options o = {.eval = two};
    run_threads(eeh_study_pareto, "par_pareto", text, &o, r, dirs);
    same_journal(dirs, "journal-pareto.tsv", 100);
    same_results(r, 2, 1);
    /* on the front sqrt f1 + sqrt f2 = 2 (closed form, as test_pareto.c) */
    for (size_t i = 0; i < r[0].n_points; i++)
        ck_assert_double_eq_tol(sqrt(r[0].points[i].f) + sqrt(r[0].points[i].g[0]), 2.0, 1e-3);
    for (int t = 0; t < 3; t++) eeh_study_result_destroy(&r[t]);
}
END_TEST

START_TEST(calibration)
{
    const char *text = "[run]\nkind = analytic\n"
                       "[variable analytic.x]\nlower = 0.35\nupper = 0.75\ninitial = 0.4\n"
                       "[target f_at_0]\nvalue = 0.5\nfigure = analytic_f\nset = analytic.y=0\n"
                       "[target argmin_y]\nargmin = analytic.y\nlower = -1.2\nupper = -0.2\nfigure = analytic_f\n"
                       "value = -0.7\n"
                       "[target q]\nvalue = 0.2\nfigure = analytic_q\nset = analytic.s=0.1\n"
                       "[study]\nalgorithm = GN_DIRECT_L\nmaxeval = 30\nlocal_maxeval = 30\nlocal_step = 0.05\n"
                       "xtol_rel = 1e-10\n";
    eeh_calibration_result r[3];
    char dirs[3][512];
    for (int t = 0; t < 3; t++) {
        char path[512];
        tmp_file(path, sizeof path, "par_cal.ini", text);
        eeh_calibration *c = NULL;
        eeh_error err = {0};
        ck_assert_msg(eeh_calibration_create(&c, path, &err) == EEH_OK, "%s", err.msg);
        ((eeh_study *)eeh_calibration_study(c))->threads = threads[t];
        char name[32];
        snprintf(name, sizeof name, "par_cal_j%d", threads[t]);
        tmp_dir(dirs[t], sizeof dirs[t], name);
        eeh_study_options o = {0};
        o.quiet = 1;
        o.out_dir = dirs[t];
        ck_assert_msg(eeh_study_calibrate(c, &o, &r[t], &err) == EEH_OK, "%s", err.msg);
        eeh_calibration_destroy(c);
    }
    same_journal(dirs, "journal-calibrate.tsv", 20);
    for (int t = 1; t < 3; t++) {
        ck_assert(!memcmp(r[0].best.x, r[t].best.x, sizeof r[0].best.x[0]));
        ck_assert(!memcmp(&r[0].best.cost, &r[t].best.cost, sizeof r[0].best.cost));
        ck_assert_int_eq(r[0].runs, r[t].runs);
    }
    for (int t = 0; t < 3; t++) eeh_calibration_result_destroy(&r[t]);
}
END_TEST

int main(void)
{
    Suite *s = suite_create("study_parallel");
    TCase *tc = tcase_create("core");
    tcase_set_timeout(tc, 600);
    tcase_add_test(tc, multistart_optimize);
    tcase_add_test(tc, robust_optimize_with_nominal);
    tcase_add_test(tc, lhs_scan);
    tcase_add_test(tc, pareto_front);
    tcase_add_test(tc, calibration);
    suite_add_tcase(s, tc);
    SRunner *sr = srunner_create(s);
    srunner_run_all(sr, CK_NORMAL);
    int nf = srunner_ntests_failed(sr);
    srunner_free(sr);
    return nf ? 1 : 0;
}
