/* test_harden_inputs.c: study input that used to be accepted and silently
 * mean something else (issue 20, items 4, 5, 6 and 19): a " ;" inside a
 * list, an alias past the design-variable guard, scenario weights that
 * overflow or underflow, a figure no design can produce.
 *
 * References: the expected scenario counts and weights are the problem
 * text's own arithmetic (a 3 x 2 grid is 6 points; two equal weights
 * normalise to 1/2 each, exactly in binary floating point). */
#include <float.h>
#include <math.h>

#include "study/core/scenario.h"
#include "study_test.h"
#include "testutil.h"

/* Load a calibration expecting an error; returns the message (one line). */
static const char *cal_error(const char *name, const char *text, eeh_error *err)
{
    char path[512];
    tmp_file(path, sizeof path, name, text);
    eeh_calibration *c = NULL;
    memset(err, 0, sizeof *err);
    ck_assert_msg(eeh_calibration_create(&c, path, err) == EEH_E_INPUT, "%s: accepted", name);
    ck_assert_msg(strchr(err->msg, '\n') == NULL, "not one line: %s", err->msg);
    return err->msg;
}

#define VX "[run]\nkind = analytic\n[variable analytic.x]\nlower = 0\nupper = 1\n[objective]\nminimize = analytic_q\n"

/* ---- item 4: a space before ';' in a list is not a comment ---- */

START_TEST(blank_before_semicolon_keeps_the_list)
{
    eeh_study st;
    /* the case: 3 speeds x 2 seeds = 6, not the 3 the INI rule " ;" = comment gave */
    load_text(&st, "vary_blank.ini",
              VX "[scenarios]\nvary = vehicle.speed: 69.44 83.33 97.22 ; irregularity.seed: 2 3\n");
    ck_assert_uint_eq(st.n_scen, 6);
    ck_assert_uint_eq(st.n_vary, 2);
    ck_assert_str_eq(st.scen[1].set, "vehicle.speed=69.44, irregularity.seed=3");
    /* blanks on both sides, a tab, and a '#' comment after the list */
    load_text(&st, "vary_tab.ini",
              VX "[scenarios]\nvary = vehicle.speed: 60 70\t;\tanalytic.s: 1 2 3   # a comment\n"
                 "weights = vehicle.speed: 1 3 ; analytic.s: 1 1 2\n");
    ck_assert_uint_eq(st.n_scen, 6);
    /* g6 = speed 70, s 3: weight 3 x 2 */
    ck_assert_double_eq(st.scen[5].weight, 6);
    ck_assert_str_eq(st.scen[5].set, "vehicle.speed=70, analytic.s=3");
    /* a ';' comment still works on every other line, also in a study section */
    load_text(&st, "other_comments.ini",
              VX "[scenarios] ; grid\nvary = analytic.s: 1 2\nnominal = no ; only the scenarios\n");
    ck_assert_int_eq(st.nominal, 0);
    ck_assert_uint_eq(st.n_scen, 2);
}
END_TEST

START_TEST(blank_before_semicolon_in_set_refused)
{
    eeh_error err;
    /* set = is a ','-list: " ; fast" is part of the value (the blank before
     * ';' dropped) and refused with its line, not dropped */
    const char *msg = load_error("set_semicolon.ini", VX "[scenario a]\nset = vehicle.speed=70 ; fast\n", &err);
    ck_assert_msg(strstr(msg, "set_semicolon.ini:9: [scenario a] set = 'vehicle.speed=70; fast'"), "%s", msg);
    /* the same through a target (calibrate) */
    msg = cal_error("target_semicolon.ini",
                     "[run]\nkind = analytic\n[variable analytic.x]\nlower = 0\nupper = 1\n"
                     "[target t]\nfigure = analytic_f\nvalue = 1\nset = analytic.y=1 ; analytic.s=2\n",
                     &err);
    ck_assert_msg(strstr(msg, "target_semicolon.ini:9:") && strstr(msg, "analytic.y=1; analytic.s=2"), "%s", msg);
    /* the model's list key: "0 ; 0.6" was the one harvester "0" */
    msg = load_error("positions_semicolon.ini", VX "[eeh]\npositions = 0 ; 0.6\n", &err);
    ck_assert_msg(strstr(msg, "positions_semicolon.ini:9: key 'eeh.positions' = '0; 0.6'"), "%s", msg);
    eeh_study st;
    load_text(&st, "positions_hash.ini", VX "[eeh]\npositions = 0, 0.6   # two harvesters\n");
    ck_assert_str_eq(st.base.eeh_positions, "0, 0.6");
}
END_TEST

/* ---- item 5: an alias is its key in every guard ---- */

#define VSPEED "[variable vehicle.speed]\nlower = 60\nupper = 90\n[objective]\nmaximize = paf\n"

