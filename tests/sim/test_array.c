/* test_array.c: arrays of harvesters (eeh.count, eeh.pitch, eeh.positions)
 * and the harvester's suspension spring harvester.k.
 *
 * - two EEHs far apart harvest twice the single EEH's energy (two-way and
 *   one-way), and the wheel-rail force at each rises as at the single EEH
 *   (force_increase_at per harvester, within 1e-4 of +1.87 %; measured
 *   1.3e-8 and 2.6e-5); adjacent EEHs interact, by the amount measured here;
 * - eeh.count = 1 is the model of before arrays, bit for bit;
 * - harvester.k on a rigid lever adds r_l^2 k of static stiffness to the
 *   rail at the EEH (closed form);
 * - the list key eeh.positions: canonical text, refusals.
 * The smooth rail (irregularity none) throughout the energy tests: the
 * track is then periodic, so a harvester 50 bays further on sees the same
 * passage shifted in time, and any difference is the array's own. */
#include <check.h>
#include <jansson.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "eeh/evaluate.h"
#include "eeh/problem.h"
#include "eeh/sim.h"
#include "model/model.h"
#include "testutil.h"

static void base(eeh_params *p)
{
    eeh_params_default(p);
    p->irr_kind = EEH_IRR_NONE;
}

static void eval(const eeh_params *p, eeh_summary *s)
{
    eeh_evaluator *ev;
    eeh_error err = {0};
    ck_assert_int_eq(eeh_evaluator_create(&ev, &err), EEH_OK);
    ck_assert_msg(eeh_evaluate(ev, p, NULL, s, &err) == EEH_OK, "%s", err.msg);
    eeh_evaluator_destroy(ev);
}

START_TEST(far_apart_twice_the_energy)
{
    /* Reference: two harvesters 30 m (50 bays) apart on the smooth periodic
     * track do not see each other through the rail (its waves decay within
     * a few metres in the pads) and, in the window that covers the car's
     * passage over both, each harvests one passage. Expected: the second
     * one's energy equals the single EEH's (the same passage 0.36 s later):
     * tolerance 1e-4, measured 1.5e-5 (two-way) and 2e-5 (one-way). The
     * total is twice the single energy within 1 %, measured +0.40 %
     * two-way: the first harvester's lever keeps ringing down after the car
     * has left it, which the single run's window (closing 3 m after the
     * last wheel) cuts and the array's (closing 3 m after the last wheel
     * passed the second harvester) includes (its share +0.79 %). */
    for (int oneway = 0; oneway < 2; oneway++) {
        eeh_params p;
        base(&p);
        p.coupling = oneway ? EEH_COUPLING_ONE_WAY : EEH_COUPLING_TWO_WAY;
        eeh_summary one, two;
        eval(&p, &one);
        SET(&p, "eeh.count", "2");
        SET(&p, "eeh.pitch", "30");
        eval(&p, &two);
        printf("%s: single %.6g J; pair 30 m apart %.6g + %.6g = %.6g J (x %.5f of twice the single), PAF %.5g "
               "and %.5g (single %.5g)\n",
               oneway ? "one-way" : "two-way", one.energy, two.eeh_energy[0], two.eeh_energy[1], two.energy,
               two.energy / (2 * one.energy), two.eeh_paf[0], two.eeh_paf[1], one.paf);
        ck_assert_int_eq(two.n_eeh, 2);
        ck_assert_double_eq(two.eeh_count, 2);
        ck_assert_double_eq(two.eeh_x[1], 30.0);
        ck_assert_double_eq(two.energy, two.eeh_energy[0] + two.eeh_energy[1]); /* the total, by definition */
        ck_assert_double_le(fabs(two.eeh_energy[1] / one.energy - 1), 1e-4);
        ck_assert_double_le(fabs(two.energy / (2 * one.energy) - 1), 0.01);
        ck_assert_double_ge(two.eeh_energy[0], one.energy); /* the longer window only adds */
        ck_assert_double_le(fabs(two.eeh_paf[1] / one.paf - 1), 1e-3);
        /* per metre: the pair equips 2 x 30 m */
        ck_assert_double_eq_tol(two.energy_per_metre, two.energy / 60.0, 1e-12 * two.energy);
        /* the force at each harvester (the wheels within observe.window_margin
         * of it) rises as at the single EEH: tolerance 1e-4 absolute in the
         * increase (the single's is +1.87 %); the array's figure covers both.
         * One-way has no with/without figures (NAN). */
        double f1 = one.force_increase_at_eeh;
        printf("  force increase at the EEH: single %+.6f %%, pair %+.6f %% and %+.6f %% (array %+.6f %%)\n", 100 * f1,
               100 * two.eeh_force_increase_at[0], 100 * two.eeh_force_increase_at[1], 100 * two.force_increase_at_eeh);
        if (oneway) {
            ck_assert(isnan(f1) && isnan(two.eeh_force_increase_at[1]) && isnan(two.force_increase_at_eeh));
            /* the no-EEH run's force at the first place: the same wheels on a longer rail (1e-5 relative) */
            ck_assert_double_eq_tol(two.eeh_force_max_at[0], one.force_max_at_eeh, 1e-5 * one.force_max_at_eeh);
            continue;
        }
        ck_assert_msg(f1 > 0.01, "single: %g", f1);
        ck_assert_double_eq(one.eeh_force_increase_at[0], f1);
        for (int k = 0; k < 2; k++)
            ck_assert_msg(fabs(two.eeh_force_increase_at[k] - f1) <= 1e-4, "harvester %d: %g, single %g", k + 1,
                          two.eeh_force_increase_at[k], f1);
        ck_assert_double_eq(two.force_max_at_eeh, fmax(two.eeh_force_max_at[0], two.eeh_force_max_at[1]));
    }
}
END_TEST

