/* test_sliding.c: the sliding rail (solve/window.h) against the full rail,
 * on the default slab track and on the ballasted TTB-2D track
 * (bench/ttb2d_case.ini), at the default duration (1x) and a longer run,
 * track only; the wake and front lengths from the track's wave decay; the
 * choice of track.rail = auto.
 *
 * Tolerances (window figures of the sliding rail against the full rail):
 *   force max and min: 0.1 % of P0 (issue 10),
 *   rail velocity rms: 0.5 % (issue 10),
 *   rail acceleration rms: 0.1 % (ours: the figure most sensitive to the
 *   cut, as the waves the cut radiates are high-frequency ones; the 18 m of
 *   wake used before the decay lengths missed it by 1.1 % on the ballasted
 *   case, so this tolerance fails there).
 * Measured (docs/verification.md), force max / min of P0, v rms, a rms:
 * slab 1x 4.1e-8 / 1.4e-7, 9.0e-10, 6.3e-6; slab 8x 1.9e-8 / 1.3e-7,
 * 7.7e-10, 4.2e-6; ballasted 1x 7.2e-8 / 1.1e-7, 1.5e-8, 4.0e-5; the
 * TTB-2D case 3.3e-9 / 1.5e-8, 3.2e-9, 6.7e-5 (1.1e-2 in a rms with the
 * former constant 18 m of wake).
 * The reference's own ends: the full rail with end_margin m and 2m gives the
 * same figures within the same tolerances (its ends' reflections are
 * negligible), on both tracks: slab 6 -> 12 m 1.2e-7 of P0, 6.4e-10,
 * 1.5e-4; ballasted 24.9 -> 49.8 m 6.3e-7 of P0, 8.6e-10, 1.1e-6. */
#include <complex.h>

#include "model/support.h"
#include "solve/window.h"
#include "testutil.h"

#undef I /* <complex.h>'s; the imaginary unit is _Complex_I below */

/* the ballasted track of bench/ttb2d_case.ini (Zhai, Wang & Lin 2004) */
static void ballasted(eeh_params *p)
{
    SET(p, "track.layers", "3");
    SET(p, "track.pad_k", "6.5e7");
    SET(p, "track.pad_c", "7.5e4");
    SET(p, "track.mass1", "125.5");
    SET(p, "track.k2", "1.3775e8");
    SET(p, "track.c2", "5.88e4");
    SET(p, "track.mass2", "531.4");
    SET(p, "track.k3", "7.75e7");
    SET(p, "track.c3", "3.115e4");
    SET(p, "track.elements_per_bay", "8");
}

/* track only; duration NULL = the default (the travel, 0.3888 s) */
static void run(int ballast, const char *duration, const char *rail, const char *margin, eeh_summary *s)
{
    eeh_params p;
    eeh_params_default(&p);
    SET(&p, "eeh.mount", "none");
    SET(&p, "irregularity.components", "2048"); /* enough for the longest rail here */
    if (ballast) ballasted(&p);
    if (duration) SET(&p, "solver.duration", duration);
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
    double dam = fabs(b->rail_acc_max / a->rail_acc_max - 1);
    printf("%s: force max %.2e, min %.2e of P0; rail v rms %.2e, a rms %.2e (a max %.2e)\n", what, dmax, dmin, dv, da,
           dam);
    ck_assert(a->steps == b->steps && a->window_end == b->window_end);
    ck_assert_msg(dmax <= 1e-3 && dmin <= 1e-3, "%s: force off by %g / %g of P0", what, dmax, dmin);
    ck_assert_msg(dv <= 5e-3, "%s: rail velocity rms off by %g", what, dv);
    ck_assert_msg(da <= 1e-3, "%s: rail acceleration rms off by %g", what, da);
}

/* slab: 1x and 8x the default travel time (3.11 s, the train ~230 m past
 * the observation point at the end); the full rail's ends at 6 and 12 m */
