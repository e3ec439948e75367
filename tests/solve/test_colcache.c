/* test_colcache.c: the column cache's local solve (solve/colcache.h) and the
 * paired row products (solve/rowpair.h).
 *
 * Reference for the columns: the full solve eeh_sky_unit_solve (both
 * sweeps over every row the profile reaches; itself checked against dense
 * elimination in test_skyline.c). On the default Newmark matrix, track only
 * and with the lever, every column of A0^-1 that the cache solves locally
 * must match it to 1e-14 of the column's largest entry: the local sweeps
 * sum in another order than the full solve's register recurrence (round-
 * off, a few 1e-17 measured) and flush entries below 2^-64 (5e-20) of the
 * column's scale; every row outside the reported support must be below
 * 2^-60 of the largest (the support's cut). Locality:
 * on the track-only default (994 DOFs, 109 bays) a column at mid-rail
 * writes fewer than half the rows (measured ~240, the ~2.3 bays each way
 * its decay to 1e-4 takes and their supports). Reference for the products:
 * eeh_csr_lin2 on C and K separately; the sums run in another order, so the
 * bound is 1e-13 of the largest term |C| |x| + |K| |z| (measured ~1e-16).
 *
 * Storage kept across factors (eeh_colcache_rebind, what a sliding window's
 * move does): after a cache has served one matrix, rebinding it to another
 * profile (bigger within its room, bigger beyond it, smaller) must give
 * every column bit for bit as a fresh cache on that matrix does: the same
 * arithmetic on storage that must be zero where the column does not write,
 * so a stale value left by the previous matrix shows as a difference.
 * Eviction: the least recently used slot, checked against an O(cap) scan
 * of last-use times (the cache's rule before its O(1) list) on a pattern
 * of hits and misses. */
#include "solve/colcache.h"
#include "solve/rowpair.h"
#include "linalg/skyline.h"
#include "testutil.h"

static eeh_model *model_margin(const char *mount, const char *end_margin)
{
    eeh_params p;
    eeh_params_default(&p);
    SET(&p, "eeh.mount", mount);
    SET(&p, "track.end_margin", end_margin);
    eeh_model *m;
    eeh_error err = {0};
    ck_assert_msg(eeh_model_create(&p, &m, &err) == EEH_OK, "%s", err.msg);
    return m;
}

static eeh_model *model(const char *mount) { return model_margin(mount, "6"); }

/* A0 = M + gamma dt C + beta dt^2 K factored (reciprocal pivots) */
static double *factor(const eeh_model *m, double **dinv)
{
    const eeh_params *p = &m->p;
    double *A = malloc(m->prof.nnz * sizeof *A);
    *dinv = malloc(m->n * sizeof **dinv);
    ck_assert(A && *dinv);
    for (size_t i = 0; i < m->prof.nnz; i++)
        A[i] = m->M[i] + p->newmark_gamma * p->dt * m->C[i] + p->newmark_beta * p->dt * p->dt * m->K[i];
    ck_assert_uint_eq(eeh_sky_factor_inv(&m->prof, A, *dinv), 0);
    return A;
}

static void check_columns(const char *mount)
{
    eeh_model *m = model(mount);
    size_t n = m->n;
    double *dinv, *A = factor(m, &dinv), *ref = malloc(n * sizeof *ref);
    size_t *reach = malloc(n * sizeof *reach);
    ck_assert(ref && reach);
    eeh_sky_reach(&m->prof, reach);
    eeh_colcache cc;
    ck_assert_int_eq(eeh_colcache_init(&cc, &m->prof, 7), 0); /* small: slots are reused many times */
    eeh_colcache_reset(&cc, A, dinv);
    double worst = 0;
    size_t mid = m->node_dof[m->n_nodes / 2], mid_rows = 0;
    for (size_t d = 0; d < n; d++) {
        eeh_sky_unit_solve(&m->prof, A, dinv, d, reach[d], ref);
        const eeh_column *c = eeh_colcache_get(&cc, d);
        double big = 0, diff = 0, out = 0;
        for (size_t i = 0; i < n; i++) {
            big = fmax(big, fabs(ref[i]));
            diff = fmax(diff, fabs(c->v[i] - ref[i]));
            if (i < c->lo || i >= c->hi) out = fmax(out, fabs(c->v[i]));
        }
        ck_assert_msg(diff <= 1e-14 * big, "%s: column %zu off the full solve by %g of its largest", mount, d,
                      diff / big);
        ck_assert_msg(out <= 0x1p-60 * big, "%s: column %zu: %g of its largest outside [%zu, %zu)", mount, d,
                      out / big, c->lo, c->hi);
        worst = fmax(worst, diff / big);
        if (d == mid) mid_rows = cc.whi[cc.slot[d]] - cc.wlo[cc.slot[d]];
    }
    printf("%s: %zu columns, worst difference from the full solve %.2e of the column's largest; "
           "mid-rail column writes %zu of %zu rows\n", mount, n, worst, mid_rows, n);
    if (!strcmp(mount, "none")) ck_assert_msg(mid_rows < n / 2, "mid-rail column not local: %zu of %zu rows", mid_rows, n);
    eeh_colcache_free(&cc);
    free(reach);
    free(ref);
    free(A);
    free(dinv);
    eeh_model_destroy(m);
}

