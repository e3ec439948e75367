/* test_train.c: a train of vehicle.cars identical cars (issue 11, Trains).
 *
 * 1. Layout and time plan: car c's axles at c x car_length + {0, 2 l_t,
 *    2 l_c, 2 l_c + 2 l_t} behind the front wheel (Table 2: 2 l_t = 2.4 m,
 *    2 l_c = 18 m); the travel, run-in and window follow from the train's
 *    first-to-last axle distance: window [run_in, run_in + 2 W + L_train] / V
 *    (docs/model.md, Run length). Exact (1e-12).
 * 2. Static wheel loads: every wheel of every car carries the same static
 *    force, the closed form (M_c / 2 + M_t + 2 M_w) g / 4 = 55 917 N of Table
 *    2's half car (each car is statically determinate: the body on two
 *    bogies, each bogie on two wheels, symmetric), whatever the track under
 *    it: checked on the random irregularity with the EEH in place, both
 *    contact laws. Tolerance 1e-9 relative: the static solve balances every
 *    equation to 1e-11 of the forces meeting in it (static.c); measured
 *    ~1e-14.
 * 3. Two cars far apart (car_length 60 m: 39.6 m between the first car's
 *    last axle and the second's first, on the smooth track so that both
 *    cars meet the same periodic supports, 60 m = 100 bays) harvest twice
 *    one car's passage energy. The window margin is 15 m in both runs so
 *    that the lever's ringing after a car has passed is inside the one-car
 *    window too. Tolerance 1e-4 relative (measured 3.1e-6; with the default
 *    3 m margin the one-car window misses 0.4 % of the tail, measured
 *    3.97e-3).
 *    Cars at 25.2 m (the CRH380A length rounded to the 0.6 m supports)
 *    interact: the lever still rings from one car when the next arrives.
 *    The test documents how much: two cars harvest 1.2 % more per car than
 *    one (measured +1.21 %; asserted within 0.5-3 %).
 * 4. The sliding rail (track.rail = sliding) carries a train: 3 cars, track
 *    only, against the full rail, with test_sliding's tolerances (0.1 % of
 *    P0 in force, 0.5 % in rail velocity rms, 0.1 % in rail acceleration
 *    rms at end_margin 18 m).
 * 5. Force figures at the harvester (force_*_at_eeh: every wheel while it is
 *    within observe.window_margin of a harvester). On the smooth track with
 *    cars 60 m apart (as 3.) each car's force increase at the harvester
 *    (car_force_increase_at_eeh) is the one-car figure: tolerance 1e-4 in
 *    the increase (absolute; the one-car increase is +1.87 %; measured
 *    3.0e-5 for the second car, 3e-7 for the first (sliding rail, the train default): the second car's no-EEH
 *    force at the harvester differs by 1 N of 56 kN).
 * 6. The whole-train figure's problem, shown: 2 cars on the default random
 *    track (the registry's defaults: the Fig. 10b lever at its resonance),
 *    the max force of the whole window (105 kN) sits at a wheel away from
 *    the harvester, so force_increase (measured -1.9e-4: the EEH seems to
 *    lower the train's max force) misses the EEH's effect; at the harvester
 *    the EEH raises the max force by more than 1 % for the train and for
 *    each car (measured +1.55 %, cars +1.49 % and +1.55 %). Asserted: the
 *    window's max is elsewhere, > 1 % at the harvester, and |force_increase|
 *    below a tenth of that. */
#include "eeh/evaluate.h"
#include "model/vehicle.h"
#include "testutil.h"

START_TEST(layout_and_window_follow_the_train)
{
    eeh_params p;
    eeh_params_default(&p);
    SET(&p, "vehicle.cars", "3");
    SET(&p, "vehicle.car_length", "25");
    ck_assert_int_eq(eeh_vehicle_wheels(&p), 12);
    double off[EEH_MAX_WHEELS];
    eeh_vehicle_offsets(&p, off);
    const double car[4] = {0, 2.4, 18.0, 20.4}; /* Table 2 */
    for (int c = 0; c < 3; c++)
        for (int i = 0; i < 4; i++) ck_assert_double_eq_tol(off[4 * c + i], 25.0 * c + car[i], 1e-12);
    ck_assert_double_eq_tol(eeh_vehicle_span(&p), 70.4, 1e-12);
    eeh_run_plan pl;
    eeh_error err = {0};
    ck_assert_msg(eeh_run_plan_get(&p, &pl, &err) == EEH_OK, "%s", err.msg);
    double V = p.speed, W = p.window_margin, L = 70.4;
    ck_assert_double_eq_tol(pl.travel, p.run_in + 2 * W + L, 1e-12);
    ck_assert_double_eq_tol(pl.t_win0, p.run_in / V, 1e-12);
    ck_assert_double_eq_tol(pl.t_win1, (p.run_in + 2 * W + L) / V, 1e-12);
    ck_assert_double_eq_tol(pl.t_end, pl.t_win1, 1e-12);
    /* the rail spans the last wheel's start to the front wheel's end */
    ck_assert_double_eq_tol(pl.rail_x1 - pl.rail_x0, pl.travel + L + 2 * p.end_margin, 1e-9);

    /* cars overlapping each other are refused, naming the key */
    SET(&p, "vehicle.car_length", "20");
    ck_assert(eeh_params_check(&p, &err) == EEH_E_INPUT);
    ck_assert_msg(strstr(err.msg, "vehicle.car_length") != NULL, "%s", err.msg);
}
END_TEST