START_TEST(slab_sliding_matches_full_rail)
{
    eeh_summary full, sl, full2;
    run(0, NULL, "full", "6", &full);
    run(0, NULL, "sliding", "6", &sl);
    compare("slab 1x, sliding vs full rail", &full, &sl);
    run(0, "3.1104", "full", "6", &full);
    run(0, "3.1104", "sliding", "6", &sl);
    run(0, "3.1104", "full", "12", &full2);
    compare("slab 8x, sliding vs full rail", &full, &sl);
    compare("slab 8x, full rail end_margin 12 m vs 6 m", &full, &full2);
}
END_TEST

/* ballasted: 1x and TTB-2D's case (1.0584 s, end_margin 24.9 m); the full
 * rail's ends at 24.9 and 49.8 m */
START_TEST(ballasted_sliding_matches_full_rail)
{
    eeh_summary full, sl, full2;
    run(1, NULL, "full", "6", &full);
    run(1, NULL, "sliding", "6", &sl);
    compare("ballasted 1x, sliding vs full rail", &full, &sl);
    run(1, "1.0584", "full", "24.9", &full);
    run(1, "1.0584", "sliding", "24.9", &sl);
    run(1, "1.0584", "full", "49.8", &full2);
    compare("ballasted TTB-2D case, sliding vs full rail", &full, &sl);
    compare("ballasted TTB-2D case, full rail end_margin 49.8 m vs 24.9 m", &full, &full2);
}
END_TEST

/* The support chain's dynamic stiffness against its closed forms, and the
 * decay the lengths come from: at w -> 0 the free wave is the static
 * deflection's, decay rate (k_f / (4 EI))^(1/4) (Winkler; Timoshenko), and
 * on an undamped track the propagating waves do not decay: no finite
 * wake. */
START_TEST(decay_lengths)
{
    eeh_params p;
    eeh_params_default(&p);
    eeh_support sup;
    eeh_support_get(&p, &sup);
    double w = 2 * EEHT_PI * 150.0;
    double complex kp = p.pad_k + _Complex_I * w * p.pad_c, kb = p.k2 + _Complex_I * w * p.c2 - p.mass1 * w * w;
    double complex want = kp * kb / (kp + kb), got = eeh_support_dynamic_stiffness(&sup, w);
    ck_assert_msg(cabs(got - want) <= 1e-12 * cabs(want), "2 layers at 150 Hz: %g%+gi vs %g%+gi", creal(got),
                  cimag(got), creal(want), cimag(want));
    double k0 = creal(eeh_support_dynamic_stiffness(&sup, 0.0));
    ck_assert_msg(fabs(k0 * eeh_support_flexibility(&sup) - 1) <= 1e-12, "static: %g", k0);

    /* lengths: the default slab track and the ballasted one at 300 km/h */
    double wake, front, bw, bf;
    eeh_window_lengths(&p, p.speed, &wake, &front);
    eeh_params b = p;
    ballasted(&b);
    eeh_window_lengths(&b, b.speed, &bw, &bf);
    printf("decay lengths: slab wake %.2f m, front %.2f m; ballasted wake %.2f m, front %.2f m\n", wake, front, bw, bf);
    /* the ballasted track's resonance on the ballast (~58 Hz, its waves
     * slower than the train's wake) makes its wake the longer */
    ck_assert(isfinite(wake) && isfinite(front) && bw > wake);
    /* standing load: mu = Delta, and the slowest free wave at the band's
     * bottom is no slower than the static one: the lengths are at most
     * ln(1/tail) / beta at v = 0 */
    double w0, f0;
    eeh_window_lengths(&p, 0.0, &w0, &f0);
    double beta = pow(k0 / p.spacing / (4 * p.rail_EI), 0.25), lmax = log(1 / EEH_WINDOW_TAIL) / beta;
    ck_assert_msg(w0 == f0, "v = 0: wake %g, front %g", w0, f0); /* mu_wake = mu_front = Delta */
    ck_assert_msg(w0 > lmax, "v = 0: the slowest wave of the band (%g m) decays slower than the static bowl (%g m)",
                  w0, lmax);
    eeh_params u = p;
    SET(&u, "track.pad_c", "0");
    SET(&u, "track.c2", "0");
    eeh_window_lengths(&u, u.speed, &wake, &front);
    ck_assert_msg(isinf(wake) && isinf(front), "undamped: wake %g m, front %g m", wake, front);
}
END_TEST

