/* test_check.c: `eeh check` (library form) passes on a fresh report and
 * fails, naming the figure, on a doctored one; a changed problem is an error.
 * Tolerances are the problem's [check] section: x_tol_abs = 1e-5 and
 * f_tol_abs = 1e-8 around the analytic optimum (f* = 0, so relative
 * tolerances alone would demand an exact zero). */
#include <sys/wait.h>
#include <unistd.h>

#include "study_test.h"

static const char *text = "[run]\nkind = analytic\n"
                          "[variable analytic.x]\nlower = -3\nupper = 3\n"
                          "[variable analytic.y]\nlower = -3\nupper = 3\n"
                          "[objective]\nminimize = analytic_f\n"
                          "[study]\nalgorithm = GN_DIRECT_L\nlocal = LN_BOBYQA\nmaxeval = 600\nxtol_rel = 1e-9\n"
                          "slice_points = 0\n"
                          "[check]\nx_tol_rel = 1e-4\nx_tol_abs = 1e-5\nf_tol_abs = 1e-8\n";

static int run_check(const char *report, char **out, eeh_status *st)
{
    size_t n;
    FILE *f = open_memstream(out, &n);
    int pass = -1;
    eeh_error err = {0};
    *st = eeh_study_check(report, f, &pass, &err);
    if (*st) fprintf(f, "error: %s\n", err.msg);
    fclose(f);
    return pass;
}

static void doctor(const char *src, const char *dst, const char *key, double v)
{
    json_error_t je;
    json_t *j = json_load_file(src, 0, &je);
    ck_assert_ptr_nonnull(j);
    json_t *opt = json_object_get(j, "optimum");
    if (!strcmp(key, "objective"))
        json_object_set_new(json_object_get(opt, "objective"), "value", json_real(v));
    else
        json_object_set_new(json_object_get(opt, "x"), key, json_real(v));
    ck_assert_int_eq(json_dump_file(j, dst, JSON_INDENT(2) | JSON_REAL_PRECISION(17)), 0);
    json_decref(j);
}

START_TEST(check_fresh_and_doctored)
{
    char prob[512], dir[512], rep[600], bad[600];
    tmp_file(prob, sizeof prob, "checked.ini", text);
    eeh_study st;
    eeh_error err = {0};
    ck_assert_msg(eeh_study_load(&st, prob, &err) == EEH_OK, "%s", err.msg);
    eeh_study_result r;
    run_study(eeh_study_optimize, &st, "checked", NULL, &r, dir);
    eeh_study_result_destroy(&r);
    snprintf(rep, sizeof rep, "%s/report.json", dir);

    char *out;
    eeh_status s;
    ck_assert_msg(run_check(rep, &out, &s) == 1 && s == EEH_OK, "%s", out);
    ck_assert_ptr_nonnull(strstr(out, "pass"));
    free(out);

    snprintf(bad, sizeof bad, "%s/doctored_f.json", dir);
    doctor(rep, bad, "objective", 0.25);
    ck_assert_int_eq(run_check(bad, &out, &s), 0);
    ck_assert_int_eq(s, EEH_OK);
    /* the failing row names the figure */
    char *row = strstr(out, "analytic_f");
    ck_assert_msg(row && strstr(row, "FAIL"), "%s", out);
    ck_assert_ptr_nonnull(strstr(out, "0.25"));
    free(out);

    snprintf(bad, sizeof bad, "%s/doctored_x.json", dir);
    doctor(rep, bad, "analytic.y", -0.69);
    ck_assert_int_eq(run_check(bad, &out, &s), 0);
    row = strstr(out, "analytic.y");
    ck_assert_msg(row && strncmp(strchr(row, '\n') - 4, "FAIL", 4) == 0, "%s", out);
    row = strstr(out, "analytic.x");
    ck_assert_msg(row && strncmp(strchr(row, '\n') - 2, "ok", 2) == 0, "%s", out);
    free(out);

    /* the problem changed since the report: an error, not a comparison */
    FILE *f = fopen(prob, "a");
    fputs("; edited\n", f);
    fclose(f);
    ck_assert_int_eq(run_check(rep, &out, &s), 0);
    ck_assert_int_eq(s, EEH_E_INPUT);
    ck_assert_ptr_nonnull(strstr(out, "changed since the report"));
    free(out);
}
END_TEST

/* Edit report src into dst: set (or with v NULL delete) the member at the
 * dotted path (object members only). */
