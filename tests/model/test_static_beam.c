/* test_static_beam.c: verification test 1 (issue 2) - a stationary point
 * load on the rail on discrete pads over rigid ground (track.layers = 1,
 * vehicle.kind = loads, one load, speed 0).
 *
 * References:
 * (a) a direct dense solve of the discrete model, with the stiffness matrix
 *     assembled independently here (Hermite beam elements on the model's
 *     node positions, pad springs at the supports) and Gaussian elimination;
 *     the model's skyline K is also compared entry by entry with it;
 * (b) Zimmermann's closed form for a beam on a continuous Winkler foundation
 *     of modulus k = pad_k / spacing:
 *         w(x) = P beta / (2 k) e^{-beta x} (cos beta x + sin beta x),
 *         beta = (k / (4 EI))^(1/4)
 *     (e.g. Esveld, Modern Railway Track, 2nd ed., Sec. 5.4).
 * The FE model with Hermite elements is exact at the nodes for nodal loads on
 * a statically loaded beam, so (a) is a pure check of assembly and solver. */
#include <float.h>

#include "testutil.h"

/* Build the track-only model with one load standing at observe.offset. */
static eeh_model *make_model(const char *offset, const char *margin)
{
    eeh_params p;
    eeht_params_track(&p);
    SET(&p, "track.layers", "1");
    SET(&p, "vehicle.kind", "loads");
    SET(&p, "vehicle.n_loads", "1");
    SET(&p, "vehicle.speed", "0");
    SET(&p, "solver.duration", "0.01");
    SET(&p, "observe.offset", offset);
    SET(&p, "track.end_margin", margin);
    eeh_model *m = NULL;
    eeh_error err = {0};
    ck_assert_msg(eeh_model_create(&p, &m, &err) == EEH_OK, "%s", err.msg);
    ck_assert_uint_eq(m->n, 2 * m->n_nodes); /* one layer: only (w, theta) per node */
    return m;
}

static double *static_solution(const eeh_model *m)
{
    double *q = malloc(m->n * sizeof *q), P[4];
    eeh_error err = {0};
    ck_assert_msg(eeh_model_static(m, q, P, &err) == EEH_OK, "%s", err.msg);
    ck_assert_double_eq(P[0], m->P0);
    return q;
}

static double zim_beta(const eeh_params *p) { return pow(p->pad_k / p->spacing / (4.0 * p->rail_EI), 0.25); }
static double zim_w0(const eeh_params *p, double P) { return P * zim_beta(p) / (2.0 * p->pad_k / p->spacing); }

/* Independent assembly of the discrete model's stiffness (column-major). */
static double *independent_K(const eeh_model *m)
{
    const eeh_params *p = &m->p;
    size_t n = m->n;
    double *K = calloc(n * n, sizeof *K);
    ck_assert_ptr_nonnull(K);
    for (size_t e = 0; e + 1 < m->n_nodes; e++) {
        double h = m->node_x[e + 1] - m->node_x[e], c = p->rail_EI / (h * h * h);
        double ke[4][4] = {{12, 6 * h, -12, 6 * h},
                           {6 * h, 4 * h * h, -6 * h, 2 * h * h},
                           {-12, -6 * h, 12, -6 * h},
                           {6 * h, 2 * h * h, -6 * h, 4 * h * h}};
        size_t d[4] = {2 * e, 2 * e + 1, 2 * e + 2, 2 * e + 3};
        for (int a = 0; a < 4; a++)
            for (int b = 0; b < 4; b++) K[d[a] + d[b] * n] += c * ke[a][b];
    }
    for (size_t i = 0; i < m->n_nodes; i++) {
        double xs = m->node_x[i] / p->spacing;
        if (fabs(xs - nearbyint(xs)) < 1e-9) K[2 * i + 2 * i * n] += p->pad_k;
    }
    return K;
}

