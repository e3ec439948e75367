/* test_sliding.c: the sliding rail (track.rail = sliding, solve/window.h)
 * against the full rail on a run 8x the default travel time (3.11 s, the
 * train ~230 m past the observation point at the end), track only.
 *
 * Reference: the same problem on the full rail (every bay from start to end
 * of the travel). The window figures (the car crossing the observation
 * point) must agree within 0.1 % of P0 in force (max and min), 0.5 % in rail
 * velocity rms (issue 10) and 0.1 % in rail acceleration rms; measured
 * 4e-8 / 1.5e-7 of P0, 1.6e-9, 6.7e-5 at end_margin = 18 m (the margin the
 * docs ask for acceleration figures; at 6 m the clamps' releases show in the
 * acceleration rms, +90 %, though force and velocity still agree to 1e-5).
 * The cut ends are negligible: doubling the window's margin (36 m) moves
 * the same figures by 4e-7 of P0, 1e-9 and 5e-5. */
#include "testutil.h"

static void run(const char *rail, const char *margin, eeh_summary *s)
{
    eeh_params p;
    eeh_params_default(&p);
    SET(&p, "eeh.mount", "none");
    SET(&p, "solver.duration", "3.1104"); /* 8 x the default travel time 0.3888 s */
    SET(&p, "irregularity.components", "2048"); /* enough for the 316-352 m rail */
    SET(&p, "track.rail", rail);
    SET(&p, "track.end_margin", margin);
    eeh_error err = {0};
    ck_assert_msg(eeh_run(&p, NULL, s, &err) == EEH_OK, "%s rail: %s", rail, err.msg);
}

static void compare(const char *what, const eeh_summary *a, const eeh_summary *b)
{
    double P0 = a->static_wheel_load;
    double dmax = fabs(b->force_max - a->force_max) / P0, dmin = fabs(b->force_min - a->force_min) / P0;
    double dv = fabs(b->rail_vel_rms / a->rail_vel_rms - 1), da = fabs(b->rail_acc_rms / a->rail_acc_rms - 1);
    printf("%s: force max %.2e, min %.2e of P0; rail v rms %.2e, a rms %.2e\n", what, dmax, dmin, dv, da);
    ck_assert_msg(dmax <= 1e-3 && dmin <= 1e-3, "%s: force off by %g / %g of P0", what, dmax, dmin);
    ck_assert_msg(dv <= 5e-3, "%s: rail velocity rms off by %g", what, dv);
    ck_assert_msg(da <= 1e-3, "%s: rail acceleration rms off by %g", what, da);
}

START_TEST(sliding_matches_full_rail)
{
    eeh_summary full, sl, sl2;
    run("full", "18", &full);
    run("sliding", "18", &sl);
    run("sliding", "36", &sl2);
    ck_assert(sl.steps == full.steps && sl.window_end == full.window_end);
    compare("sliding vs full rail", &full, &sl);
    compare("sliding, margin 36 m vs 18 m", &sl, &sl2);
}
END_TEST

int main(void)
{
    Suite *s = suite_create("sliding");
    TCase *tc = tcase_create("rail");
    tcase_set_timeout(tc, 600);
    tcase_add_test(tc, sliding_matches_full_rail);
    suite_add_tcase(s, tc);
    return eeht_run_suite(s);
}