static void edit(const char *src, const char *dst, const char *dotted, json_t *v)
{
    json_error_t je;
    json_t *j = json_load_file(src, 0, &je);
    ck_assert_ptr_nonnull(j);
    char buf[256];
    snprintf(buf, sizeof buf, "%s", dotted);
    json_t *o = j;
    char *key = buf, *dot;
    while ((dot = strchr(key, '.')) && strncmp(key, "analytic", 8)) {
        *dot = '\0';
        o = json_object_get(o, key);
        ck_assert_ptr_nonnull(o);
        key = dot + 1;
    }
    if (v) json_object_set_new(o, key, v);
    else json_object_del(o, key);
    ck_assert_int_eq(json_dump_file(j, dst, JSON_INDENT(2) | JSON_REAL_PRECISION(17)), 0);
    json_decref(j);
}

static void sh(const char *fmt, const char *a, const char *b)
{
    char cmd[2048];
    snprintf(cmd, sizeof cmd, fmt, a, b);
    ck_assert_msg(system(cmd) == 0, "%s", cmd);
}

/* A fresh report of the analytic problem in T/NAME/out, the problem at T/NAME/p.ini. */
static void fresh(const char *name, char *top, size_t n, char *rep, size_t nr)
{
    tmp_dir(top, n, name);
    sh("rm -rf '%s' && mkdir -p '%s/out'", top, top);
    char prob[600], out[600];
    snprintf(prob, sizeof prob, "%s/p.ini", top);
    snprintf(out, sizeof out, "%s/out", top);
    FILE *f = fopen(prob, "w");
    fputs(text, f);
    fclose(f);
    eeh_study st;
    eeh_error err = {0};
    ck_assert_msg(eeh_study_load(&st, prob, &err) == EEH_OK, "%s", err.msg);
    eeh_study_options o = {0};
    o.quiet = 1;
    o.out_dir = out;
    eeh_study_result r;
    ck_assert_msg(eeh_study_optimize(&st, &o, &r, &err) == EEH_OK, "%s", err.msg);
    eeh_study_result_destroy(&r);
    snprintf(rep, nr, "%s/out/report.json", top);
}

START_TEST(check_from_anywhere)
{
    /* the report stores the problem relative to itself and absolute: check
     * passes from another directory, and after the tree is moved */
    char top[512], rep[600], moved[600], mrep[700];
    fresh("anywhere", top, sizeof top, rep, sizeof rep);
    json_t *j = load_json(top, "out/report.json");
    ck_assert_str_eq(json_string_value(json_object_get(json_object_get(j, "problem"), "from_report")), "../p.ini");
    json_decref(j);
    char *out;
    eeh_status s;
    char cwd[1024];
    ck_assert_ptr_nonnull(getcwd(cwd, sizeof cwd));
    ck_assert_int_eq(chdir("/"), 0);
    int pass = run_check(rep, &out, &s);
    ck_assert_msg(pass == 1 && s == EEH_OK, "%s", out);
    free(out);
    /* moved: the absolute path is gone, the relative one holds */
    snprintf(moved, sizeof moved, "%s_moved", top);
    sh("rm -rf '%s'%s", moved, "");
    sh("mv '%s' '%s'", top, moved);
    snprintf(mrep, sizeof mrep, "%s/out/report.json", moved);
    ck_assert_int_ne(access(top, F_OK), 0);
    pass = run_check(mrep, &out, &s);
    ck_assert_msg(pass == 1 && s == EEH_OK, "%s", out);
    free(out);
    ck_assert_int_eq(chdir(cwd), 0);
}
END_TEST

START_TEST(check_older_report_layout)
{
    /* a report without from_report/absolute (the committed results/ before
     * this change): its path is relative to where the study ran, found from
     * any directory by looking relative to each folder above the report */
    char top[512], rep[600], old[700], prob[700];
    fresh("legacy", top, sizeof top, rep, sizeof rep);
    sh("mkdir -p '%s/problems' '%s/results/p'", top, top);
    snprintf(prob, sizeof prob, "%s/problems/p.ini", top);
    sh("cp '%s/p.ini' '%s'", top, prob);
    snprintf(old, sizeof old, "%s/results/p/report.json", top);
    edit(rep, old, "problem.from_report", NULL);
    edit(old, old, "problem.absolute", NULL);
    edit(old, old, "problem.path", json_string("problems/p.ini"));
    char cwd[1024];
    ck_assert_ptr_nonnull(getcwd(cwd, sizeof cwd));
    ck_assert_int_eq(chdir("/tmp"), 0);
    char *out;
    eeh_status s;
    int pass = run_check(old, &out, &s);
    ck_assert_msg(pass == 1 && s == EEH_OK, "%s", out);
    free(out);
    ck_assert_int_eq(chdir(cwd), 0);
}
END_TEST

