/* test_shaker.c: the shaker test (run.kind = shaker) against the closed-form
 * frequency response of the linear base-excited oscillator. */
#include <check.h>
#include <complex.h>
#include <math.h>
#include <stdio.h>

#include "eeh/evaluate.h"
#include "testutil.h"

#define PI 3.14159265358979323846

static void shaker_params(eeh_params *p)
{
    eeh_params_default(p);
    p->run_kind = EEH_RUN_SHAKER;
    p->shaker_mass = 0.02;
    p->shaker_k = 40.0;
    p->shaker_c = 0.05;
    p->shaker_frequency = 10.0;
    p->shaker_amplitude = 0.004;
    p->Bl = 2.0;
    p->R_internal = 10.0;
    p->R_load = 10.0;
}

/* m z'' + c z' + k z + B l I = m w^2 Y sin wt, L I' + R I = B l z':
 * Z = m w^2 Y / (k - m w^2 + i w c + i w (B l)^2 / (R + i w L)),
 * peak EMF = B l w |Z|, peak load voltage = R_l B l w |Z| / |R + i w L|. */
static void closed(const eeh_params *p, double *emf, double *uload, double *z)
{
    double w = 2 * PI * p->shaker_frequency, m = p->shaker_mass, R = p->R_internal + p->R_load;
    double complex zc = R + I * w * p->inductance;
    double complex den = p->shaker_k - m * w * w + I * w * p->shaker_c + I * w * p->Bl * p->Bl / zc;
    double Z = cabs(m * w * w * p->shaker_amplitude / den);
    *z = Z;
    *emf = p->Bl * w * Z;
    *uload = p->R_load * p->Bl * w * Z / cabs(zc);
}

START_TEST(linear_response)
{
    /* Reference: the closed form above; tolerance 1 % (issue 3,
     * verification 4). The residual transient after 60 cycles is below
     * exp(-zeta w_n t) ~ 1e-20 here (zeta = 0.14) and RK4 at 400 steps per
     * period is accurate to ~1e-7, so the real margin is large. */
    const double Ls[2] = {0.0, 0.05};
    for (int k = 0; k < 2; k++) {
        eeh_params p;
        shaker_params(&p);
        p.inductance = Ls[k];
        eeh_summary s;
        eeh_error err = {0};
        ck_assert_msg(eeh_evaluate(NULL, &p, NULL, &s, &err) == EEH_OK, "%s", err.msg);
        double emf, ul, z;
        closed(&p, &emf, &ul, &z);
        printf("shaker L = %g H: EMF peak %.6g V (closed form %.6g), load %.6g V (%.6g), |z| %.6g m (%.6g), P %.4g W\n",
               Ls[k], s.voltage_oc_peak, emf, s.shaker_voltage_peak, ul, s.shaker_rel_amp, z, s.shaker_power);
        ck_assert_double_le(fabs(s.voltage_oc_peak / emf - 1), 0.01);
        ck_assert_double_le(fabs(s.shaker_voltage_peak / ul - 1), 0.01);
        ck_assert_double_le(fabs(s.shaker_rel_amp / z - 1), 0.01);
        /* mean power of a harmonic current: R |I|^2 / 2 */
        double Ipk = ul / p.R_load;
        ck_assert_double_le(fabs(s.shaker_power / (0.5 * (p.R_internal + p.R_load) * Ipk * Ipk) - 1), 0.01);
    }
}
END_TEST

START_TEST(voltage_proportional_to_amplitude)
{
    /* Reference: linearity (paper Eq. 6 and the Fig. 7 trend): the voltage
     * at 16 mm is 4 times that at 4 mm; tolerance 1e-6 relative (the same
     * step sequence scaled). With the scope's 10 Mohm as the load, the coil
     * voltage is the open-circuit EMF (within 1e-5). */
    eeh_params p;
    shaker_params(&p);
    p.R_load = 1e7;
    eeh_summary a, b;
    eeh_error err = {0};
    ck_assert_int_eq(eeh_evaluate(NULL, &p, NULL, &a, &err), EEH_OK);
    p.shaker_amplitude = 0.016;
    ck_assert_int_eq(eeh_evaluate(NULL, &p, NULL, &b, &err), EEH_OK);
    printf("shaker 4 mm: %.6g V, 16 mm: %.6g V (ratio %.8g)\n", a.shaker_voltage_peak, b.shaker_voltage_peak,
           b.shaker_voltage_peak / a.shaker_voltage_peak);
    ck_assert_double_le(fabs(b.shaker_voltage_peak / a.shaker_voltage_peak - 4.0), 4e-6);
    ck_assert_double_le(fabs(a.shaker_voltage_peak / a.voltage_oc_peak - 1), 1e-5);
}
END_TEST

int main(void)
{
    Suite *s = suite_create("shaker");
    TCase *tc = tcase_create("core");
    tcase_add_test(tc, linear_response);
    tcase_add_test(tc, voltage_proportional_to_amplitude);
    suite_add_tcase(s, tc);
    return eeht_run_suite(s);
}