START_TEST(local_columns_match_full_solve)
{
    check_columns("none");
    check_columns("lever");
}
END_TEST

START_TEST(paired_rows_match_separate)
{
    eeh_model *m = model("lever");
    size_t n = m->n;
    eeh_csr Cr, Kr;
    eeh_rowpair CK;
    ck_assert_int_eq(eeh_csr_from_sky(&Cr, &m->prof, m->C), 0);
    ck_assert_int_eq(eeh_csr_from_sky(&Kr, &m->prof, m->K), 0);
    ck_assert_int_eq(eeh_rowpair_from_sky(&CK, &m->prof, m->C, m->K), 0);
    ck_assert_uint_ge(CK.nnz, Kr.nnz); /* the union of both patterns */
    double *x = malloc(n * sizeof *x), *z = malloc(n * sizeof *z), *y0 = malloc(n * sizeof *y0);
    double *y1 = malloc(n * sizeof *y1), *y2 = malloc(n * sizeof *y2), *ax = malloc(n * sizeof *ax);
    double *az = malloc(n * sizeof *az), *sc = malloc(n * sizeof *sc);
    ck_assert(x && z && y0 && y1 && y2 && ax && az && sc);
    for (size_t i = 0; i < n; i++) {
        x[i] = cos(0.11 * (double)i);
        z[i] = 1e-3 * sin(0.07 * (double)i + 0.3);
        y0[i] = 0.5 * sin(0.05 * (double)i);
        ax[i] = fabs(x[i]);
        az[i] = fabs(z[i]);
    }
    eeh_csr_lin2(&Cr, -1.0, x, &Kr, -1.0, z, y0, y1);
    eeh_rowpair_lin2(&CK, -1.0, x, -1.0, z, y0, y2);
    /* the scale of each row: |C| |x| + |K| |z| (+ |y0|) */
    for (size_t i = 0; i < n; i++) {
        double a = 0, b = 0;
        for (size_t k = Cr.ptr[i]; k < Cr.ptr[i + 1]; k++) a += fabs(Cr.val[k]) * ax[Cr.idx[k]];
        for (size_t k = Kr.ptr[i]; k < Kr.ptr[i + 1]; k++) b += fabs(Kr.val[k]) * az[Kr.idx[k]];
        sc[i] = a + b + fabs(y0[i]);
    }
    double worst = 0, wnull = 0;
    for (size_t i = 0; i < n; i++) {
        worst = fmax(worst, fabs(y1[i] - y2[i]) / sc[i]);
        wnull = fmax(wnull, fabs(y2[i] - y0[i]) / sc[i]);
    }
    printf("paired rows: max |paired - separate| = %.2e of the row's scale\n", worst);
    ck_assert_msg(worst <= 1e-13, "paired row products off by %g of the row scale", worst);
    ck_assert(wnull > 1e-3); /* the products are not trivially y0 */
    eeh_rowpair_lin2(&CK, 0.0, x, 0.0, z, NULL, y2);
    for (size_t i = 0; i < n; i++) ck_assert(y2[i] == 0.0);
    free(x), free(z), free(y0), free(y1), free(y2), free(ax), free(az), free(sc);
    eeh_rowpair_free(&CK);
    eeh_csr_free(&Cr);
    eeh_csr_free(&Kr);
    eeh_model_destroy(m);
}
END_TEST