START_TEST(adjacent_harvesters_interact)
{
    /* Two harvesters one bay apart (0.6 m, the paper's fastener interval)
     * load the same stretch of rail: the second sits where the first has
     * changed the rail's motion. There is no closed form; the test
     * documents the measured interaction and holds it to a band around it
     * (any change of the coupling moves it out): the pair harvests +2.4 %
     * more than twice the single EEH, the first -7.1 % and the second
     * +11.9 % of a single one (two-way; a one-way array cannot see this:
     * each lever then rides the rail of the run without EEHs). */
    eeh_params p;
    base(&p);
    eeh_summary one, two;
    eval(&p, &one);
    SET(&p, "eeh.count", "2");
    eval(&p, &two);
    double d0 = two.eeh_energy[0] / one.energy - 1, d1 = two.eeh_energy[1] / one.energy - 1,
           dt = two.energy / (2 * one.energy) - 1;
    printf("adjacent (0.6 m): first %+.3f %%, second %+.3f %%, total %+.3f %% of (twice) the single EEH's "
           "%.6g J; force increase %.4f %% (single %.4f %%)\n",
           100 * d0, 100 * d1, 100 * dt, one.energy, 100 * two.force_increase, 100 * one.force_increase);
    ck_assert_double_eq(two.eeh_x[1], 1 * p.spacing);
    ck_assert_double_ge(d0, -0.09);
    ck_assert_double_le(d0, -0.05);
    ck_assert_double_ge(d1, 0.09);
    ck_assert_double_le(d1, 0.15);
    ck_assert_double_ge(dt, 0.01);
    ck_assert_double_le(dt, 0.04);
}
END_TEST

static int is_ratio(const char *figure)
{
    size_t n;
    const eeh_summary_info *t = eeh_summary_table(&n);
    for (size_t i = 0; i < n; i++)
        if (!strcmp(t[i].name, figure)) return !strcmp(t[i].unit, "1");
    return 0;
}