START_TEST(check_damaged_reports_are_input_errors)
{
    /* each damage: EEH_E_INPUT and a one-line message naming the member,
     * never a FAIL row or a pass; the CLI exits 2 (a FAIL exits 1) */
    char top[512], rep[600], bad[700];
    fresh("damaged", top, sizeof top, rep, sizeof rep);
    snprintf(bad, sizeof bad, "%s/bad.json", top);
    struct {
        const char *member;
        json_t *v;
        const char *msg;
    } cases[] = {
        {"optimum.x", NULL, "optimum.x is missing"},
        {"optimum.x", json_string("0.3"), "optimum.x is a string"},
        {"optimum.x.analytic.y", NULL, "optimum.x has no 'analytic.y'"},
        {"optimum.x.analytic.x", json_string("0.3"), "optimum.x.analytic.x is a string"},
        {"optimum.objective.figure", json_integer(3), "optimum.objective.figure is a number"},
        {"optimum.objective.figure", json_string("paf"), "optimum.objective.figure = 'paf', but the objective"},
        {"optimum.objective.value", json_string("0"), "optimum.objective.value is a string"},
        {"optimum.objective.value", NULL, "optimum.objective.value is missing"},
        {"problem.hash", json_string("xyz"), "problem.hash = 'xyz'"},
        {"problem.path", NULL, "problem.path is missing"},
        {"command", json_string("simulate"), "not an `eeh optimize` report"},
        /* the report's "command" picks the kind that reads it: a scan report needs its best */
        {"command", json_string("scan"), "best is missing"},
        {"found", json_false(), "has no optimum"},
    };
    for (size_t c = 0; c < sizeof cases / sizeof cases[0]; c++) {
        edit(rep, bad, cases[c].member, cases[c].v);
        char *out;
        eeh_status s;
        int pass = run_check(bad, &out, &s);
        ck_assert_msg(pass == 0 && s == EEH_E_INPUT && strstr(out, cases[c].msg), "%s: %s", cases[c].member, out);
        ck_assert_msg(!strstr(out, "FAIL"), "%s", out);
        free(out);
    }
    /* not JSON, and no file: input errors too */
    FILE *f = fopen(bad, "w");
    fputs("{\"command\": \"optimize\",\n", f);
    fclose(f);
    char *out;
    eeh_status s;
    run_check(bad, &out, &s);
    ck_assert_msg(s == EEH_E_INPUT && strstr(out, "bad.json:2: cannot read report: not JSON"), "%s", out);
    free(out);
    char none[700];
    snprintf(none, sizeof none, "%s/none.json", top);
    run_check(none, &out, &s);
    ck_assert_msg(s == EEH_E_INPUT && strstr(out, "none.json: cannot read report: No such file"), "%s", out);
    free(out);

    char cmd[2000];
    snprintf(cmd, sizeof cmd, "'%s' check '%s' >/dev/null 2>&1", EEH_BIN, none);
    ck_assert_int_eq(WEXITSTATUS(system(cmd)), 2);
    edit(rep, bad, "optimum.objective.figure", json_integer(3));
    snprintf(cmd, sizeof cmd, "'%s' check '%s' >/dev/null 2>&1", EEH_BIN, bad);
    ck_assert_int_eq(WEXITSTATUS(system(cmd)), 2);
    edit(rep, bad, "optimum.objective.value", json_real(0.25));
    snprintf(cmd, sizeof cmd, "'%s' check '%s' >/dev/null 2>&1", EEH_BIN, bad);
    ck_assert_int_eq(WEXITSTATUS(system(cmd)), 1); /* a comparison that fails */
    snprintf(cmd, sizeof cmd, "'%s' check '%s' >/dev/null 2>&1", EEH_BIN, rep);
    ck_assert_int_eq(WEXITSTATUS(system(cmd)), 0);
}
END_TEST

