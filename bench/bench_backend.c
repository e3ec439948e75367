/* bench_backend.c: the per-evaluation overhead of the evaluation backend
 * (src/study/core/backend.h) against one one-way evaluation.
 *
 * The problem: the default (problems/fig10b_ei_peak.ini) with eeh.coupling
 * = one_way; designs of lever.EI spread over its range; every companion run
 * already in the stores (a warm-up design first), so an evaluation is one
 * lever run on the stored drive (~2-5 ms). Two measurements, same run:
 *   1. the backend's own cost: the study path (study_eval_one on a study
 *      engine: cache, seq, the job, the runner, fill_point; no journal) with
 *      an evaluator that does nothing (the options' eval replacement), on
 *      the serial backend and on a pool of 2, per evaluation, against the
 *      median one-way evaluation (eeh_evaluate) timed alongside;
 *   2. paired: each design evaluated directly (eeh_params_set_number +
 *      eeh_params_check + eeh_evaluate) and through the engine on a pool of
 *      2 (a batch of one runs on the submitting thread, what an NLopt start
 *      pays), one right after the other, the order alternating; the median
 *      of the per-design relative differences (load on a shared machine
 *      moves both alike; this one is noisy at the 1 % level).
 * Also: N designs as one study_eval_batch on the pool of 2 (a scan), wall
 * time per design against the direct rate (shows how much of the second
 * core this process got). Goal: overhead <= 1 %.
 * Usage (from the repository root): build/bench/bench_backend [repeats] [designs]. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "eeh/evaluate.h"
#include "eeh/study.h"
#include "study/core/internal.h"
#include "timing.h"

/* design i of repeat r: distinct over the whole run, so the engine's cache never answers */
static double design(const eeh_study *st, int r, int i, int n)
{
    const eeh_study_var *v = &st->var[0];
    double u = ((double)r * n + i + 0.5) / ((double)(64 * n));
    return v->lower + (v->upper - v->lower) * (0.05 + 0.9 * u);
}

static eeh_status null_eval(void *user, const eeh_params *p, eeh_summary *s, eeh_error *err)
{
    (void)user, (void)err;
    eeh_summary_clear(s);
    s->paf = p->lever_EI; /* a finite objective */
    return EEH_OK;
}

static study_engine *engine_new(eeh_study *st, int threads, int null)
{
    st->threads = threads;
    eeh_study_options o = {0};
    o.quiet = 1;
    if (null) o.eval = null_eval;
    study_engine *e;
    eeh_error err = {0};
    if (study_engine_create(&e, st, &o, "optimize", NULL, 1e6, &err)) {
        fprintf(stderr, "bench_backend: %s\n", err.msg);
        exit(1);
    }
    eeh_study_point pt;
    double warm = st->var[0].lower; /* the companion runs into the engine's store */
    study_eval_one(e, &warm, &pt);
    return e;
}

static double direct_one(const eeh_study *st, eeh_evaluator *ev, double x, double *paf)
{
    double t0 = bt_now();
    eeh_params p = st->base;
    eeh_summary s;
    eeh_error err = {0};
    if (eeh_params_set_number(&p, st->var[0].key, x, &err) || eeh_params_check(&p, &err) ||
        eeh_evaluate(ev, &p, NULL, &s, &err)) {
        fprintf(stderr, "bench_backend: %s\n", err.msg);
        exit(1);
    }
    *paf = s.paf;
    return bt_now() - t0;
}

static double engine_one(study_engine *e, double x, double *paf)
{
    eeh_study_point pt;
    double t0 = bt_now();
    study_eval_one(e, &x, &pt);
    double t = bt_now() - t0;
    if (!pt.ok) {
        fprintf(stderr, "bench_backend: %s\n", pt.reason);
        exit(1);
    }
    *paf = pt.summary.paf;
    return t;
}

