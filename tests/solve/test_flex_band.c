/* test_flex_band.c: the banded contact flexibility of a train from cached
 * columns (solve/flex.h, eeh_flex_band), as CVODE's contact Woodbury update
 * (solve/cvode.c) uses it: F = U^T A^-1 U over the wheels in contact, A =
 * M + g C + g^2 K, and the system S = I + g^2 diag(k) F.
 *
 * Reference: the same function over the same wheels as one car (per_car =
 * the wheel count: every pair formed, the dense path one car keeps), on a
 * 3-car train (12 wheels) with wheel 5 out of contact (the list skips it,
 * so the band runs over list positions, not wheel numbers).
 * 1. Inside the band the entries are bit for bit the dense ones (between
 *    cars flex_rail sums flex's nonzero terms in flex's order); tolerance 0.
 * 2. Outside the band every dense entry is below 1e-15 of the largest
 *    diagonal entry: the columns are cut at 2^-60 (8.7e-19) of their largest
 *    entry (solve/colcache.h), and an entry sums 16 such products with
 *    shape-function weights <= 1.
 * 3. S x = b solved banded without pivoting (eeh_small_band_solve) against
 *    the dense S with partial pivoting (eeh_small_solve): tolerance 1e-12 of
 *    the solution's largest entry (round-off of a 11 x 11 elimination; the
 *    dropped entries are 1e-15 relative at most).
 * The band must be narrower than the list, or it is not exercised. */
#include "linalg/dense.h"
#include "linalg/skyline.h"
#include "model/model.h"
#include "solve/colcache.h"
#include "solve/flex.h"
#include "testutil.h"

START_TEST(train_band_equals_dense)
{
    eeh_params p;
    eeh_params_default(&p);
    SET(&p, "eeh.mount", "none");
    SET(&p, "vehicle.cars", "3");
    eeh_model *m;
    eeh_error err = {0};
    ck_assert_msg(eeh_model_create(&p, &m, &err) == EEH_OK, "%s", err.msg);
    ck_assert_int_eq(m->n_wheels, 12);
    ck_assert_int_eq(eeh_flex_per_car(m), 4);
    const size_t n = m->n;
    const double gam = 2e-5; /* s: CVODE's BDF2 gamma = 2 h / 3 at the steps of a default run (h ~ 2e-5 s) */
    double *A = malloc(m->prof.nnz * sizeof *A), *dinv = malloc(n * sizeof *dinv);
    ck_assert(A && dinv);
    for (size_t i = 0; i < m->prof.nnz; i++) A[i] = m->M[i] + gam * m->C[i] + gam * gam * m->K[i];
    ck_assert_uint_eq(eeh_sky_factor_inv(&m->prof, A, dinv), 0);
    eeh_colcache cc;
    ck_assert_int_eq(eeh_colcache_init(&cc, &m->prof, 120), 0);
    eeh_colcache_reset(&cc, A, dinv);
    eeh_cgeom gw[12], g[11];
    eeh_model_contacts(m, 0.05, gw); /* the train part way along */
    int wheel[11], na = 0;
    size_t wd[11];
    eeh_wheel_cols wc[11];
    for (int i = 0; i < 12; i++) {
        if (i == 5) continue; /* out of contact */
        wheel[na] = i;
        g[na] = gw[i];
        wd[na] = m->wheel[i].dof;
        eeh_wheel_cols_get(&cc, &g[na], wd[na], &wc[na]);
        na++;
    }
    double Fb[121], Fd[121], Sb[121], Sd[121], xb[11], xd[11];
    int bb[22], bd[22], p1, q1, pd, qd;
    eeh_flex_band(m, na, wheel, eeh_flex_per_car(m), g, wd, wc, Fb, bb, &p1, &q1);
    eeh_flex_band(m, na, wheel, na, g, wd, wc, Fd, bd, &pd, &qd);
    ck_assert_int_eq(pd, na - 1);
    ck_assert_int_eq(qd, na - 1);
    double diag = 0, out = 0;
    int widest = 0;
    for (int a = 0; a < na; a++) {
        diag = fmax(diag, Fd[a * na + a]);
        ck_assert_int_eq(bd[2 * a], 0);
        ck_assert_int_eq(bd[2 * a + 1], na);
        if (bb[2 * a + 1] - bb[2 * a] > widest) widest = bb[2 * a + 1] - bb[2 * a];
        ck_assert(a - bb[2 * a] <= p1 && bb[2 * a + 1] - 1 - a <= q1);
    }
    for (int a = 0; a < na; a++)
        for (int c = 0; c < na; c++) {
            if (c >= bb[2 * a] && c < bb[2 * a + 1])
                ck_assert_msg(Fb[a * na + c] == Fd[a * na + c], "F[%d][%d] banded %.17g dense %.17g", a, c,
                              Fb[a * na + c], Fd[a * na + c]);
            else {
                out = fmax(out, fabs(Fd[a * na + c]));
                if (c - a >= -p1 && c - a <= q1) ck_assert(Fb[a * na + c] == 0.0); /* what the band solve reads */
            }
        }
    printf("3-car flexibility (11 wheels in contact): widest band row %d of %d (p %d, q %d); largest dropped entry "
           "%.2e of the largest diagonal one (%.3e 1/kg)\n",
           widest, na, p1, q1, out / diag, diag);
    ck_assert_msg(widest < na, "every row is full: the band is not exercised");
    ck_assert_msg(out <= 1e-15 * diag, "dropped flexibility %g of the diagonal", out / diag);
    /* S = I + g^2 diag(k) F, k of the Hertz tangent's order (1e9 N/m), banded vs dense */
    for (int a = 0; a < na; a++) {
        double D = gam * gam * 1e9 * (1.0 + 0.1 * a);
        for (int c = 0; c < na; c++) {
            Sd[a * na + c] = (a == c) + D * Fd[a * na + c];
            Sb[a * na + c] = c - a >= -p1 && c - a <= q1 ? (a == c) + D * Fb[a * na + c] : NAN; /* not read */
        }
        xb[a] = xd[a] = sin(1.0 + a);
    }
    ck_assert_int_eq(eeh_small_solve(na, Sd, xd), 0);
    ck_assert_int_eq(eeh_small_band_solve(na, p1, q1, Sb, xb), 0);
    double rel = eeht_rel_diff((size_t)na, xb, xd);
    printf("Woodbury system: banded vs dense solve %.2e of the largest entry\n", rel);
    ck_assert_msg(rel <= 1e-12, "banded Woodbury solve off the dense one by %g", rel);
    eeh_colcache_free(&cc);
    free(A);
    free(dinv);
    eeh_model_destroy(m);
}
END_TEST

int main(void)
{
    Suite *s = suite_create("flex_band");
    TCase *tc = tcase_create("core");
    tcase_add_test(tc, train_band_equals_dense);
    suite_add_tcase(s, tc);
    return eeht_run_suite(s);
}