/* A report made with --set records the list (problem.set) and `eeh check`
 * re-applies it: the re-run is the same study (before, the check folded no
 * --set into the hash and said "changed"). The optimum of the analytic
 * problem with analytic.x fixed by --set at 1.3 is y = -0.7, f = 1 + 0 (dx = 1). */
START_TEST(check_reapplies_the_set_list)
{
    static const char *t1 = "[run]\nkind = analytic\n"
                            "[variable analytic.y]\nlower = -3\nupper = 3\n"
                            "[objective]\nminimize = analytic_f\n"
                            "[study]\nalgorithm = GN_DIRECT_L\nlocal = LN_BOBYQA\nmaxeval = 200\nxtol_rel = 1e-9\n"
                            "slice_points = 0\n"
                            "[check]\nx_tol_rel = 1e-4\nx_tol_abs = 1e-5\nf_tol_abs = 1e-8\n";
    char prob[512], dir[512], rep[600];
    tmp_file(prob, sizeof prob, "checked_set.ini", t1);
    eeh_study st;
    eeh_error err = {0};
    const char *sets[] = {"analytic.x=1.3"};
    ck_assert_msg(eeh_study_load(&st, prob, &err) == EEH_OK, "%s", err.msg);
    ck_assert_msg(eeh_study_set(&st, sets[0], &err) == EEH_OK, "%s", err.msg);
    eeh_study_result r;
    run_study(eeh_study_optimize, &st, "checked_set", &(eeh_study_options){.sets = sets, .n_sets = 1}, &r, dir);
    ck_assert_msg(fabs(r.best.x[0] + 0.7) < 1e-4, "y = %g", r.best.x[0]);
    eeh_study_result_destroy(&r);
    snprintf(rep, sizeof rep, "%s/report.json", dir);
    json_t *j = json_load_file(rep, 0, NULL);
    json_t *js = json_object_get(json_object_get(j, "problem"), "set");
    ck_assert_int_eq((int)json_array_size(js), 1);
    ck_assert_str_eq(json_string_value(json_array_get(js, 0)), "analytic.x=1.3");
    json_decref(j);
    char *out = NULL;
    eeh_status cs;
    int pass = run_check(rep, &out, &cs);
    ck_assert_msg(cs == EEH_OK && pass == 1, "%s", out);
    free(out);
    /* without the list the report's hash is not the file's: changed */
    char bad[600];
    snprintf(bad, sizeof bad, "%s/report_noset.json", dir);
    j = json_load_file(rep, 0, NULL);
    json_object_del(json_object_get(j, "problem"), "set");
    ck_assert_int_eq(json_dump_file(j, bad, JSON_INDENT(2) | JSON_REAL_PRECISION(17)), 0);
    json_decref(j);
    pass = run_check(bad, &out, &cs);
    ck_assert_msg(cs != EEH_OK && strstr(out, "changed") != NULL, "%s", out);
    free(out);
}
END_TEST

/* The problem hash covers the text of the named parameter set a problem
 * selects, so that editing src/params/sets/NAME.ini (and rebuilding) makes
 * its reports and journals "changed", like editing the file: the hash is
 * FNV-1a of the file's bytes continued over the set's text. */
START_TEST(hash_covers_the_parameter_set)
{
    static const char *t2 = "[problem]\nparameter_set = paper\n"
                            "[run]\nkind = analytic\n[variable analytic.x]\nlower = -3\nupper = 3\n"
                            "[objective]\nminimize = analytic_f\n";
    char prob[512];
    tmp_file(prob, sizeof prob, "hash_set.ini", t2);
    eeh_study st;
    eeh_error err = {0};
    ck_assert_msg(eeh_study_load(&st, prob, &err) == EEH_OK, "%s", err.msg);
    size_t len = 0;
    const char *set = eeh_parameter_set_text("paper", &len);
    ck_assert_ptr_nonnull(set);
    uint64_t bytes = eeh_fnv1a64(t2, strlen(t2), 0);
    ck_assert(st.problem_hash != bytes);
    ck_assert(st.problem_hash == eeh_fnv1a64(set, len, bytes));
}
END_TEST

/* ---- scan and pareto reports (issue 21 follow-up: every report kind is
 * checked). The analytic problem (shifted Rastrigin, closed form) on a 7 x 7
 * grid, and its front of analytic_f minimised against analytic_f maximised:
 * cheap, deterministic; the re-evaluation of a recorded design reproduces
 * its figures to the last bit, so the default [check] tolerances (f_tol_rel
 * = x_tol_rel = 1e-3) pass a fresh report and fail every tampering below,
 * which moves a figure by far more than 1e-3 relative. */