static void static_loads(const char *law)
{
    eeh_params p;
    eeh_params_default(&p); /* German low-interference irregularity, the lever two-way */
    SET(&p, "vehicle.cars", "8");
    SET(&p, "irregularity.components", "2048"); /* enough for the 416 m of rail */
    SET(&p, "contact.law", law);
    eeh_error err = {0};
    eeh_model *m = NULL;
    ck_assert_msg(eeh_model_create(&p, &m, &err) == EEH_OK, "%s", err.msg);
    ck_assert_int_eq(m->n_wheels, 32);
    double *q = malloc(m->n * sizeof *q), *P = malloc((size_t)m->n_wheels * sizeof *P);
    ck_assert_msg(eeh_model_static(m, q, P, &err) == EEH_OK, "%s", err.msg);
    /* closed form, Table 2: (34000 / 2 + 3000 + 2 x 1400) kg x 9.81 m/s^2 / 4 */
    const double P0 = (34000.0 / 2 + 3000.0 + 2 * 1400.0) * 9.81 / 4;
    ck_assert_double_eq_tol(m->P0, P0, 1e-9 * P0);
    double worst = 0;
    for (int i = 0; i < m->n_wheels; i++) worst = fmax(worst, fabs(P[i] / P0 - 1));
    printf("contact %s: 32 static wheel loads vs %.1f N: max relative difference %.2e\n", law, P0, worst);
    ck_assert_msg(worst <= 1e-9, "static wheel loads differ from the closed form by %g", worst);
    free(q);
    free(P);
    eeh_model_destroy(m);
}

START_TEST(static_wheel_loads_equal_closed_form)
{
    static_loads("linear");
    static_loads("hertz");
}
END_TEST

/* energy of the lever run (two-way, no companion runs needed) */
static double energy(int cars, const char *car_length)
{
    eeh_params p;
    eeh_params_default(&p);
    SET(&p, "irregularity.kind", "none");
    SET(&p, "observe.window_margin", "15");
    char c[8];
    snprintf(c, sizeof c, "%d", cars);
    SET(&p, "vehicle.cars", c);
    SET(&p, "vehicle.car_length", car_length);
    eeh_summary s;
    eeh_error err = {0};
    ck_assert_msg(eeh_run(&p, NULL, &s, &err) == EEH_OK, "%s", err.msg);
    ck_assert(!(s.contact_lost > 0));
    return s.energy;
}

START_TEST(two_cars_far_apart_harvest_twice_one_car)
{
    double e1 = energy(1, "60"), e2 = energy(2, "60"), d = e2 / (2 * e1) - 1;
    printf("one car %.9g J, two cars 60 m apart %.9g J: %.3e from twice one car\n", e1, e2, d);
    ck_assert_msg(fabs(d) <= 1e-4, "two far-apart cars: %g from twice one car's energy", d);
    double e25 = energy(2, "25.2"), d25 = e25 / (2 * e1) - 1;
    printf("two cars at 25.2 m: %.9g J, %+.3f %% per car against one car (interaction)\n", e25, 100 * d25);
    ck_assert_msg(d25 > 0.005 && d25 < 0.03, "adjacent cars: %+g per car", d25);
}
END_TEST

static void track_run(const char *rail, eeh_summary *s)
{
    eeh_params p;
    eeh_params_default(&p);
    SET(&p, "eeh.mount", "none");
    SET(&p, "vehicle.cars", "3");
    SET(&p, "irregularity.components", "2048");
    SET(&p, "track.rail", rail);
    SET(&p, "track.end_margin", "18");
    eeh_error err = {0};
    ck_assert_msg(eeh_run(&p, NULL, s, &err) == EEH_OK, "%s rail: %s", rail, err.msg);
}

