/* test_harmonic.c: verification test 7 (issue 2) - under a harmonic
 * irregularity of wavelength lambda the wheel-rail force oscillates at the
 * passing frequency v / lambda.
 *
 * Reference: f = v / lambda (kinematics). Measured: the peak of the DFT
 * magnitude of each wheel's force over the evaluation window, mean removed
 * (rectangular window, bin width 1 / T_window = 3.15 Hz for the default car
 * at 300 km/h). Tolerance: one frequency bin (issue 2).
 * Problem: default car, 300 km/h, slab track, eeh.mount = none, amplitude
 * 0.1 mm (force swing well inside contact), wavelengths 1.5 m (55.6 Hz) and
 * 4 m (20.8 Hz); neither is a multiple of the support-passing wavelength
 * 0.6 m, so the parametric excitation (138.9 Hz) cannot be mistaken for it. */
#include "testutil.h"

static void check_wavelength(const char *lambda)
{
    eeh_params p;
    eeh_params_default(&p);
    SET(&p, "eeh.mount", "none");
    SET(&p, "irregularity.kind", "harmonic");
    SET(&p, "irregularity.amplitude", "1e-4");
    SET(&p, "irregularity.wavelength", lambda);
    eeh_error err = {0};
    eeh_trace tr = {0};
    eeh_summary s;
    ck_assert_msg(eeh_run(&p, &tr, &s, &err) == EEH_OK, "%s", err.msg);
    ck_assert(s.contact_lost == 0);
    int ct = eeh_trace_channel(&tr, "t");
    /* window samples */
    size_t i0 = tr.n_samples, i1 = 0;
    for (size_t i = 0; i < tr.n_samples; i++) {
        double t = eeh_trace_at(&tr, i, ct);
        if (t >= s.window_start - 1e-12 && t <= s.window_end + 1e-12) {
            if (i < i0) i0 = i;
            i1 = i;
        }
    }
    size_t N = i1 - i0 + 1;
    ck_assert(N > 1000);
    double df = 1.0 / ((double)N * p.dt), f = p.speed / p.irr_wavelength;
    double *x = malloc(N * sizeof *x);
    for (int w = 0; w < 4; w++) {
        static const char *const names[4] = {"F_w1", "F_w2", "F_w3", "F_w4"};
        int c = eeh_trace_channel(&tr, names[w]);
        ck_assert(c >= 0);
        double mean = 0;
        for (size_t i = 0; i < N; i++) mean += (x[i] = eeh_trace_at(&tr, i0 + i, c));
        mean /= (double)N;
        size_t kbest = 0;
        double best = -1;
        for (size_t k = 1; k < N / 2; k++) {
            double re = 0, im = 0;
            for (size_t i = 0; i < N; i++) {
                double ph = 2 * EEHT_PI * (double)(k * i % N) / (double)N;
                re += (x[i] - mean) * cos(ph);
                im -= (x[i] - mean) * sin(ph);
            }
            double mag = re * re + im * im;
            if (mag > best) {
                best = mag;
                kbest = k;
            }
        }
        double fpeak = (double)kbest * df;
        printf("lambda %s m, %s: peak %.2f Hz (amplitude ~%.0f N), v/lambda = %.2f Hz, bin %.2f Hz\n", lambda,
               names[w], fpeak, 2 * sqrt(best) / (double)N, f, df);
        ck_assert_msg(fabs(fpeak - f) <= df, "%s: spectral peak %g Hz, expected %g Hz (bin %g Hz)", names[w], fpeak,
                      f, df);
    }
    free(x);
    eeh_trace_destroy(&tr);
}

START_TEST(force_oscillates_at_passing_frequency)
{
    check_wavelength("1.5");
    check_wavelength("4");
}
END_TEST

START_TEST(contact_loss_is_clipped_and_reported)
{
    /* A 1 m, 0.5 mm harmonic at 300 km/h (83 Hz, rail acceleration ~14 g)
     * unloads the wheels completely: the force is clipped at zero (no
     * tension, issue 2 item 3) and the loss is reported. Exact checks: no
     * negative sample, force_min = 0, contact_lost = 1, loss_samples > 0. */
    eeh_params p;
    eeh_params_default(&p);
    SET(&p, "eeh.mount", "none");
    SET(&p, "irregularity.kind", "harmonic");
    SET(&p, "irregularity.amplitude", "5e-4");
    SET(&p, "irregularity.wavelength", "1");
    eeh_error err = {0};
    eeh_trace tr = {0};
    eeh_summary s;
    ck_assert_msg(eeh_run(&p, &tr, &s, &err) == EEH_OK, "%s", err.msg);
    int c = eeh_trace_channel(&tr, "F_w1");
    size_t zero = 0;
    for (size_t i = 0; i < tr.n_samples; i++)
        for (int w = 0; w < 4; w++) {
            double f = eeh_trace_at(&tr, i, c + w);
            ck_assert_msg(f >= 0, "tensile contact force %g N", f);
            zero += f == 0;
        }
    printf("loss: force_max %.0f N, force_min %g N, loss samples %g, zero-force samples %zu\n", s.force_max,
           s.force_min, s.loss_samples, zero);
    ck_assert(s.contact_lost == 1);
    ck_assert(s.force_min == 0);
    ck_assert(s.loss_samples > 0);
    eeh_trace_destroy(&tr);
}
END_TEST

int main(void)
{
    Suite *s = suite_create("harmonic");
    TCase *tc = tcase_create("core");
    tcase_add_test(tc, force_oscillates_at_passing_frequency);
    tcase_add_test(tc, contact_loss_is_clipped_and_reported);
    suite_add_tcase(s, tc);
    return eeht_run_suite(s);
}