/* auto: the default run on the full rail (unchanged), a run 8x as long and
 * a train on the sliding one; full and sliding as asked */
START_TEST(auto_chooses_the_shorter_rail)
{
    struct {
        const char *rail, *duration, *cars;
        int slide;
    } c[] = {{"auto", NULL, "1", 0},   {"auto", "3.1104", "1", 1},   {"auto", NULL, "8", 1},
             {"full", "3.1104", "1", 0}, {"sliding", NULL, "1", 1}};
    for (size_t i = 0; i < sizeof c / sizeof c[0]; i++) {
        eeh_params p;
        eeh_params_default(&p);
        SET(&p, "eeh.mount", "none");
        SET(&p, "irregularity.components", "2048");
        SET(&p, "track.rail", c[i].rail);
        SET(&p, "vehicle.cars", c[i].cars);
        if (c[i].duration) SET(&p, "solver.duration", c[i].duration);
        eeh_model *m;
        eeh_error err = {0};
        ck_assert_msg(eeh_model_create(&p, &m, &err) == EEH_OK, "%s", err.msg);
        ck_assert_msg(eeh_window_applies(m) == c[i].slide, "case %zu (%s, %s s, %s cars)", i, c[i].rail,
                      c[i].duration ? c[i].duration : "default", c[i].cars);
        eeh_model_destroy(m);
    }
    eeh_params p;
    eeh_params_default(&p);
    ck_assert_int_eq(p.rail, EEH_RAIL_AUTO);
}
END_TEST

START_TEST(observation_range_leaves_after_the_window)
{
    eeh_params p;
    eeh_params_default(&p);
    SET(&p, "eeh.mount", "none");
    SET(&p, "solver.duration", "3.1104");
    SET(&p, "irregularity.components", "2048");
    SET(&p, "track.rail", "sliding");
    SET(&p, "track.end_margin", "18");
    eeh_model *m;
    eeh_error err = {0};
    ck_assert_msg(eeh_model_create(&p, &m, &err) == EEH_OK, "%s", err.msg);
    ck_assert(eeh_window_applies(m));
    eeh_window w;
    ck_assert_int_eq(eeh_window_init(&w, m), 0);
    size_t od = m->node_dof[m->obs_node];
    int changed;
    ck_assert_int_eq(eeh_window_update(&w, m->t_win1, &changed), 0);
    ck_assert(changed && w.obs == 1 && w.map[od] >= 0);
    size_t na_open = w.na;
    ck_assert_int_eq(eeh_window_update(&w, m->t_end, &changed), 0);
    ck_assert(changed && w.obs == 0 && w.map[od] < 0);
    /* the train range alone: 20.4 m of wheel base + wake + front, snapped
     * outwards to seats (+ 1 bay + the stride; 9 DOFs a bay, + 1 node) +
     * the car's 10 */
    double bays = (m->wheel[m->n_wheels - 1].offset + w.wake + w.front) / p.spacing + 1 + EEH_WINDOW_STRIDE;
    printf("window: %zu DOFs while the evaluation window is open, %zu after (model %zu; wake %.2f m, front %.2f m)\n",
           na_open, w.na, m->n, w.wake, w.front);
    ck_assert_uint_le(w.na, (size_t)(bays * 9 + 9 + 10 + 0.5));
    ck_assert_uint_lt(w.na, na_open);
    eeh_window_free(&w);
    eeh_model_destroy(m);
}
END_TEST

int main(void)
{
    Suite *s = suite_create("sliding");
    TCase *tc = tcase_create("rail");
    tcase_set_timeout(tc, 600);
    tcase_add_test(tc, decay_lengths);
    tcase_add_test(tc, auto_chooses_the_shorter_rail);
    tcase_add_test(tc, slab_sliding_matches_full_rail);
    tcase_add_test(tc, ballasted_sliding_matches_full_rail);
    tcase_add_test(tc, observation_range_leaves_after_the_window);
    suite_add_tcase(s, tc);
    return eeht_run_suite(s);
}