START_TEST(count_one_is_the_single_eeh)
{
    /* Reference: the committed result of `eeh simulate
     * problems/fig12_with_without.ini` (results/fig12_with_without/
     * summary.json, written by the binary before arrays). With eeh.count =
     * 1 the model, its numbering and every figure are the same: measured
     * bit for bit (0 of 44 figures differ, also fig8_waveforms and
     * fig10a_ei1e4_paf; and against main's binary after the model-layer
     * reshape: those three and the default with one-way coupling, the rail
     * harvester, a coil inductance, the section form, the sliding rail and
     * three layers, traces byte for byte). Held to 1e-9 here: a solver
     * kernel's rounding-level change (not this feature's) moves the
     * committed figures by ~1e-11 until the results are regenerated (it
     * did: the column cache). And within this
     * build exactly: count = 1 with any pitch, and eeh.positions = "0",
     * give the same run bit for bit. */
    eeh_problem pb;
    eeh_problem_create(&pb);
    eeh_error err = {0};
    ck_assert_msg(eeh_problem_read(&pb, EEH_SOURCE_DIR "/problems/fig12_with_without.ini", &err) == EEH_OK, "%s",
                  err.msg);
    eeh_summary s;
    eval(&pb.params, &s);
    json_error_t je;
    json_t *ref = json_load_file(EEH_SOURCE_DIR "/results/fig12_with_without/summary.json", 0, &je);
    ck_assert_msg(ref != NULL, "%s", je.text);
    json_t *sum = json_object_get(ref, "summary");
    const char *key;
    json_t *val;
    int compared = 0;
    json_object_foreach(sum, key, val)
    {
        if (!strcmp(key, "wall_time")) continue;
        double got;
        ck_assert_int_eq(eeh_summary_get(&s, key, &got, NULL), EEH_OK);
        if (json_is_null(val)) {
            ck_assert_msg(isnan(got), "%s: %g, committed null", key, got);
        } else {
            /* relative, and absolute for a dimensionless change (force_increase
             * = ratio - 1 carries the ratio's rounding, not its own) */
            double want = json_number_value(val), tol = 1e-9 * fabs(want) + (is_ratio(key) ? 1e-9 : 0.0);
            ck_assert_msg(fabs(got - want) <= tol, "%s: %.17g, committed %.17g", key, got, want);
        }
        compared++;
    }
    ck_assert_int_ge(compared, 40);
    json_decref(ref);
    eeh_params q = pb.params;
    SET(&q, "eeh.pitch", "17");
    eeh_summary s2, s3;
    eval(&q, &s2);
    eeht_same_summary(&s, &s2, "count 1, pitch 17");
    q = pb.params;
    SET(&q, "eeh.positions", "0");
    eval(&q, &s3);
    eeht_same_summary(&s, &s3, "positions 0");
    ck_assert_int_eq(s.n_eeh, 1);
    ck_assert_double_eq(s.eeh_energy[0], s.energy);
    ck_assert_double_eq(s.eeh_paf[0], s.paf);
    eeh_problem_destroy(&pb);
}
END_TEST

START_TEST(positions_equal_pitch)
{
    /* eeh.positions = "0, 1.2, 2.4" and eeh.count = 3 at eeh.pitch = 1.2 m
     * describe the same array: the same run bit for bit. Positions off the
     * bay's nodes (0.45 m: a node of its own in every bay) also run, and
     * the layout figures follow the definitions (eeh/sim.h). */
    eeh_params p;
    base(&p);
    p.vehicle_kind = EEH_VEH_LOADS; /* cheaper; the claim is about the layout */
    eeh_summary a, b, c;
    SET(&p, "eeh.count", "3");
    SET(&p, "eeh.pitch", "1.2");
    eval(&p, &a);
    base(&p);
    p.vehicle_kind = EEH_VEH_LOADS;
    SET(&p, "eeh.positions", "0 1.2,2.4");
    eval(&p, &b);
    eeht_same_summary(&a, &b, "positions vs pitch");
    ck_assert_double_eq(a.array_length, 3 * 1.2);
    ck_assert_double_eq(b.array_length, 3 * 1.2); /* listed: count x the mean gap */
    SET(&p, "eeh.positions", "0, 0.45");
    eval(&p, &c);
    ck_assert_int_eq(c.n_eeh, 2);
    ck_assert_double_eq(c.eeh_x[1], 0.45);
    ck_assert(c.eeh_energy[1] > 0);
}
END_TEST

