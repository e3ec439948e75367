/* test_rainflow.c: rainflow counting (observe/rainflow.c) against the
 * worked example of ASTM E1049-85, and Miner's sum with the Basquin curve
 * against closed forms. */
#include <check.h>
#include <math.h>
#include <stdio.h>

#include "observe/harvest.h"
#include "observe/rainflow.h"
#include "testutil.h"

/* cycles by range: counts of the integer ranges 0..15 and the means seen */
typedef struct table {
    double count[16];
    int other; /* a range that is not an integer */
} table;

static void table_sink(void *ctx, double range, double mean, double count)
{
    (void)mean;
    table *t = ctx;
    double r = round(range);
    if (fabs(range - r) > 1e-12 || r < 0 || r > 15) t->other++;
    else t->count[(int)r] += count;
}

START_TEST(astm_worked_example)
{
    /* ASTM E1049-85 (2017), Fig. 6 (rainflow counting, Sec. 5.4.4): the load
     * history A..I = -2, 1, -3, 5, -1, 3, -4, 4, -2 gives (Fig. 6(f), the
     * published cycle table) range 3: 0.5 cycles, 4: 1.5, 6: 0.5, 8: 1.0,
     * 9: 0.5, every other range 0. Fed here as a sampled history: each
     * reversal joined to the next by intermediate samples (and a plateau),
     * which the counting must reduce to the same peaks and valleys. */
    const double peaks[] = {-2, 1, -3, 5, -1, 3, -4, 4, -2};
    const double expect[16] = {[3] = 0.5, [4] = 1.5, [6] = 0.5, [8] = 1.0, [9] = 0.5};
    for (int sampled = 0; sampled < 2; sampled++) {
        table t = {0};
        eeh_rainflow r;
        eeh_rainflow_init(&r, table_sink, &t);
        for (int i = 0; i < 9; i++) {
            ck_assert_int_eq(eeh_rainflow_add(&r, peaks[i]), 0);
            if (sampled && i < 8) {
                for (int k = 1; k < 4; k++) eeh_rainflow_add(&r, peaks[i] + (peaks[i + 1] - peaks[i]) * k / 4.0);
                if (i == 3) eeh_rainflow_add(&r, peaks[i + 1] + 0.0); /* a plateau at the next value */
            }
        }
        ck_assert_int_eq(eeh_rainflow_finish(&r), 0);
        eeh_rainflow_free(&r);
        ck_assert_int_eq(t.other, 0);
        for (int k = 0; k < 16; k++)
            ck_assert_msg(t.count[k] == expect[k], "%s history: range %d: %.1f cycles, ASTM: %.1f",
                          sampled ? "sampled" : "reversal", k, t.count[k], expect[k]);
    }
}
END_TEST

START_TEST(sinusoid_miner_closed_form)
{
    /* n periods of s(t) = A cos(2 pi t / T), sampled 40 times a period from
     * a peak to a peak: n cycles of range 2 A (2n half cycles, each
     * containing the moving starting point), so Miner's sum on N = (C /
     * ds)^m is n (2 A / C)^m; relative 1e-12 (the rounding of 2n terms).
     * Steel preset (EN 1993-1-9, m = 3, ds_c = 160 MPa at 2e6): C = 160 MPa x
     * (2e6)^(1/3). Below the endurance limit (117.9 MPa) no damage. */
    eeh_params p;
    eeh_params_default(&p);
    SET(&p, "lever.section_modulus", "1e-6");
    SET(&p, "lever.material", "steel");
    eeh_sn_curve sn;
    ck_assert_int_eq(eeh_harv_sn(&p, &sn), 1);
    ck_assert_double_eq_tol(sn.C, 160e6 * cbrt(2e6), 1e-9 * sn.C);
    ck_assert_double_eq_tol(sn.limit, 117.9e6, 0.05e6);
    const int n = 1000, per = 40;
    const double amps[2] = {100e6, 50e6}; /* ranges 200 MPa (damaging), 100 MPa (below the limit) */
    for (int j = 0; j < 2; j++) {
        eeh_miner mi = {.sn = sn};
        eeh_rainflow r;
        eeh_rainflow_init(&r, eeh_miner_sink, &mi);
        for (int i = 0; i <= n * per; i++) eeh_rainflow_add(&r, amps[j] * cos(2 * EEHT_PI * i / per));
        ck_assert_int_eq(eeh_rainflow_finish(&r), 0);
        eeh_rainflow_free(&r);
        double expect = j == 0 ? n * pow(2 * amps[j] / sn.C, sn.m) : 0.0;
        printf("sinusoid range %.0f MPa: %d cycles counted %.1f, damage %.12g (closed form %.12g)\n",
               2 * amps[j] / 1e6, n, mi.cycles, mi.damage, expect);
        ck_assert_double_eq_tol(mi.cycles, n, 1e-12 * n);
        ck_assert_double_eq_tol(mi.range_max, 2 * amps[j], 1e-9 * amps[j]);
        if (j == 0) ck_assert_double_eq_tol(mi.damage, expect, 1e-12 * expect);
        else ck_assert(mi.damage == 0.0);
    }
    /* aluminium: EN 1999-1-3 category 140-7 */
    SET(&p, "lever.material", "aluminium");
    ck_assert_int_eq(eeh_harv_sn(&p, &sn), 1);
    ck_assert(sn.m == 7.0);
    ck_assert_double_eq_tol(2e6 * pow(140e6 / sn.C, 7), 1.0, 1e-12);
    /* no material or no section modulus: no fatigue figures */
    SET(&p, "lever.material", "none");
    ck_assert_int_eq(eeh_harv_sn(&p, &sn), 0);
    SET(&p, "lever.material", "steel");
    SET(&p, "lever.section_modulus", "0");
    ck_assert_int_eq(eeh_harv_sn(&p, &sn), 0);
}
END_TEST

START_TEST(life_from_damage)
{
    /* life_years = 1 / (365.25 x trains_per_day x damage per passage),
     * capped at 1e6 years when no range does damage */
    eeh_summary s;
    eeh_summary_clear(&s);
    s.fatigue_damage = 2e-7;
    eeh_harv_traffic(150.0, &s);
    ck_assert_double_eq_tol(s.damage_per_day, 3e-5, 1e-18);
    ck_assert_double_eq_tol(s.life_years, 1.0 / (365.25 * 3e-5), 1e-9);
    s.fatigue_damage = 0;
    eeh_harv_traffic(150.0, &s);
    ck_assert(s.life_years == EEH_LIFE_YEARS_MAX);
    s.fatigue_damage = NAN;
    eeh_harv_traffic(150.0, &s);
    ck_assert(isnan(s.damage_per_day) && isnan(s.life_years));
}
END_TEST

int main(void)
{
    Suite *s = suite_create("rainflow");
    TCase *tc = tcase_create("core");
    tcase_add_test(tc, astm_worked_example);
    tcase_add_test(tc, sinusoid_miner_closed_form);
    tcase_add_test(tc, life_from_damage);
    suite_add_tcase(s, tc);
    return eeht_run_suite(s);
}
