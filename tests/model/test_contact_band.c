/* test_contact_band.c: the banded contact Newton of a train (model/contact.h,
 * eeh_contact_solve with a band; linalg/dense.h, eeh_small_band_solve).
 *
 * 1. eeh_small_band_solve against eeh_small_solve (dense, partial pivoting)
 *    on a banded J = I + diag(k) F of the kind the contact Newton forms (F
 *    symmetric positive definite, some k = 0): the two eliminations differ
 *    by round-off only; tolerance 1e-13 of the solution's largest entry
 *    (measured 0: the dense one pivots on the diagonal here as well).
 * 2. The contact forces of a 3-car train (12 wheels) at one instant, with
 *    the real flexibility: F_ij = beta dt^2 u_i^T A0^-1 u_j from full
 *    column solves of the track-only Newmark matrix A0 (eeh_sky_unit_solve),
 *    loads that vary from wheel to wheel and one wheel out of contact. The
 *    dense Newton on the whole F (the reference) against the banded one on
 *    F cut as the integrator cuts it: within a car every entry, between
 *    cars only where an entry exceeds 2^-60 of its row's largest (the
 *    column supports' cut, solve/colcache.h), contiguous outwards from the
 *    car. Every dropped entry is below 2^-60 (8.7e-19) of the diagonal, so
 *    the forces must agree to round-off of the Newton's converged forces:
 *    tolerance 1e-9 of P0 (the residual test is 1e-10 P0; measured 0: the
 *    Newton's steps are diagonally dominant, so the dense elimination
 *    pivots on the diagonal too). The band must also be narrower than the train (cars
 *    2 m and more apart do not all reach each other), or the test would
 *    not exercise the band. */
#include "linalg/dense.h"
#include "linalg/skyline.h"
#include "model/contact.h"
#include "testutil.h"

START_TEST(band_solve_matches_dense)
{
    enum { N = 12, P = 3, Q = 2 };
    double J[N * N], D[N * N], b[N], x[N];
    for (int r = 0; r < N; r++) {
        double k = r % 5 == 3 ? 0.0 : 0.7 + 0.1 * r; /* one in five out of contact */
        for (int c = 0; c < N; c++) {
            double f = c - r <= Q && r - c <= P ? exp(-0.9 * abs(r - c)) * (1.0 + 0.05 * ((r + c) % 3)) : 0.0;
            J[r * N + c] = (r == c) + k * f;
        }
        b[r] = sin(1.0 + r);
    }
    memcpy(D, J, sizeof D);
    memcpy(x, b, sizeof x);
    ck_assert_int_eq(eeh_small_solve(N, D, x), 0);
    ck_assert_int_eq(eeh_small_band_solve(N, P, Q, J, b), 0);
    double rel = eeht_rel_diff(N, b, x);
    printf("band solve: %.2e of the largest entry from the dense solve\n", rel);
    ck_assert_msg(rel <= 1e-13, "band solve off the dense one by %g", rel);
}
END_TEST