int main(int argc, char **argv)
{
    int R = argc > 1 ? atoi(argv[1]) : 7, N = argc > 2 ? atoi(argv[2]) : 40;
    if (R < 1 || R > 64 || N < 2 || N > 1000) {
        fprintf(stderr, "usage: bench_backend [repeats 1..64] [designs 2..1000]\n");
        return 2;
    }
    eeh_study st;
    eeh_error err = {0};
    if (eeh_study_load(&st, "problems/fig10b_ei_peak.ini", &err) ||
        eeh_params_set(&st.base, "eeh.coupling", "one_way", &err)) {
        fprintf(stderr, "bench_backend: %s (run from the repository root)\n", err.msg);
        return 1;
    }
    eeh_evaluator *ev;
    if (eeh_evaluator_create(&ev, &err)) return 1;
    double paf;
    direct_one(&st, ev, st.var[0].lower, &paf); /* warm: the companion runs */
    int M = 2000;                               /* null evaluations per repeat */
    double *td = malloc((size_t)(R * N) * sizeof *td), *rel = malloc((size_t)(R * N) * sizeof *rel);
    double n1[64], n2[64], tb[64], tdr[64];
    int k = 0;
    for (int r = 0; r < R; r++) {
        /* 1. the backend's own cost */
        for (int t = 1; t <= 2; t++) {
            study_engine *e = engine_new(&st, t, 1);
            double t0 = bt_now(), x;
            for (int i = 0; i < M; i++) {
                x = design(&st, r, i % N, N) + 1e-3 * i; /* distinct: no cache hit */
                eeh_study_point pt;
                study_eval_one(e, &x, &pt);
            }
            (t == 1 ? n1 : n2)[r] = (bt_now() - t0) / M;
            study_engine_destroy(e);
        }
        /* 2. paired */
        study_engine *e = engine_new(&st, 2, 0);
        double sd = 0;
        for (int i = 0; i < N; i++, k++) {
            double x = design(&st, r, i, N), pd, pe, a, b;
            if (i % 2) b = engine_one(e, x, &pe), a = direct_one(&st, ev, x, &pd);
            else a = direct_one(&st, ev, x, &pd), b = engine_one(e, x, &pe);
            if (pd != pe) {
                fprintf(stderr, "bench_backend: design %.17g: PAF %.17g direct, %.17g through the backend\n", x, pd, pe);
                return 1;
            }
            td[k] = a, rel[k] = (b - a) / a;
            sd += a;
        }
        tdr[r] = sd / N;
        study_engine_destroy(e);
        /* the batch */
        e = engine_new(&st, 2, 0);
        double *xs = malloc((size_t)N * sizeof *xs);
        eeh_study_point *pts = malloc((size_t)N * sizeof *pts);
        for (int i = 0; i < N; i++) xs[i] = design(&st, r + R, i, N);
        double t0 = bt_now();
        study_eval_batch(e, xs, (size_t)N, pts);
        tb[r] = (bt_now() - t0) / N;
        free(xs), free(pts);
        study_engine_destroy(e);
    }
    eeh_evaluator_destroy(ev);
    double one = bt_median(td, R * N), c1 = bt_median(n1, R), c2 = bt_median(n2, R);
    printf("bench_backend: one-way default design, %d designs x %d repeats (medians)\n", N, R);
    printf("  one-way evaluation (eeh_evaluate)          %8.3f ms\n", 1e3 * one);
    printf("  backend cost per evaluation, serial        %8.2f us = %.3f %% of it\n", 1e6 * c1, 100 * c1 / one);
    printf("  backend cost per evaluation, pool of 2     %8.2f us = %.3f %% of it   (goal <= 1 %%)\n", 1e6 * c2,
           100 * c2 / one);
    printf("  paired, engine on pool of 2 vs direct      %+8.2f %% (median of %d pairs; same PAF bit for bit)\n",
           100 * bt_median(rel, R * N), R * N);
    printf("  one batch of %d on the pool of 2           %8.3f ms per design = %.2fx the direct rate\n", N,
           1e3 * bt_median(tb, R), bt_median(tdr, R) / bt_median(tb, R));
    free(td), free(rel);
    return 0;
}