START_TEST(alias_past_variable_guard)
{
    eeh_error err;
    const char *msg;
    msg = load_error("alias_scen.ini", VSPEED "[scenario a]\nset = vehicle.speed_kmh=250\n", &err);
    ck_assert_msg(strstr(msg, "alias_scen.ini:7: [scenario a] set") && strstr(msg, "design variable"), "%s", msg);
    msg = load_error("alias_vary.ini", VSPEED "[scenarios]\nvary = vehicle.speed_kmh: 200 250\n", &err);
    ck_assert_msg(strstr(msg, "alias_vary.ini:7: [scenarios] vary") && strstr(msg, "design variable"), "%s", msg);
    /* the variable given by its alias, the scenario by the key */
    msg = load_error("alias_var.ini",
                     "[variable vehicle.speed_kmh]\nlower = 200\nupper = 300\n[objective]\nmaximize = paf\n"
                     "[scenario a]\nset = vehicle.speed=70\n",
                     &err);
    ck_assert_msg(strstr(msg, "alias_var.ini:7:") && strstr(msg, "design variable"), "%s", msg);
    /* one parameter, two [variable] sections */
    msg = load_error("alias_twice.ini",
                     VSPEED "[variable vehicle.speed_kmh]\nlower = 200\nupper = 300\n", &err);
    ck_assert_msg(strstr(msg, "alias_twice.ini:7: [variable vehicle.speed_kmh]") &&
                      strstr(msg, "[variable vehicle.speed] at line 2"),
                  "%s", msg);
    /* a key and its alias in one list */
    msg = load_error("alias_set_twice.ini", VX "[scenario a]\nset = vehicle.speed=70, vehicle.speed_kmh=250\n", &err);
    ck_assert_msg(strstr(msg, ":9: [scenario a] set") && strstr(msg, "given twice"), "%s", msg);
    msg = load_error("alias_vary_twice.ini", VX "[scenarios]\nvary = vehicle.speed: 60 70; vehicle.speed_kmh: 200\n",
                     &err);
    ck_assert_msg(strstr(msg, ":9: [scenarios] vary") && strstr(msg, "listed twice"), "%s", msg);
    /* a calibration target: set = and argmax = on the alias of a variable */
    const char *cal = "[variable vehicle.speed]\nlower = 60\nupper = 90\n[target t]\nfigure = paf\nvalue = 10\n";
    char text[1024];
    snprintf(text, sizeof text, "%sset = vehicle.speed_kmh=250\n", cal);
    msg = cal_error("alias_target_set.ini", text, &err);
    ck_assert_msg(strstr(msg, "alias_target_set.ini:") && strstr(msg, "calibration variable"), "%s", msg);
    snprintf(text, sizeof text, "%sargmax = vehicle.speed_kmh\nlower = 200\nupper = 300\n", cal);
    msg = cal_error("alias_target_argmax.ini", text, &err);
    ck_assert_msg(strstr(msg, "alias_target_argmax.ini:7:") && strstr(msg, "calibration variable"), "%s", msg);
    /* the registry's own answer */
    ck_assert(eeh_param_same("vehicle.speed_kmh", "vehicle.speed"));
    ck_assert(eeh_param_same("vehicle.speed", "vehicle.speed"));
    ck_assert(!eeh_param_same("vehicle.speed", "vehicle.cars"));
    ck_assert(!eeh_param_same("vehicle.nope", "vehicle.nope"));
}
END_TEST

/* ---- item 6: weights normalised without overflow or underflow ---- */