START_TEST(train_forces_band_equal_dense)
{
    eeh_params p;
    eeh_params_default(&p);
    SET(&p, "eeh.mount", "none");
    SET(&p, "vehicle.cars", "3");
    eeh_model *m;
    eeh_error err = {0};
    ck_assert_msg(eeh_model_create(&p, &m, &err) == EEH_OK, "%s", err.msg);
    const int nw = m->n_wheels, per_car = 4;
    ck_assert_int_eq(nw, 12);
    const size_t n = m->n;
    const double bdt2 = p.newmark_beta * p.dt * p.dt, gdt = p.newmark_gamma * p.dt;
    double *A = malloc(m->prof.nnz * sizeof *A), *dinv = malloc(n * sizeof *dinv), *c = malloc(n * sizeof *c);
    double *y = calloc((size_t)nw * n, sizeof *y);
    size_t *reach = malloc(n * sizeof *reach);
    ck_assert(A && dinv && c && y && reach);
    for (size_t i = 0; i < m->prof.nnz; i++) A[i] = m->M[i] + gdt * m->C[i] + bdt2 * m->K[i];
    ck_assert_uint_eq(eeh_sky_factor_inv(&m->prof, A, dinv), 0);
    eeh_sky_reach(&m->prof, reach);
    eeh_cgeom g[12];
    eeh_model_contacts(m, 0.05, g); /* the train part way along */
    /* y_j = A0^-1 u_j by full column solves */
    for (int j = 0; j < nw; j++) {
        double *yj = y + (size_t)j * n;
        for (int l = 0; l < 5; l++) {
            size_t d = l < 4 ? g[j].rdof[l] : m->wheel[j].dof;
            double w = l < 4 ? g[j].N[l] : -1.0;
            eeh_sky_unit_solve(&m->prof, A, dinv, d, reach[d], c);
            for (size_t i = 0; i < n; i++) yj[i] += w * c[i];
        }
    }
    double F[144], Fb[144], ub[12], P0[12], Pd[12], Pb[12], kd[12], kb[12];
    double *work = malloc(eeh_contact_work_size(nw) * sizeof *work);
    int band[24];
    ck_assert_ptr_nonnull(work);
    for (int i = 0; i < nw; i++)
        for (int j = 0; j < nw; j++) F[i * nw + j] = bdt2 * eeh_cgeom_dot(m, &g[i], m->wheel[i].dof, y + (size_t)j * n);
    /* the cut */
    int narrower = 0, widest = 0;
    for (int i = 0; i < nw; i++) {
        double big = 0;
        for (int j = 0; j < nw; j++) big = fmax(big, fabs(F[i * nw + j]));
        int lo = i / per_car * per_car, hi = lo + per_car;
        while (hi < nw && fabs(F[i * nw + hi]) > 0x1p-60 * big) hi++;
        while (lo > 0 && fabs(F[i * nw + lo - 1]) > 0x1p-60 * big) lo--;
        band[2 * i] = lo;
        band[2 * i + 1] = hi;
        narrower |= hi - lo < nw;
        if (hi - lo > widest) widest = hi - lo;
        for (int j = 0; j < nw; j++) Fb[i * nw + j] = j >= lo && j < hi ? F[i * nw + j] : NAN; /* not to be read */
        ck_assert(F[i * nw + i] > 0);
    }
    ck_assert_msg(narrower, "every row of the 3-car flexibility is full: the band is not exercised");
    /* loads (1 + 0.3 sin) P0 at the law's compressions, wheel 5 lifted 1 um */
    for (int i = 0; i < nw; i++) {
        double Pi = (1.0 + 0.3 * sin(1.0 + i)) * m->P0;
        double d = i == 5 ? -1e-6 : m->law == EEH_CONTACT_LINEAR ? Pi / m->kh : m->G * pow(Pi, 2.0 / 3.0);
        double s = 0;
        for (int j = 0; j < nw; j++) s += F[i * nw + j] * (i == 5 ? 0.0 : 1.0) * Pi;
        ub[i] = -g[i].r - d - s; /* d_i = -ub_i - r_i - sum_j F_ij P_j: a start near, not at, the solution */
        P0[i] = m->P0;
    }
    memcpy(Pd, P0, sizeof Pd);
    memcpy(Pb, P0, sizeof Pb);
    ck_assert_int_eq(eeh_contact_solve(m, g, ub, F, NULL, Pd, kd, work), 0);
    ck_assert_int_eq(eeh_contact_solve(m, g, ub, Fb, band, Pb, kb, work), 0);
    double diff = 0;
    for (int i = 0; i < nw; i++) diff = fmax(diff, fabs(Pb[i] - Pd[i]));
    printf("3-car contact forces: banded vs dense Newton %.2e of P0 (P0 = %.0f N; wheel 5 %.3g N; widest row %d of %d)\n",
           diff / m->P0, m->P0, Pd[5], widest, nw);
    ck_assert_msg(diff <= 1e-9 * m->P0, "banded Newton off the dense one by %g of P0", diff / m->P0);
    ck_assert(Pd[5] == 0.0 && Pd[0] > 0.5 * m->P0); /* one out of contact, the rest loaded */
    free(work);
    free(A);
    free(dinv);
    free(c);
    free(y);
    free(reach);
    eeh_model_destroy(m);
}
END_TEST

int main(void)
{
    Suite *s = suite_create("contact_band");
    TCase *tc = tcase_create("newton");
    tcase_set_timeout(tc, 600);
    tcase_add_test(tc, band_solve_matches_dense);
    tcase_add_test(tc, train_forces_band_equal_dense);
    suite_add_tcase(s, tc);
    return eeht_run_suite(s);
}