START_TEST(sliding_rail_carries_a_train)
{
    eeh_summary full, sl;
    track_run("full", &full);
    track_run("sliding", &sl);
    double P0 = full.static_wheel_load;
    double dmax = fabs(sl.force_max - full.force_max) / P0, dmin = fabs(sl.force_min - full.force_min) / P0;
    double dv = fabs(sl.rail_vel_rms / full.rail_vel_rms - 1), da = fabs(sl.rail_acc_rms / full.rail_acc_rms - 1);
    printf("3 cars, sliding vs full rail: force max %.2e, min %.2e of P0; rail v rms %.2e, a rms %.2e\n", dmax, dmin,
           dv, da);
    ck_assert(sl.steps == full.steps);
    ck_assert_msg(dmax <= 1e-3 && dmin <= 1e-3, "force off by %g / %g of P0", dmax, dmin);
    ck_assert_msg(dv <= 5e-3, "rail velocity rms off by %g", dv);
    ck_assert_msg(da <= 1e-3, "rail acceleration rms off by %g", da);
}
END_TEST

static void evaluate(int cars, const char *car_length, const char *irregularity, eeh_summary *s)
{
    eeh_params p;
    eeh_params_default(&p); /* the Fig. 10b lever, two-way */
    SET(&p, "irregularity.kind", irregularity);
    char c[8];
    snprintf(c, sizeof c, "%d", cars);
    SET(&p, "vehicle.cars", c);
    SET(&p, "vehicle.car_length", car_length);
    eeh_evaluator *ev = NULL;
    eeh_error err = {0};
    ck_assert(eeh_evaluator_create(&ev, &err) == EEH_OK);
    ck_assert_msg(eeh_evaluate(ev, &p, NULL, s, &err) == EEH_OK, "%s", err.msg);
    eeh_evaluator_destroy(ev);
    ck_assert(eeh_summary_valid(s));
    ck_assert_int_eq(s->n_cars, cars);
}

START_TEST(force_increase_at_harvester_per_car_is_one_cars)
{
    eeh_summary one, two;
    evaluate(1, "60", "none", &one);
    evaluate(2, "60", "none", &two);
    double f1 = one.force_increase_at_eeh;
    printf("smooth track: one car's force increase at the EEH %+.6f %% (whole window %+.6f %%)\n", 100 * f1,
           100 * one.force_increase);
    ck_assert_msg(f1 > 0.01, "one car: force increase at the EEH %g", f1);
    ck_assert(one.car_force_increase_at_eeh[0] == f1);
    for (int c = 0; c < 2; c++) {
        double fc = two.car_force_increase_at_eeh[c];
        printf("  2 cars 60 m apart, car %d: %+.6f %% (%.2e from one car)\n", c + 1, 100 * fc, fc - f1);
        ck_assert_msg(fabs(fc - f1) <= 1e-4, "car %d: force increase at the EEH %g, one car %g", c + 1, fc, f1);
    }
}
END_TEST

START_TEST(whole_train_force_increase_misses_the_harvester)
{
    eeh_summary s;
    evaluate(2, "25", "german_low", &s);
    printf("2 cars, German low: force_increase (whole train, window) %+.3e; at the EEH %+.4f %% (cars %+.4f, "
           "%+.4f %%); force_max %.1f N, at the EEH %.1f N\n",
           s.force_increase, 100 * s.force_increase_at_eeh, 100 * s.car_force_increase_at_eeh[0],
           100 * s.car_force_increase_at_eeh[1], s.force_max, s.force_max_at_eeh);
    ck_assert(s.force_max > s.force_max_at_eeh); /* the window's max is not at the harvester */
    ck_assert_msg(s.force_increase_at_eeh > 0.01, "at the EEH %g", s.force_increase_at_eeh);
    for (int c = 0; c < 2; c++) ck_assert_msg(s.car_force_increase_at_eeh[c] > 0.01, "car %d", c + 1);
    ck_assert_msg(fabs(s.force_increase) < 0.1 * s.force_increase_at_eeh, "whole-train force increase %g",
                  s.force_increase);
}
END_TEST

int main(void)
{
    Suite *s = suite_create("train");
    TCase *tc = tcase_create("train");
    tcase_set_timeout(tc, 600);
    tcase_add_test(tc, layout_and_window_follow_the_train);
    tcase_add_test(tc, static_wheel_loads_equal_closed_form);
    tcase_add_test(tc, two_cars_far_apart_harvest_twice_one_car);
    tcase_add_test(tc, sliding_rail_carries_a_train);
    tcase_add_test(tc, force_increase_at_harvester_per_car_is_one_cars);
    tcase_add_test(tc, whole_train_force_increase_misses_the_harvester);
    suite_add_tcase(s, tc);
    return eeht_run_suite(s);
}