START_TEST(weights_extreme)
{
    eeh_study st;
    double w[EEH_STUDY_MAX_SCENARIOS];
    /* 1e308 + 1e308 overflows a plain sum: the normalised weights were 0 */
    load_text(&st, "w_big.ini",
              VX "[scenario a]\nset = analytic.s=1\nweight = 1e308\n[scenario b]\nset = analytic.s=3\nweight = 1e308\n");
    study_scen_weights(&st, w);
    ck_assert_double_eq(w[0], 0.5);
    ck_assert_double_eq(w[1], 0.5);
    /* and the mean over the scenarios is the mean, not 0: (1 + 3) / 2 */
    eeh_summary per[2], red;
    eeh_summary_clear(&per[0]), eeh_summary_clear(&per[1]);
    per[0].analytic_q = 1, per[1].analytic_q = 3;
    st.aggregate = EEH_AGG_MEAN;
    study_scen_reduce(&st, per, &red);
    ck_assert_double_eq(red.analytic_q, 2);
    /* the smallest positive doubles, and a subnormal against a normal weight */
    load_text(&st, "w_small.ini",
              VX "[scenarios]\nvary = analytic.s: 1 2 3\nweights = analytic.s: 1e-300 1e-300 2e-300\n");
    study_scen_weights(&st, w);
    ck_assert_double_eq(w[0], 0.25);
    ck_assert_double_eq(w[2], 0.5);
    /* a grid point's product weight beyond the doubles: refused up front (it was 0: every design failed) */
    eeh_error err;
    const char *msg = load_error("w_product.ini",
                                 VX "[scenarios]\nvary = analytic.s: 1 2; vehicle.speed: 60 70\n"
                                    "weights = analytic.s: 1e-200 1e-200; vehicle.speed: 1e-200 1e-200\n",
                                 &err);
    ck_assert_msg(strstr(msg, "w_product.ini:10: [scenarios] weights") && strstr(msg, "grid point g1") &&
                      strstr(msg, "scale each list"),
                  "%s", msg);
    msg = load_error("w_product_big.ini",
                     VX "[scenarios]\nvary = analytic.s: 1 2; vehicle.speed: 60 70\n"
                        "weights = analytic.s: 1e200 1; vehicle.speed: 1e200 1\n",
                     &err);
    ck_assert_msg(strstr(msg, "grid point g1") && strstr(msg, "is inf"), "%s", msg);
    /* trains split by the normalised weights: 100 trains, weights 1e308 and 3e307 */
    load_text(&st, "w_trains.ini",
              VX "[scenario a]\nset = analytic.s=1\nweight = 1e308\n[scenario b]\nset = analytic.s=3\nweight = 2.5e307\n"
                 "[traffic]\ntrains_per_day = 100\n");
    ck_assert_double_eq_tol(st.scen[0].trains_per_day, 80, 1e-12);
    ck_assert_double_eq_tol(st.scen[1].trains_per_day, 20, 1e-12);
}
END_TEST

/* ---- item 19: one strict number parser ---- */

START_TEST(strict_numbers)
{
    double v = -1;
    const char *end = NULL;
    /* accepted, with the value strtod gives the same decimal text */
    ck_assert(eeh_parse_number(" 1.5e3 ", &v, NULL) && v == 1500);
    ck_assert(eeh_parse_number(".5", &v, NULL) && v == 0.5);
    ck_assert(eeh_parse_number("5.", &v, NULL) && v == 5);
    ck_assert(eeh_parse_number("-0", &v, NULL) && v == 0);
    ck_assert(eeh_parse_number("+3E-2", &v, NULL) && v == 0.03);
    ck_assert(eeh_parse_number("2.2250738585072014e-308", &v, NULL) && v == DBL_MIN);
    ck_assert(eeh_parse_number("1, 2", &v, &end) && v == 1 && !strcmp(end, ", 2")); /* a list's first value */
    /* refused: strtod would read 16, 0, inf, nan, 1e-310 (subnormal), ... */
    const char *bad[] = {"0x10", "0X1p3", "1e-400", "1e-310", "1e999", "-1e999", "inf", "nan", "infinity", "", " ",
                         "1e", "e5", ".", "+", "1.5.2", "12abc", "1 2", "--1", "1e+"};
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++)
        ck_assert_msg(!eeh_parse_number(bad[i], &v, NULL), "'%s' accepted (%g)", bad[i], v);
    /* and through the registry: eeh.count = 0x10 was 16, eeh.pitch = 1e-400 was 0 */
    eeh_params p;
    eeh_params_default(&p);
    eeh_error err = {0};
    ck_assert_int_eq(eeh_params_set(&p, "eeh.count", "0x10", &err), EEH_E_INPUT);
    ck_assert_msg(strstr(err.msg, "no hexadecimal"), "%s", err.msg);
    ck_assert_int_eq(eeh_params_set(&p, "eeh.pitch", "1e-400", &err), EEH_E_INPUT);
    ck_assert_msg(strstr(err.msg, "below the range of double-precision numbers"), "%s", err.msg);
    ck_assert_int_eq(eeh_params_set(&p, "eeh.positions", "0, 0x10", &err), EEH_E_INPUT);
    ck_assert_int_eq(p.eeh_count, 1);
    ck_assert_double_eq(p.eeh_pitch, 0);
    /* a study setting and a weight */
    const char *msg = load_error("num_hex.ini", VX "[study]\nmaxeval = 0x10\n", &err);
    ck_assert_msg(strstr(msg, "num_hex.ini:9:") && strstr(msg, "not a number"), "%s", msg);
    msg = load_error("w_hex.ini", VX "[scenario a]\nset = analytic.s=1\nweight = 0x10\n", &err);
    ck_assert_msg(strstr(msg, "w_hex.ini:10:"), "%s", msg);
}
END_TEST

int main(void)
{
    Suite *s = suite_create("harden_inputs");
    TCase *tc = tcase_create("core");
    tcase_add_test(tc, blank_before_semicolon_keeps_the_list);
    tcase_add_test(tc, blank_before_semicolon_in_set_refused);
    tcase_add_test(tc, alias_past_variable_guard);
    tcase_add_test(tc, weights_extreme);
    tcase_add_test(tc, strict_numbers);
    suite_add_tcase(s, tc);
    return eeht_run_suite(s);
}