static const char *two_kinds = "[run]\nkind = analytic\n"
                               "[variable analytic.x]\nlower = -1\nupper = 1\n"
                               "[variable analytic.y]\nlower = -1\nupper = 1\n"
                               "[objective]\nminimize = analytic_f\n"
                               "[pareto]\nobjective2 = analytic_f\nsense = maximize\npoints = 5\n"
                               "[study]\nalgorithm = none\nlocal = LN_COBYLA\nlocal_maxeval = 200\n"
                               "[scan]\nmethod = grid\npoints = 7\n";

/* report src into dst with member KEY of design d (an object of the report)
 * set: "value" = objective.value, "objective2", or a variable's key in x */
static void tamper(const char *src, const char *dst, const char *design, int k, const char *key, double v)
{
    json_error_t je;
    json_t *j = json_load_file(src, 0, &je);
    ck_assert_ptr_nonnull(j);
    json_t *d = json_object_get(j, design);
    if (k >= 0) d = json_array_get(d, (size_t)k);
    ck_assert_ptr_nonnull(d);
    if (!strcmp(key, "value")) json_object_set_new(json_object_get(d, "objective"), "value", json_real(v));
    else if (!strcmp(key, "objective2")) json_object_set_new(d, key, json_real(v));
    else json_object_set_new(json_object_get(d, "x"), key, json_real(v));
    ck_assert_int_eq(json_dump_file(j, dst, JSON_INDENT(2) | JSON_REAL_PRECISION(17)), 0);
    json_decref(j);
}

/* the row of out that starts with "  WHAT " ends in FAIL */
static int row_fails(const char *out, const char *what)
{
    char pat[160];
    snprintf(pat, sizeof pat, "\n  %s ", what);
    const char *r = strstr(out, pat);
    if (!r) return 0;
    const char *nl = strchr(r + 1, '\n');
    return nl && nl - r > 4 && !strncmp(nl - 4, "FAIL", 4);
}

/* run kind on the problem file prob into EEH_TEST_TMP/out; dir (512 bytes)
 * receives that directory's path */
static void run_kind(char *dir, const char *prob, const char *out, study_kind_fn kind)
{
    eeh_study st;
    eeh_error err = {0};
    ck_assert_msg(eeh_study_load(&st, prob, &err) == EEH_OK, "%s", err.msg);
    eeh_study_result r;
    run_study(kind, &st, out, NULL, &r, dir);
    eeh_study_result_destroy(&r);
}

START_TEST(check_scan_report)
{
    char prob[512], dir[512], rep[600], bad[600];
    tmp_file(prob, sizeof prob, "scan_checked.ini", two_kinds);
    run_kind(dir, prob, "scan_checked", eeh_study_scan);
    snprintf(rep, sizeof rep, "%s/scan.json", dir);
    char *out;
    eeh_status s;
    ck_assert_msg(run_check(rep, &out, &s) == 1 && s == EEH_OK, "%s", out);
    /* the best (7 x 7 grid over [-1, 1]^2: (1/3, -2/3), nearest to the
     * minimum at (0.3, -0.7)) and 4 spread designs are re-run */
    ck_assert_msg(strstr(out, "re-ran 6 of the 49 designs"), "%s", out);
    free(out);

    /* the best's objective changed: its row fails */
    snprintf(bad, sizeof bad, "%s/tampered_f.json", dir);
    tamper(rep, bad, "best", -1, "value", 0.25);
    ck_assert_int_eq(run_check(bad, &out, &s), 0);
    ck_assert_int_eq(s, EEH_OK);
    ck_assert_msg(row_fails(out, "analytic_f"), "%s", out);
    free(out);

    /* the best moved off the grid: its variable's row fails */
    snprintf(bad, sizeof bad, "%s/tampered_x.json", dir);
    tamper(rep, bad, "best", -1, "analytic.x", 0.5);
    ck_assert_int_eq(run_check(bad, &out, &s), 0);
    ck_assert_msg(row_fails(out, "analytic.x"), "%s", out);
    ck_assert_msg(!row_fails(out, "analytic.y"), "%s", out);
    free(out);

    /* a worse design recorded as the best, consistently (grid design 1 =
     * (-1, -1) with its own objective): the best's rows pass, but a spread
     * design beats it, so the check fails on that row */
    snprintf(bad, sizeof bad, "%s/tampered_best.json", dir);
    tamper(rep, bad, "best", -1, "analytic.x", -1.0);
    tamper(bad, bad, "best", -1, "analytic.y", -1.0);
    double f1 = NAN; /* design 1's objective, as the scan recorded it in scan.csv (row 1) */
    {
        char csv[600], line[512];
        snprintf(csv, sizeof csv, "%s/scan.csv", dir);
        FILE *f = fopen(csv, "r");
        ck_assert_ptr_nonnull(f);
        ck_assert_ptr_nonnull(fgets(line, sizeof line, f)); /* header */
        ck_assert_ptr_nonnull(fgets(line, sizeof line, f));
        fclose(f);
        double x, y;
        ck_assert_int_eq(sscanf(line, "ok,%lf,%lf,%lf", &x, &y, &f1), 3);
        ck_assert(x == -1.0 && y == -1.0);
    }
    tamper(bad, bad, "best", -1, "value", f1);
    ck_assert_int_eq(run_check(bad, &out, &s), 0);
    ck_assert_msg(!row_fails(out, "analytic_f"), "%s", out);
    ck_assert_msg(row_fails(out, "design 13: analytic_f"), "%s", out);
    free(out);
}
END_TEST

