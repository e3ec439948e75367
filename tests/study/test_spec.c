/* test_spec.c: bad study sections each get one line naming FILE:LINE, the
 * section and key, and what is allowed; good ones validate. */
#include "study_test.h"
#include "study/core/internal.h"

typedef struct bad_case {
    const char *name, *text;
    const char *want[3]; /* substrings the message must contain */
} bad_case;

#define OBJ "[objective]\nminimize = analytic_f\n"
#define VX "[variable analytic.x]\nlower = -1\nupper = 1\n"

static const bad_case cases[] = {
    {"unknown_study_key", VX OBJ "[study]\nalgoritm = GN_DIRECT_L\n", {":7: [study] algoritm", "unknown key", "allowed algorithm"}},
    {"lower_gt_upper", "[variable analytic.x]\nlower = 2\nupper = 1\n" OBJ, {":2: [variable analytic.x]", "allowed lower < upper", NULL}},
    {"nonfinite_bound", "[variable analytic.x]\nlower = -inf\nupper = 1\n" OBJ, {":2: [variable analytic.x] lower = '-inf'", "finite", NULL}},
    {"nan_bound", "[variable analytic.x]\nlower = 0\nupper = nan\n" OBJ, {":3: [variable analytic.x] upper = 'nan'", "finite", NULL}},
    {"enum_variable", "[variable solver.integrator]\nlower = 0\nupper = 1\n" OBJ, {":2: [variable solver.integrator]", "not a number", "real or integer key"}},
    {"path_variable", "[variable irregularity.file]\nlower = 0\nupper = 1\n" OBJ, {":2: [variable irregularity.file]", "file path", NULL}},
    {"unknown_variable", "[variable lever.stiffness]\nlower = 0\nupper = 1\n" OBJ, {":2: [variable lever.stiffness]", "unknown key", "eeh keys"}},
    {"outside_key_range", "[variable vehicle.speed]\nlower = -5\nupper = 50\n" OBJ, {":2: [variable vehicle.speed]", "outside the key's range", "150"}},
    {"missing_objective", VX, {"missing objective", "maximize = FIGURE", NULL}},
    {"unknown_figure", VX "[objective]\nmaximize = pafff\n", {":5: [objective] maximize = 'pafff'", "unknown summary figure", NULL}},
    {"unknown_algorithm", VX OBJ "[study]\nalgorithm = GN_FOO\n", {":7: [study] algorithm = 'GN_FOO'", "unknown algorithm", "GN_DIRECT_L"}},
    {"not_compiled_stogo", VX OBJ "[study]\nalgorithm = GD_STOGO\n", {":7: [study] algorithm = 'GD_STOGO'", "not compiled", NULL}},
    {"not_compiled_ags", VX OBJ "[study]\nalgorithm = GN_AGS\n", {":7: [study] algorithm = 'GN_AGS'", "not compiled", NULL}},
    {"local_as_global", VX OBJ "[study]\nalgorithm = LN_BOBYQA\n", {":7: [study] algorithm = 'LN_BOBYQA'", "not a global", NULL}},
    {"gradient_local", VX OBJ "[study]\nlocal = LD_MMA\n", {":7: [study] local = 'LD_MMA'", "not a local", NULL}},
    {"mlsl_without_local", VX OBJ "[study]\nalgorithm = GN_MLSL_LDS\nlocal = none\n", {":7: [study] algorithm", "MLSL needs a local", NULL}},
    {"log_nonpositive", "[variable analytic.x]\nlower = 0\nupper = 1\nscale = log\n" OBJ, {":4: [variable analytic.x] scale = log", "lower > 0", NULL}},
    {"bad_scale", "[variable analytic.x]\nlower = 0\nupper = 1\nscale = cubic\n" OBJ, {":4: [variable analytic.x] scale = 'cubic'", "linear or log", NULL}},
    {"initial_outside", "[variable analytic.x]\nlower = 0\nupper = 1\ninitial = 3\n" OBJ, {":4: [variable analytic.x] initial = 3", "allowed [0, 1]", NULL}},
    {"missing_upper", "[variable analytic.x]\nlower = 0\n" OBJ, {":2: [variable analytic.x]", "lower and upper", NULL}},
    {"two_objectives", VX OBJ "maximize = paf\n", {":6: [objective] maximize", "one objective only", NULL}},
    {"constraint_no_limit", VX OBJ "[constraint stroke]\nmax = abc\n", {":7: [constraint stroke] max = 'abc'", "not a number", NULL}},
    {"constraint_min_gt_max", VX OBJ "[constraint stroke]\nmin = 2\nmax = 1\n", {"[constraint stroke] min = 2, max = 1", "min <= max", NULL}},
    {"constraint_bad_figure", VX OBJ "[constraint strok]\nmax = 1\n", {":7: [constraint strok]", "unknown summary figure", NULL}},
    {"duplicate_key", "[variable analytic.x]\nlower = 0\nlower = 1\nupper = 2\n" OBJ, {":3: key 'lower' in [variable analytic.x]", "given twice", NULL}},
    {"bad_maxeval", VX OBJ "[study]\nmaxeval = 2.5\n", {":7: [study] maxeval = '2.5'", "integer", NULL}},
    {"bad_scan_method", VX OBJ "[scan]\nmethod = sobol\n", {":7: [scan] method = 'sobol'", "grid or lhs", NULL}},
    {"bad_scan_reference", VX OBJ "[scan]\nreference = lots\n", {":7: [scan] reference = 'lots'", "not a number", NULL}},
    {"inf_scan_reference", VX OBJ "[scan]\nreference = inf\n", {":7: [scan] reference = 'inf'", "finite", NULL}},
    {"scan_label_without_line", VX OBJ "[scan]\nreference_label = rigid\n", {":7: [scan] reference_label = 'rigid'", "reference = VALUE", NULL}},
    {"int_key_fraction_step", "[variable lever.elements]\nlower = 4\nupper = 40\nstep = 1.5\n" OBJ, {":4: [variable lever.elements]", "integer", NULL}},
    {"unknown_section", VX OBJ "[studdy]\nalgorithm = GN_DIRECT_L\n", {":6:", "studdy", "unknown"}},
};