/* every column of m's A0 from cc (rebound to m) equals a fresh cache's, bit for bit */
static void check_rebound(eeh_colcache *cc, const eeh_model *m)
{
    double *dinv, *A = factor(m, &dinv);
    eeh_colcache fresh;
    ck_assert_int_eq(eeh_colcache_init(&fresh, &m->prof, 7), 0);
    eeh_colcache_reset(&fresh, A, dinv);
    ck_assert_int_eq(eeh_colcache_rebind(cc, &m->prof), 0);
    eeh_colcache_reset(cc, A, dinv);
    for (size_t d = 0; d < m->n; d++) {
        /* from the far end first, so that slots are reused across the whole
         * range the previous matrix's columns wrote */
        size_t e = d % 2 ? m->n - 1 - d / 2 : d / 2;
        const eeh_column *a = eeh_colcache_get(cc, e), *b = eeh_colcache_get(&fresh, e);
        ck_assert_uint_eq(a->lo, b->lo);
        ck_assert_uint_eq(a->hi, b->hi);
        ck_assert_msg(!memcmp(a->v, b->v, m->n * sizeof *a->v), "column %zu of %zu differs after a rebind", e, m->n);
    }
    eeh_colcache_free(&fresh);
    free(A);
    free(dinv);
}

START_TEST(rebound_cache_equals_fresh)
{
    /* n: track 994 (6 m margins); the lever's a few more (within the room
     * of n/8 a rebind keeps); 30 m margins ~80 more (beyond it); back down */
    eeh_model *ms[4] = {model("none"), model("lever"), model_margin("lever", "30"), model("none")};
    printf("rebind: n = %zu, %zu, %zu, %zu\n", ms[0]->n, ms[1]->n, ms[2]->n, ms[3]->n);
    ck_assert(ms[1]->n > ms[0]->n && ms[1]->n <= ms[0]->n + ms[0]->n / 8 && ms[2]->n > ms[1]->n + ms[1]->n / 8);
    double *dinv, *A = factor(ms[0], &dinv);
    eeh_colcache cc;
    ck_assert_int_eq(eeh_colcache_init(&cc, &ms[0]->prof, 7), 0);
    eeh_colcache_reset(&cc, A, dinv);
    for (size_t d = 0; d < ms[0]->n; d += 3) eeh_colcache_get(&cc, d);
    for (int k = 1; k < 4; k++) check_rebound(&cc, ms[k]);
    eeh_colcache_free(&cc);
    free(A);
    free(dinv);
    for (int k = 0; k < 4; k++) eeh_model_destroy(ms[k]);
}
END_TEST

START_TEST(evicts_least_recently_used)
{
    eeh_model *m = model("none");
    double *dinv, *A = factor(m, &dinv);
    enum { CAP = 5, N = 400 };
    eeh_colcache cc;
    ck_assert_int_eq(eeh_colcache_init(&cc, &m->prof, CAP), 0);
    eeh_colcache_reset(&cc, A, dinv);
    /* reference: slots with last-use times, the oldest (lowest index among equals) evicted */
    size_t tag[CAP];
    unsigned long used[CAP] = {0}, clock = 0, misses = 0;
    for (int k = 0; k < CAP; k++) tag[k] = (size_t)-1;
    unsigned long x = 12345;
    for (int it = 0; it < N; it++) {
        x = x * 6364136223846793005UL + 1442695040888963407UL; /* fixed LCG: a pattern of hits and misses */
        size_t d = (size_t)(x >> 33) % 9;
        int k = -1;
        for (int i = 0; i < CAP; i++)
            if (tag[i] == d) k = i;
        if (k < 0) {
            k = 0;
            for (int i = 1; i < CAP; i++)
                if (used[i] < used[k]) k = i;
            tag[k] = d;
            misses++;
        }
        used[k] = ++clock;
        const eeh_column *c = eeh_colcache_get(&cc, d);
        ck_assert_uint_eq(cc.solves, misses);
        ck_assert(c == &cc.cols[k]); /* the same slot as the scan's */
        ck_assert_int_eq(c->v[d] != 0.0, 1);
    }
    printf("LRU: %lu misses of %d lookups\n", misses, N);
    ck_assert(misses > CAP && misses < N); /* both hits and evictions happened */
    eeh_colcache_free(&cc);
    free(A);
    free(dinv);
    eeh_model_destroy(m);
}
END_TEST

int main(void)
{
    Suite *s = suite_create("colcache");
    TCase *tc = tcase_create("kernels");
    tcase_set_timeout(tc, 600);
    tcase_add_test(tc, local_columns_match_full_solve);
    tcase_add_test(tc, paired_rows_match_separate);
    tcase_add_test(tc, rebound_cache_equals_fresh);
    tcase_add_test(tc, evicts_least_recently_used);
    suite_add_tcase(s, tc);
    return eeht_run_suite(s);
}