START_TEST(sliding_rail_carries_every_harvester)
{
    /* Reference: the full rail. The sliding rail (track.rail = sliding)
     * must carry the bays around EVERY harvester of the array, not only the
     * observation point's: three EEHs 20 m apart (the last 40 m on, far
     * beyond track.end_margin = 6 m of the first) harvest the same energy
     * on both. Tolerance 1e-5 per harvester (the sliding rail's force and
     * velocity agree to ~1e-5 on the single EEH, test_sliding); measured
     * 4e-8. With the observation point's range alone (before arrays) the
     * harvesters' bays leave the window with the train, and the first is
     * off by 1.4e-4 (measured). */
    eeh_params p;
    eeh_params_default(&p);
    SET(&p, "eeh.count", "3");
    SET(&p, "eeh.pitch", "20");
    eeh_summary full, sl;
    eval(&p, &full);
    SET(&p, "track.rail", "sliding");
    eval(&p, &sl);
    for (int k = 0; k < 3; k++) {
        double d = sl.eeh_energy[k] / full.eeh_energy[k] - 1;
        printf("sliding vs full rail, harvester %d: %.9g vs %.9g J (%.2e)\n", k + 1, sl.eeh_energy[k],
               full.eeh_energy[k], d);
        ck_assert_double_le(fabs(d), 1e-5);
    }
}
END_TEST

START_TEST(positions_key)
{
    eeh_params p;
    eeh_params_default(&p);
    eeh_error err = {0};
    char buf[EEH_PATH_LEN];
    const eeh_param_info *in = eeh_param_find("eeh.positions");
    ck_assert_ptr_nonnull(in);
    ck_assert_int_eq(in->type, EEH_PT_LIST);
    SET(&p, "eeh.positions", " 0,0.6  30 ");
    eeh_params_format(&p, in, buf, sizeof buf);
    ck_assert_str_eq(buf, "0, 0.6, 30"); /* canonical text (reports, cache keys) */
    double x[EEH_MAX_EEH];
    ck_assert_int_eq(eeh_params_eeh_offsets(&p, x), 3);
    ck_assert_double_eq(x[2], 30.0);
    ck_assert_int_eq(eeh_params_check(&p, &err), EEH_OK);
    /* refusals: one line naming the key and what is allowed */
    const char *bad[] = {"0, 0.6, 0.3", "0, x", "0, 300", "0, 0.6, 0.6", "0,,1e999"};
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        ck_assert_int_eq(eeh_params_set(&p, "eeh.positions", bad[i], &err), EEH_E_INPUT);
        ck_assert_msg(strstr(err.msg, "eeh.positions") && strstr(err.msg, "ascending"), "%s", err.msg);
    }
    char many[EEH_PATH_LEN] = "0";
    for (int i = 1; i <= EEH_MAX_EEH; i++) snprintf(many + strlen(many), sizeof many - strlen(many), ",%d", i);
    ck_assert_int_eq(eeh_params_set(&p, "eeh.positions", many, &err), EEH_E_INPUT);
    /* the first position is the observation point */
    SET(&p, "eeh.positions", "0.6, 1.2");
    ck_assert_int_eq(eeh_params_check(&p, &err), EEH_E_INPUT);
    ck_assert_msg(strstr(err.msg, "first position must be 0"), "%s", err.msg);
    /* eeh.count: 1 or the number of positions */
    SET(&p, "eeh.positions", "0, 1.2");
    SET(&p, "eeh.count", "3");
    ck_assert_int_eq(eeh_params_check(&p, &err), EEH_E_INPUT);
    ck_assert_msg(strstr(err.msg, "eeh.count"), "%s", err.msg);
    SET(&p, "eeh.count", "2");
    ck_assert_int_eq(eeh_params_check(&p, &err), EEH_OK);
    double v;
    ck_assert_int_eq(eeh_params_get_number(&p, "eeh.positions", &v, &err), EEH_E_INPUT);
    ck_assert_int_eq(eeh_params_set(&p, "eeh.count", "33", &err), EEH_E_INPUT);
}
END_TEST