START_TEST(bad_sections_are_refused)
{
    const bad_case *c = &cases[_i];
    char name[96];
    snprintf(name, sizeof name, "bad_%s.ini", c->name);
    eeh_error err;
    const char *msg = load_error(name, c->text, &err);
    ck_assert_msg(strstr(msg, name) != NULL, "%s: message does not name the file: %s", c->name, msg);
    for (int k = 0; k < 3 && c->want[k]; k++)
        ck_assert_msg(strstr(msg, c->want[k]) != NULL, "%s: want '%s' in: %s", c->name, c->want[k], msg);
}
END_TEST

START_TEST(good_study_validates)
{
    eeh_study st;
    load_text(&st, "good.ini",
              "[harvester]\nCl = 100\n"
              "[variable lever.EI]\nlower = 1e2\nupper = 1e5\nscale = log\n"
              "[variable harvester.Cl]\nlower = 1\nupper = 1e4\nscale = log\ninitial = 100\n"
              "[variable lever.elements]\nlower = 4\nupper = 40\nstep = 2\n"
              "[objective]\nmaximize = paf\n"
              "[constraint stroke]\nmax = 0.02\n"
              "[constraint force_increase]\nmax = 0.05\nmin = -1\n"
              "[study]\nalgorithm = GN_ISRES\nlocal = LN_COBYLA\nmaxeval = 100\nseed = 5\nstarts = 3\n"
              "[scan]\nmethod = lhs\nsamples = 20\nreference = 100\nreference_label = rigid lever r_l^2 = 100\n"
              "[pareto]\nobjective2 = force_increase\nsense = minimize\n"
              "[check]\nx_tol_rel = 1e-3\nexpected.lever.EI = 1.29e4\n");
    ck_assert_int_eq(st.n_var, 3);
    ck_assert(st.var[0].log_scale && st.var[1].log_scale);
    ck_assert_double_eq(st.var[1].initial, 100);
    ck_assert_double_eq(st.var[2].step, 2);
    ck_assert(st.maximize);
    ck_assert_str_eq(st.objective, "paf");
    ck_assert_int_eq(st.n_con, 2);
    ck_assert(st.con[1].has_min && st.con[1].has_max);
    ck_assert_int_eq(st.starts, 3);
    ck_assert(st.has_scan_ref);
    ck_assert_double_eq(st.scan_ref, 100);
    ck_assert_str_eq(st.scan_ref_label, "rigid lever r_l^2 = 100");
    ck_assert(st.has_expected_x[0]);
    ck_assert_double_eq(st.expected_x[0], 1.29e4);
    /* log mapping: u = 0.5 is the geometric midpoint */
    ck_assert_double_eq_tol(study_u_to_x(&st.var[0], 0.5), sqrt(1e2 * 1e5), 1e-6);
}
END_TEST

int main(void)
{
    Suite *s = suite_create("study_spec");
    TCase *tc = tcase_create("core");
    tcase_add_loop_test(tc, bad_sections_are_refused, 0, (int)(sizeof cases / sizeof cases[0]));
    tcase_add_test(tc, good_study_validates);
    suite_add_tcase(s, tc);
    SRunner *sr = srunner_create(s);
    srunner_run_all(sr, CK_NORMAL);
    int failed = srunner_ntests_failed(sr);
    srunner_free(sr);
    return failed ? 1 : 0;
}