START_TEST(static_matches_dense_solve)
{
    const char *offsets[2] = {"0", "0.3"}; /* load over a support, and mid-bay */
    for (int c = 0; c < 2; c++) {
        eeh_model *m = make_model(offsets[c], "6");
        size_t n = m->n;
        ck_assert_uint_eq(m->node_dof[m->obs_node], 2 * m->obs_node);
        /* the model's K equals the independent assembly entry by entry
         * (round-off only: 1e-12 of the largest entry) */
        double *Ki = independent_K(m), *Km = eeht_dense(m, m->K), kmax = 0, dk = 0;
        for (size_t i = 0; i < n * n; i++) {
            if (fabs(Ki[i]) > kmax) kmax = fabs(Ki[i]);
            if (fabs(Ki[i] - Km[i]) > dk) dk = fabs(Ki[i] - Km[i]);
        }
        ck_assert_msg(dk <= 1e-12 * kmax, "K differs from the independent assembly by %g (max %g)", dk, kmax);
        /* dense solve of K q = P e_obs */
        double *b = calloc(n, sizeof *b);
        b[m->node_dof[m->obs_node]] = m->P0;
        ck_assert_int_eq(eeht_gauss_solve(n, Ki, b), 0);
        double *q = static_solution(m), wmax = 0, dmax = 0;
        for (size_t i = 0; i < n; i += 2) {
            if (fabs(b[i]) > wmax) wmax = fabs(b[i]);
            if (fabs(q[i] - b[i]) > dmax) dmax = fabs(q[i] - b[i]);
        }
        /* Tolerance 0.1 % of the peak deflection (issue 2); both are direct
         * solves of the same linear system, so the difference is round-off. */
        printf("offset %s: w(load) = %.6e m, dense %.6e m, max |diff| = %.3g m (%.2g of peak)\n", offsets[c],
               q[m->node_dof[m->obs_node]], b[m->node_dof[m->obs_node]], dmax, dmax / wmax);
        ck_assert_msg(dmax <= 1e-3 * wmax, "static solve differs from dense solve by %g m (peak %g m)", dmax, wmax);
        free(b);
        free(q);
        free(Ki);
        free(Km);
        eeh_model_destroy(m);
    }
}
END_TEST

START_TEST(deflection_vs_zimmermann)
{
    /* The discrete supports make the deflection under the load depend on where
     * it stands: over a support it is below, mid-bay above the continuous
     * value. For this track (beta s = 0.84) measured: -0.5 % over a support,
     * +0.9 % mid-bay. Tolerance 2 % (discrete vs continuous support; issue 2
     * asks for "a few %"). */
    const char *offsets[2] = {"0", "0.3"};
    double w[2];
    for (int c = 0; c < 2; c++) {
        eeh_model *m = make_model(offsets[c], "6");
        double *q = static_solution(m);
        double w0 = zim_w0(&m->p, m->P0);
        w[c] = q[m->node_dof[m->obs_node]];
        printf("offset %s: w = %.5e m, Zimmermann w0 = %.5e m, ratio %.4f (beta = %.4f 1/m)\n", offsets[c], w[c], w0,
               w[c] / w0, zim_beta(&m->p));
        ck_assert_msg(fabs(w[c] / w0 - 1) < 0.02, "w/w0 = %g at offset %s", w[c] / w0, offsets[c]);
        free(q);
        eeh_model_destroy(m);
    }
    ck_assert(w[0] < w[1]); /* over a support stiffer than mid-bay */
}
END_TEST