/* Rail deflection at the observation point under one constant load
 * standing on it, the EEH's lever rigid. */
static double deflection(double k, double ratio)
{
    eeh_params p;
    base(&p);
    p.vehicle_kind = EEH_VEH_LOADS;
    p.n_loads = 1;
    p.layers = 1; /* hinge and coil on rigid ground: the closed form below is exact */
    p.lever_ratio = ratio;
    p.lever_EI = 1e11; /* rigid (T10 uses 1e9; here the bending share must stay below the tolerance) */
    p.lever_mass = 1e-3;
    p.harvester_k = k;
    eeh_model *m = NULL;
    eeh_error err = {0};
    ck_assert_msg(eeh_model_create(&p, &m, &err) == EEH_OK, "%s", err.msg);
    double *q = calloc(m->n, sizeof *q), P[4];
    ck_assert_ptr_nonnull(q);
    double t = (m->obs_x - m->x_front0) / m->speed; /* the load on the observation point */
    ck_assert_msg(eeh_model_static_at(m, t, q, P, &err) == EEH_OK, "%s", err.msg);
    double w = eeh_model_obs(m, q);
    free(q);
    eeh_model_destroy(m);
    return w;
}

START_TEST(harvester_k_static_stiffness)
{
    /* Reference (closed form): a rigid lever of ratio r_l turns a rail
     * deflection w at its near end into r_l w at the far end; a spring k
     * there pushes back with k r_l w, which the lever returns to the rail
     * as r_l^2 k w: an added spring r_l^2 k from the rail to the ground at
     * the EEH. With the load F standing on that point and the track's
     * point receptance alpha = w0 / F (the run without the spring), the
     * deflection becomes w0 / (1 + r_l^2 k alpha). Tolerance 1e-5 relative:
     * the lever's own bending is in series with the spring, a compliance
     * ~l_a^3 / (3 EI) at the far end (l_a = r_l l_b = 0.85 m): 2e-12 m/N
     * at EI = 1e11 N m^2 against 1/k = 1e-6 m/N at the stiffest spring, a
     * 2e-6 share of the added stiffness, of which 0.41 reaches w (r_l = 10,
     * k = 1e6 N/m: r_l^2 k alpha = 0.70). With EI = 1e9 the same case is
     * off by the measured 9.3e-5, as that estimate says. */
    const double ks[3] = {1e4, 1e5, 1e6}, rs[2] = {3.0, 10.0};
    for (int j = 0; j < 2; j++) {
        double w0 = deflection(0.0, rs[j]);
        eeh_params p;
        eeh_params_default(&p);
        double F = 0.5 * (p.car_mass + 2 * p.bogie_mass + 4 * p.wheelset_mass) * p.gravity / 4.0; /* static wheel load */
        double alpha = w0 / F;
        for (int i = 0; i < 3; i++) {
            double w = deflection(ks[i], rs[j]), want = w0 / (1 + rs[j] * rs[j] * ks[i] * alpha);
            printf("harvester.k = %g N/m, r_l = %g: rail deflection %.6e m (without %.6e; closed form %.6e, %.2e "
                   "relative)\n",
                   ks[i], rs[j], w, w0, want, w / want - 1);
            ck_assert_double_le(fabs(w / want - 1), 1e-5);
            ck_assert_double_lt(w, w0);
        }
    }
}
END_TEST

int main(void)
{
    Suite *s = suite_create("array");
    TCase *tc = tcase_create("array");
    tcase_set_timeout(tc, 600);
    tcase_add_test(tc, positions_key);
    tcase_add_test(tc, harvester_k_static_stiffness);
    tcase_add_test(tc, positions_equal_pitch);
    tcase_add_test(tc, sliding_rail_carries_every_harvester);
    tcase_add_test(tc, count_one_is_the_single_eeh);
    tcase_add_test(tc, far_apart_twice_the_energy);
    tcase_add_test(tc, adjacent_harvesters_interact);
    suite_add_tcase(s, tc);
    return eeht_run_suite(s);
}
