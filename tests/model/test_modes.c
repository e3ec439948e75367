/* test_modes.c: eeh_modes (eeh/modes.h) against closed forms.
 *
 * Vehicle: the half car is symmetric, so its 10 modes split EXACTLY into
 * independent chains (derivation in the comments below); their frequencies
 * come here from a determinant recurrence and bisection, not LAPACK, and
 * must match the eigenvalues of the assembled model to 1e-9 relative
 * (round-off only). The series-spring one-mass estimate of body bounce and
 * pitch is checked with its stated tolerance. Track and excitation
 * frequencies are closed forms and must match to 1e-12. */
#include <check.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "eeh/modes.h"
#include "testutil.h"

#define PI 3.14159265358979323846

/* det(K - w2 M) of a chain: masses m[0..n-1], spring k[i] joins i and i+1,
 * k[n-1] joins the last mass to ground (continuant recurrence). */
static double chain_det(int n, const double *m, const double *k, double w2)
{
    double Dm2 = 0.0, Dm1 = 1.0; /* D_{i-2}, D_{i-1}; D_0 = 1 */
    for (int i = 0; i < n; i++) {
        double diag = (i > 0 ? k[i - 1] : 0.0) + k[i] - w2 * m[i];
        double off2 = i > 0 ? k[i - 1] * k[i - 1] : 0.0;
        double D = diag * Dm1 - off2 * Dm2;
        Dm2 = Dm1;
        Dm1 = D;
        if (fabs(Dm1) > 1e100) { /* rescale both (the sign is what matters) */
            Dm1 *= 1e-100;
            Dm2 *= 1e-100;
        }
    }
    return Dm1;
}

/* All n frequencies (Hz, ascending) of the chain: sign changes of the
 * determinant on a fine log grid of w2, then bisection. */
static int chain_freqs(int n, const double *m, const double *k, double *f)
{
    int found = 0;
    double lo = 1e-4, prev = chain_det(n, m, k, lo);
    for (double w2 = lo * 1.001; w2 < 1e12 && found < n; w2 *= 1.001) {
        double d = chain_det(n, m, k, w2);
        if ((d > 0) != (prev > 0)) {
            double a = w2 / 1.001, b = w2, da = prev;
            for (int it = 0; it < 200; it++) {
                double c = 0.5 * (a + b), dc = chain_det(n, m, k, c);
                if ((dc > 0) == (da > 0)) {
                    a = c;
                    da = dc;
                } else {
                    b = c;
                }
            }
            f[found++] = sqrt(0.5 * (a + b)) / (2 * PI);
        }
        prev = d;
    }
    return found;
}