START_TEST(influence_line_shape)
{
    /* Deflection line under a mid-bay load at distances x = 0.3 ... 2.4 m
     * (beta x up to 3.3, past the first zero of the closed form at
     * beta x = 3 pi / 4) against w0 e^{-beta x}(cos beta x + sin beta x).
     * Tolerance: 1 % of w0 at every point (measured worst 0.44 %, at x = 0.6 m;
     * the discrete-support error is of the same size as under the load;
     * relative errors near the zero crossing would be meaningless), and the mean over both sides of the load is used so the
     * check is about the shape, not the (tiny) end asymmetry. */
    eeh_model *m = make_model("0.3", "6");
    double *q = static_solution(m);
    const eeh_params *p = &m->p;
    double b = zim_beta(p), w0 = zim_w0(p, m->P0), worst = 0;
    size_t io = m->obs_node;
    for (size_t k = 1; k <= 8; k++) {
        double x = 0.3 * (double)k;
        /* nodes at obs +- x */
        size_t ip = io, im = io;
        for (size_t i = 0; i < m->n_nodes; i++) {
            if (fabs(m->node_x[i] - (m->obs_x + x)) < 1e-9) ip = i;
            if (fabs(m->node_x[i] - (m->obs_x - x)) < 1e-9) im = i;
        }
        ck_assert(ip != io && im != io);
        double wfe = 0.5 * (q[m->node_dof[ip]] + q[m->node_dof[im]]);
        double wz = w0 * exp(-b * x) * (cos(b * x) + sin(b * x));
        double e = fabs(wfe - wz) / w0;
        if (e > worst) worst = e;
        printf("x = %.1f m: w = %+.4e m, closed form %+.4e m, |diff|/w0 = %.4f\n", x, wfe, wz, e);
        ck_assert_msg(e < 0.01, "influence line at x = %g m off by %g of w0", x, e);
    }
    printf("worst influence-line error %.4f of w0\n", worst);
    free(q);
    eeh_model_destroy(m);
}
END_TEST


/* Issue 20, item 12: a long rail (the track of `eeh simulate --set
 * eeh.count=8 --set eeh.pitch=100`, ~700 m of rail; here without the
 * harvester, as its no-EEH companion run) failed "static solve did not
 * converge: relative residual 1 after 60 Newton iterations": far from the
 * wheels the static bowl decays below the underflow threshold and the
 * componentwise relative residual of those equations, subnormal over
 * subnormal, stayed 1 (src/model/static.c). Now it converges, the tail is
 * checked to reach the underflow level (so this test exercises that case),
 * and the wheel-rail forces equal those on the default (~40 m) rail, the
 * same vehicle on the same track: the rail beyond decays as e^{-beta x}
 * (beta = 1.3 /m, e^{-beta 20 m} ~ 5e-12), so the two agree to round-off.
 * Tolerance 1e-9 of the static wheel load (measured: see the printout). */
START_TEST(long_rail_converges)
{
    double P[2][64];
    int nw[2];
    for (int c = 0; c < 2; c++) {
        eeh_params p;
        eeht_params_track(&p);
        if (c) {
            SET(&p, "eeh.count", "8");
            SET(&p, "eeh.pitch", "100");
        }
        eeh_model *m = NULL;
        eeh_error err = {0};
        ck_assert_msg(eeh_model_create(&p, &m, &err) == EEH_OK, "%s", err.msg);
        ck_assert_int_le(m->n_wheels, 64);
        double *q = malloc(m->n * sizeof *q);
        ck_assert_msg(eeh_model_static(m, q, P[c], &err) == EEH_OK, "%zu DOFs: %s", m->n, err.msg);
        nw[c] = m->n_wheels;
        double qmax = 0, qmin = INFINITY;
        for (size_t i = 0; i < m->n; i++) {
            qmax = fmax(qmax, fabs(q[i]));
            if (i < m->vstart) qmin = fmin(qmin, fabs(q[i]));
        }
        printf("%s rail: %zu DOFs, max |q| %.3e, min |q| on the track %.3e\n", c ? "long" : "default", m->n, qmax,
               qmin);
        if (c) ck_assert_msg(qmin < DBL_MIN, "the long rail's tail does not reach the underflow level (%g)", qmin);
        free(q);
        eeh_model_destroy(m);
    }
    ck_assert_int_eq(nw[0], nw[1]);
    double worst = 0;
    for (int w = 0; w < nw[0]; w++) worst = fmax(worst, fabs(P[1][w] - P[0][w]) / P[0][w]);
    printf("long vs default rail: wheel forces differ by %.3g relative at most\n", worst);
    ck_assert_msg(worst <= 1e-9, "wheel forces differ by %g relative", worst);
}
END_TEST

int main(void)
{
    Suite *s = suite_create("static_beam");
    TCase *tc = tcase_create("core");
    tcase_add_test(tc, static_matches_dense_solve);
    tcase_add_test(tc, deflection_vs_zimmermann);
    tcase_add_test(tc, influence_line_shape);
    tcase_add_test(tc, long_rail_converges);
    suite_add_tcase(s, tc);
    return eeht_run_suite(s);
}
