/* bench_oneway.c: one one-way design evaluation (warm evaluator: the drive
 * cached, each sample a different lever EI) by the fast path
 * (eeh.oneway_method = fast, sim/oneway_fast.c) against time stepping
 * (eeh.oneway_method = time), interleaved rounds (bt_compare), medians and
 * the median per-round ratio; and what an exact modal solve would pay
 * before its first step: LAPACK dgeev (eigenvalues and right vectors) of
 * the default lever's first-order matrix [0 I; -M^-1 K, -M^-1 C] (2N x 2N,
 * N the lever DOFs without the prescribed rail and slab ones), the reason
 * the fast path steps the band instead (docs/eeh-coupling.md).
 *
 *   bench_oneway [ROUNDS]        the comparison (default 15 rounds)
 *   bench_oneway fast|time N     N evaluations by one method only, for
 *                                valgrind --tool=callgrind instruction counts */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "eeh/evaluate.h"
#include "eeh/sim.h"
#include "model/lapack.h"
#include "model/lever.h"
#include "model/model.h"
#include "timing.h"

typedef struct job {
    eeh_evaluator *ev;
    eeh_params p;
    int method, i;
    double paf;
} job;

static int one(void *ctx)
{
    job *j = ctx;
    eeh_params q = j->p;
    q.oneway_method = j->method;
    q.lever_EI = j->p.lever_EI * (1.0 + 0.001 * (++j->i % 50));
    eeh_summary s;
    eeh_error err = {0};
    if (eeh_evaluate(j->ev, &q, NULL, &s, &err) != EEH_OK) {
        fprintf(stderr, "bench_oneway: %s\n", err.msg);
        return -1;
    }
    j->paf = s.paf;
    return 0;
}

/* the lever's first-order matrix, dense (N = n - 2: DOFs 0, 1 prescribed) */
static int first_order(const eeh_params *p, double **S, int *n2)
{
    eeh_model *m;
    eeh_error err = {0};
    if (eeh_lever_model_create(p, &m, &err) != EEH_OK) return -1;
    int N = (int)m->n - 2, N2 = 2 * N;
    double *Md = calloc((size_t)N * N, sizeof *Md), *R = calloc((size_t)N * N2, sizeof *R);
    double *A = calloc((size_t)N2 * N2, sizeof *A);
    int *piv = malloc((size_t)N * sizeof *piv), info = 0;
    for (int i = 0; i < N; i++)
        for (int j = 0; j < N; j++) {
            double *e = eeh_sky_at(&m->prof, m->M, (size_t)i + 2, (size_t)j + 2);
            double *k = eeh_sky_at(&m->prof, m->K, (size_t)i + 2, (size_t)j + 2);
            double *c = eeh_sky_at(&m->prof, m->C, (size_t)i + 2, (size_t)j + 2);
            Md[i + (size_t)j * N] = e ? *e : 0.0;
            R[i + (size_t)j * N] = k ? *k : 0.0;
            R[i + (size_t)(j + N) * N] = c ? *c : 0.0;
        }
    dgesv_(&N, &N2, Md, &N, piv, R, &N, &info);
    for (int i = 0; i < N; i++) {
        A[i + (size_t)(i + N) * N2] = 1.0;
        for (int j = 0; j < N2; j++) A[i + N + (size_t)j * N2] = -R[i + (size_t)j * N];
    }
    free(Md);
    free(R);
    free(piv);
    eeh_model_destroy(m);
    *S = A;
    *n2 = N2;
    return info == 0 ? 0 : -1;
}

typedef struct geev_job {
    const double *S;
    int n;
    double *A, *wr, *wi, *vr, *work;
    int lwork;
} geev_job;

static int geev(void *ctx)
{
    geev_job *g = ctx;
    memcpy(g->A, g->S, (size_t)g->n * g->n * sizeof *g->A);
    int info = 0, one1 = 1;
    dgeev_("N", "V", &g->n, g->A, &g->n, g->wr, g->wi, NULL, &one1, g->vr, &g->n, g->work, &g->lwork, &info, 1, 1);
    return info == 0 ? 0 : -1;
}

int main(int argc, char **argv)
{
    eeh_error err = {0};
    job jt = {0}, jf = {0};
    if (eeh_evaluator_create(&jt.ev, &err) != EEH_OK) return 1;
    eeh_params_default(&jt.p);
    jt.p.coupling = EEH_COUPLING_ONE_WAY;
    jt.method = EEH_OW_TIME;
    if (one(&jt)) return 1; /* warm: the drive */
    jf = jt;
    jf.method = EEH_OW_FAST;
    if (argc > 2) { /* one method only (callgrind) */
        job *j = strcmp(argv[1], "fast") == 0 ? &jf : &jt;
        int n = atoi(argv[2]);
        for (int i = 0; i < n; i++)
            if (one(j)) return 1;
        printf("%s: %d evaluations, last PAF %.17g\n", argv[1], n, j->paf);
        eeh_evaluator_destroy(jt.ev);
        return 0;
    }
    int rounds = argc > 1 ? atoi(argv[1]) : 15;
    if (rounds < 3) rounds = 3;
    bt_cmp c;
    if (bt_compare(one, &jt, one, &jf, rounds, &c)) return 1;

    double *S;
    int n2;
    if (first_order(&jt.p, &S, &n2)) return 1;
    geev_job g = {S, n2, malloc((size_t)n2 * n2 * sizeof(double)), malloc((size_t)n2 * sizeof(double)),
                  malloc((size_t)n2 * sizeof(double)), malloc((size_t)n2 * n2 * sizeof(double)), NULL, 0};
    g.lwork = 8 * n2;
    g.work = malloc((size_t)g.lwork * sizeof(double));
    bt_stats gs;
    if (bt_time(geev, &g, rounds, &gs)) return 1;

    bt_banner("bench_oneway");
    printf("default problem, one-way design evaluation (warm; medians of %d interleaved rounds)\n", rounds);
    printf("time stepping (eeh.oneway_method = time)  %9.3f ms  (cpu %.3f ms)\n", 1e3 * c.base.wall, 1e3 * c.base.cpu);
    printf("fast path     (eeh.oneway_method = fast)  %9.3f ms  (cpu %.3f ms)\n", 1e3 * c.cand.wall, 1e3 * c.cand.cpu);
    printf("fast / time: wall %.3f, cpu %.3f  (issue 24 goal: <= 0.05 ms a design)\n", c.ratio_wall, c.ratio_cpu);
    printf("modal set-up alone: dgeev of the %d x %d first-order lever matrix %9.3f ms (cpu %.3f ms)\n", n2, n2,
           1e3 * gs.wall, 1e3 * gs.cpu);
    free(S);
    free(g.A);
    free(g.wr);
    free(g.wi);
    free(g.vr);
    free(g.work);
    eeh_evaluator_destroy(jt.ev);
    return 0;
}