static int cmp(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

static size_t group_freqs(const eeh_modes_report *r, int g, double *f)
{
    size_t n = 0;
    for (size_t i = 0; i < r->n; i++)
        if (r->e[i].group == g) f[n++] = r->e[i].f;
    return n;
}

static const eeh_mode_entry *find(const eeh_modes_report *r, const char *label)
{
    for (size_t i = 0; i < r->n; i++)
        if (strncmp(r->e[i].label, label, strlen(label)) == 0) return &r->e[i];
    return NULL;
}

static void modes_of(const eeh_params *p, eeh_modes_report *r)
{
    eeh_error err = {0};
    eeh_status st = eeh_modes(p, r, &err);
    ck_assert_msg(st == EEH_OK, "%s", err.msg);
}

START_TEST(vehicle_modes_split_into_exact_chains)
{
    eeh_params p;
    eeh_params_default(&p);
    eeh_modes_report r;
    modes_of(&p, &r);
    double fv[16];
    ck_assert_uint_eq(group_freqs(&r, EEH_MODE_VEHICLE, fv), 10);
    /* half-car values (model/assemble.c) */
    double mc = 0.5 * p.car_mass, jc = 0.5 * p.car_inertia, mt = 0.5 * p.bogie_mass, jt = 0.5 * p.bogie_inertia,
           mw = 0.5 * p.wheelset_mass, k1 = 0.5 * p.k_primary, k2 = 0.5 * p.k_secondary, kh = r.contact_k;
    double lc = p.half_bogie_spacing, lt = p.half_axle_spacing;
    ck_assert(kh > 1e8);
    /* bounce: body z, both bogies z = a, all wheels b:
     *   T = mc z'^2/2 + 2 mt a'^2/2 + 4 mw b'^2/2,
     *   V = 2 k2 (a - z)^2/2 + 4 k1 (b - a)^2/2 + 4 kh b^2/2;
     * body pitch: y = lc phi, bogies +-a, wheels +-b (front/rear): the same
     *   with mc -> jc / lc^2;
     * bogie pitch (each bogie alone, twice): y = lt theta, its wheels +-c:
     *   T = (jt / lt^2) y'^2/2 + 2 mw c'^2/2, V = 2 k1 (c - y)^2/2 + 2 kh c^2/2. */
    double ref[10];
    int n = 0;
    double mb[3] = {mc, 2 * mt, 4 * mw}, kb[3] = {2 * k2, 4 * k1, 4 * kh};
    n += chain_freqs(3, mb, kb, ref + n);
    double mp[3] = {jc / (lc * lc), 2 * mt, 4 * mw};
    n += chain_freqs(3, mp, kb, ref + n);
    double mq[2] = {jt / (lt * lt), 2 * mw}, kq[2] = {2 * k1, 2 * kh};
    n += chain_freqs(2, mq, kq, ref + n);
    n += chain_freqs(2, mq, kq, ref + n);
    ck_assert_int_eq(n, 10);
    qsort(ref, 10, sizeof *ref, cmp);
    for (int i = 0; i < 10; i++)
        ck_assert_msg(fabs(fv[i] / ref[i] - 1) < 1e-9, "mode %d: %.12g vs chain %.12g Hz", i, fv[i], ref[i]);

    /* labels from the dominant DOF */
    ck_assert_msg(strncmp(r.e[0].label, "body bounce", 11) == 0, "%s", r.e[0].label);
    ck_assert_msg(strncmp(r.e[1].label, "body pitch", 10) == 0, "%s", r.e[1].label);
    ck_assert(strncmp(r.e[2].label, "bogie bounce", 12) == 0);
    ck_assert(strncmp(r.e[9].label, "wheelsets on contact", 20) == 0);

    /* one-mass estimate with the springs in series (bogies and wheels
     * massless): f = sqrt(k_eq / mc) / (2 pi). The bogie mass lowers the
     * true frequency; tolerance 3 % (measured 0.65 % bounce, 0.78 % pitch at
     * Table 2 values). */
    double keq = 1.0 / (1.0 / (2 * k2) + 1.0 / (4 * k1) + 1.0 / (4 * kh));
    double fb = sqrt(keq / mc) / (2 * PI), fp = sqrt(keq * lc * lc / jc) / (2 * PI);
    ck_assert_msg(fabs(r.e[0].f / fb - 1) < 0.03, "body bounce %g vs series estimate %g Hz", r.e[0].f, fb);
    ck_assert_msg(fabs(r.e[1].f / fp - 1) < 0.03, "body pitch %g vs series estimate %g Hz", r.e[1].f, fp);
    printf("body bounce %.5g Hz (series estimate %.5g), pitch %.5g Hz (%.5g)\n", r.e[0].f, fb, r.e[1].f, fp);
}
END_TEST

START_TEST(wheelset_and_loads)
{
    eeh_params p;
    eeh_params_default(&p);
    p.vehicle_kind = EEH_VEH_WHEELSET;
    p.wheel_load = 80e3;
    eeh_modes_report r;
    modes_of(&p, &r);
    double f[16];
    ck_assert_uint_eq(group_freqs(&r, EEH_MODE_VEHICLE, f), 1);
    /* one mass on one spring: exact to round-off */
    double ref = sqrt(r.contact_k / (0.5 * p.wheelset_mass)) / (2 * PI);
    ck_assert_msg(fabs(f[0] / ref - 1) < 1e-12, "%g vs %g", f[0], ref);
    p.vehicle_kind = EEH_VEH_LOADS;
    modes_of(&p, &r);
    ck_assert_uint_eq(group_freqs(&r, EEH_MODE_VEHICLE, f), 0);
}
END_TEST

START_TEST(track_closed_forms)
{
    eeh_params p;
    eeh_params_default(&p);
    eeh_modes_report r;
    double f[16];
    double mr = p.rail_mass * p.spacing;

    /* one layer: rail of one bay on its pad, sqrt(k / m) / (2 pi), to 1e-12 */
    p.layers = 1;
    modes_of(&p, &r);
    const eeh_mode_entry *e = find(&r, "rail on pad");
    ck_assert_ptr_nonnull(e);
    double f1 = sqrt(p.pad_k / mr) / (2 * PI);
    ck_assert_msg(fabs(e->f / f1 - 1) < 1e-12, "%g vs %g", e->f, f1);

    /* two layers: det([kp - w2 mr, -kp; -kp, kp + k2 - w2 m1]) = 0,
     * a w2^2 - b w2 + c = 0, to 1e-9 (quadratic formula round-off) */
    p.layers = 2;
    modes_of(&p, &r);
    size_t nt = group_freqs(&r, EEH_MODE_TRACK, f);
    ck_assert_uint_eq(nt, 4); /* 2 chain + pinned-pinned + P2 */
    double a = mr * p.mass1, b = p.pad_k * p.mass1 + (p.pad_k + p.k2) * mr, c = p.pad_k * p.k2;
    double disc = sqrt(b * b - 4 * a * c);
    double lo = sqrt((b - disc) / (2 * a)) / (2 * PI), hi = sqrt((b + disc) / (2 * a)) / (2 * PI);
    ck_assert_msg(fabs(f[0] / lo - 1) < 1e-9 && fabs(f[1] / hi - 1) < 1e-9, "%g %g vs %g %g", f[0], f[1], lo, hi);

    /* pinned-pinned: (pi/s)^2 sqrt(EI/m) / (2 pi), exact formula (1e-12) */
    e = find(&r, "pinned-pinned");
    ck_assert_ptr_nonnull(e);
    double fpp = (PI / p.spacing) * (PI / p.spacing) * sqrt(p.rail_EI / p.rail_mass) / (2 * PI);
    ck_assert_msg(fabs(e->f / fpp - 1) < 1e-12, "%g vs %g", e->f, fpp);

    /* point stiffness: static solve of the discrete model at the observation
     * point against Zimmermann's continuous foundation 2 k_f / beta: within
     * 3 % (measured 0.8 % at mid-bay, default slab track) */
    ck_assert_msg(fabs(r.point_stiffness / r.point_stiffness_zimmermann - 1) < 0.03, "%g vs %g", r.point_stiffness,
                  r.point_stiffness_zimmermann);
    /* P2: 0.5 M_w on k_point in series with k_h, exact (1e-12) */
    e = find(&r, "P2");
    ck_assert_ptr_nonnull(e);
    double keff = 1.0 / (1.0 / r.point_stiffness + 1.0 / r.contact_k);
    double fp2 = sqrt(keff / (0.5 * p.wheelset_mass)) / (2 * PI);
    ck_assert_msg(fabs(e->f / fp2 - 1) < 1e-12, "%g vs %g", e->f, fp2);
    printf("track: %g %g Hz (chain), pinned-pinned %g Hz, P2 %g Hz, k_point %g (Zimmermann %g) N/m\n", f[0], f[1], fpp,
           e->f, r.point_stiffness, r.point_stiffness_zimmermann);

    /* three layers: three chain frequencies */
    p.layers = 3;
    modes_of(&p, &r);
    ck_assert_uint_eq(group_freqs(&r, EEH_MODE_TRACK, f), 5);
}
END_TEST

START_TEST(excitation_exact_and_lever)
{
    eeh_params p;
    eeh_params_default(&p);
    eeh_modes_report r;
    modes_of(&p, &r);
    double v = p.speed, lt2 = 2 * p.half_axle_spacing, lc2 = 2 * p.half_bogie_spacing;
    struct {
        const char *label;
        double f;
    } ref[] = {{"axle passing", v / lt2},
               {"bogie passing", v / lc2},
               {"car passing", v / (lc2 + lt2)},
               {"support passing", v / p.spacing},
               {"irregularity band low", v / p.irr_lambda_max},
               {"irregularity band high", v / p.irr_lambda_min}};
    for (size_t i = 0; i < sizeof ref / sizeof ref[0]; i++) {
        const eeh_mode_entry *e = find(&r, ref[i].label);
        ck_assert_msg(e && e->group == EEH_MODE_EXCITATION, "%s missing", ref[i].label);
        ck_assert_msg(fabs(e->f / ref[i].f - 1) < 1e-12, "%s: %g vs %g", ref[i].label, e->f, ref[i].f);
    }
    /* lever: exactly eeh_lever_modes (default mount = lever) */
    double fl[3], f[16];
    eeh_error err = {0};
    ck_assert(eeh_lever_modes(&p, fl, 3, &err) == EEH_OK);
    ck_assert_uint_eq(group_freqs(&r, EEH_MODE_LEVER, f), 3);
    for (int i = 0; i < 3; i++) ck_assert(f[i] == fl[i]);
    /* no lever, no lever group; speed 0: nothing passes (NAN) */
    p.mount = EEH_MOUNT_NONE;
    p.speed = 0;
    p.duration = 0.1;
    modes_of(&p, &r);
    ck_assert_uint_eq(group_freqs(&r, EEH_MODE_LEVER, f), 0);
    ck_assert(isnan(find(&r, "axle passing")->f));
}
END_TEST

int main(void)
{
    Suite *s = suite_create("modes");
    TCase *tc = tcase_create("core");
    tcase_set_timeout(tc, 120);
    tcase_add_test(tc, vehicle_modes_split_into_exact_chains);
    tcase_add_test(tc, wheelset_and_loads);
    tcase_add_test(tc, track_closed_forms);
    tcase_add_test(tc, excitation_exact_and_lever);
    suite_add_tcase(s, tc);
    return eeht_run_suite(s);
}