START_TEST(check_pareto_report)
{
    char prob[512], dir[512], rep[600], bad[600];
    tmp_file(prob, sizeof prob, "pareto_checked.ini", two_kinds);
    run_kind(dir, prob, "pareto_checked", eeh_study_pareto);
    snprintf(rep, sizeof rep, "%s/pareto.json", dir);
    char *out;
    eeh_status s;
    ck_assert_msg(run_check(rep, &out, &s) == 1 && s == EEH_OK, "%s", out);
    ck_assert_msg(strstr(out, "re-ran the 5 points of the front"), "%s", out);
    free(out);

    /* a point's second objective changed: its row fails, the others pass */
    snprintf(bad, sizeof bad, "%s/tampered_f2.json", dir);
    tamper(rep, bad, "front", 2, "objective2", 1e3);
    ck_assert_int_eq(run_check(bad, &out, &s), 0);
    ck_assert_int_eq(s, EEH_OK);
    ck_assert_msg(row_fails(out, "front[2] analytic_f (objective2)"), "%s", out);
    ck_assert_msg(!row_fails(out, "front[2] analytic_f"), "%s", out);
    ck_assert_msg(!row_fails(out, "front[1] analytic_f (objective2)"), "%s", out);
    free(out);

    /* a point's design moved: its objective's row fails */
    snprintf(bad, sizeof bad, "%s/tampered_x.json", dir);
    tamper(rep, bad, "front", 1, "analytic.y", 0.9);
    ck_assert_int_eq(run_check(bad, &out, &s), 0);
    ck_assert_msg(row_fails(out, "front[1] analytic_f"), "%s", out);
    free(out);

    /* an empty front: nothing to check, an input error (not a pass) */
    json_error_t je;
    json_t *j = json_load_file(rep, 0, &je);
    json_object_set_new(j, "front", json_array());
    snprintf(bad, sizeof bad, "%s/empty.json", dir);
    ck_assert_int_eq(json_dump_file(j, bad, 0), 0);
    json_decref(j);
    ck_assert_int_eq(run_check(bad, &out, &s), 0);
    ck_assert_int_eq(s, EEH_E_INPUT);
    ck_assert_msg(strstr(out, "front is empty"), "%s", out);
    free(out);
}
END_TEST

int main(void)
{
    Suite *s = suite_create("study_check");
    TCase *tc = tcase_create("core");
    tcase_add_test(tc, check_fresh_and_doctored);
    tcase_add_test(tc, check_from_anywhere);
    tcase_add_test(tc, check_older_report_layout);
    tcase_add_test(tc, check_damaged_reports_are_input_errors);
    tcase_add_test(tc, check_reapplies_the_set_list);
    tcase_add_test(tc, hash_covers_the_parameter_set);
    tcase_add_test(tc, check_scan_report);
    tcase_add_test(tc, check_pareto_report);
    suite_add_tcase(s, tc);
    SRunner *sr = srunner_create(s);
    srunner_run_all(sr, CK_NORMAL);
    int failed = srunner_ntests_failed(sr);
    srunner_free(sr);
    return failed ? 1 : 0;
}
