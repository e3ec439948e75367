/* test_vehicle_modes.c: verification test 3 (issue 2) - natural frequencies
 * of the 10-DOF half car.
 *
 * Reference: the eigenvalues (LAPACK dsygv) of the vehicle block of the
 * model's own M and K (the 10 DOFs after the track: 4 wheels, 2 x bogie
 * bounce/pitch, body bounce/pitch) with each wheel on its contact spring k_h
 * to RIGID ground: K_v + k_h sum_i e_wi e_wi^T.
 * Measured: free decay simulated by the real code path (eeh_model_create ->
 * eeh_model_static -> eeh_newmark_run with the contact solve) on a track made
 * nearly rigid: one support layer, track.pad_k = 1e11 N/m, rail.EI = 1e10
 * N m^2, wheels standing over supports (observe.offset = 0; the axle and
 * bogie spacings are multiples of 0.6 m). All damping zero (c_primary,
 * c_secondary, pad_c). Start: static equilibrium plus a small displacement
 * along one mode phi (no loss of contact); the modal coordinate
 * y(t) = phi^T M_v (q_v(t) - q_v,static) is timed by its zero crossings over
 * 12 periods, with dt = T/200 (Newmark period error (w dt)^2/12 = 8e-5).
 * Tolerance: 1 % (issue 2). Expected error: the residual track flexibility
 * (~2.3e11 N/m effective in series with k_h ~1.3e9 N/m) lowers the wheelset
 * frequencies by ~0.3 %, the suspension modes by < 0.01 %. Measured: body
 * bounce/pitch 0.929/1.020 Hz, bogie bounce 5.065/5.072 Hz, bogie pitch
 * 5.440 Hz (x2), wheelsets 201.1 Hz (x4); errors -0.008 % (the Newmark
 * period error) for the six suspension modes, -0.24 to -0.26 % for the
 * wheelset modes (the residual track flexibility). */
#include "solve/integrator.h"
#include "testutil.h"

#define NV 10

static void rigid_track_params(eeh_params *p)
{
    eeht_params_track(p);
    SET(p, "vehicle.speed", "0");
    SET(p, "vehicle.c_primary", "0");
    SET(p, "vehicle.c_secondary", "0");
    SET(p, "track.layers", "1");
    SET(p, "track.pad_k", "1e11");
    SET(p, "track.pad_c", "0");
    SET(p, "rail.EI", "1e10");
    SET(p, "observe.offset", "0");
    SET(p, "track.elements_per_bay", "2");
    SET(p, "track.end_margin", "4");
    SET(p, "solver.duration", "1");
}

/* Vehicle block of the model's M and K (+ k_h on the wheels), column-major. */
static void vehicle_block(const eeh_model *m, double *Mv, double *Kv)
{
    size_t v0 = m->wheel[0].dof;
    ck_assert_uint_eq(v0 + NV, m->n); /* the vehicle is numbered last */
    for (int i = 0; i < NV; i++)
        for (int j = 0; j < NV; j++) {
            double *a = eeh_sky_at(&m->prof, m->M, v0 + (size_t)i, v0 + (size_t)j);
            double *b = eeh_sky_at(&m->prof, m->K, v0 + (size_t)i, v0 + (size_t)j);
            Mv[i + j * NV] = a ? *a : 0.0;
            Kv[i + j * NV] = b ? *b : 0.0;
        }
    /* the vehicle couples to the track only through the contacts */
    for (size_t j = v0; j < m->n; j++)
        for (size_t i = m->prof.first[j]; i < v0; i++) ck_assert(*eeh_sky_at(&m->prof, m->K, i, j) == 0.0);
    for (int w = 0; w < 4; w++) {
        ck_assert_uint_eq(m->wheel[w].dof, v0 + (size_t)w);
        Kv[w + w * NV] += m->kh;
    }
}

typedef struct {
    size_t v0;
    const double *qs;  /* static state */
    const double *Mphi;/* M_v phi */
    double t_prev, y_prev;
    double t_first, t_last;
    int crossings;
    double Pmin;
} modal_obs;

static int sample(void *ctx, double t, const double *q, const double *v, const double *a, const double *P,
                  const eeh_cgeom *g)
{
    (void)v, (void)a, (void)g;
    modal_obs *o = ctx;
    double y = 0;
    for (int i = 0; i < NV; i++) y += o->Mphi[i] * (q[o->v0 + (size_t)i] - o->qs[o->v0 + (size_t)i]);
    if (t > 0 && ((o->y_prev < 0 && y >= 0) || (o->y_prev > 0 && y <= 0))) {
        double tc = o->t_prev + (t - o->t_prev) * o->y_prev / (o->y_prev - y);
        if (o->crossings == 0) o->t_first = tc;
        o->t_last = tc;
        o->crossings++;
    }
    for (int w = 0; w < 4; w++)
        if (P[w] < o->Pmin) o->Pmin = P[w];
    o->t_prev = t;
    o->y_prev = y;
    return 0;
}

START_TEST(free_decay_matches_eigenvalues)
{
    eeh_params p;
    rigid_track_params(&p);
    eeh_error err = {0};
    eeh_model *m = NULL;
    ck_assert_msg(eeh_model_create(&p, &m, &err) == EEH_OK, "%s", err.msg);
    double Mv[NV * NV], Kv[NV * NV], Mcopy[NV * NV], lam[NV];
    vehicle_block(m, Mv, Kv);
    memcpy(Mcopy, Mv, sizeof Mv);
    ck_assert_int_eq(eeht_eig(NV, Kv, Mcopy, lam), 0); /* Kv := modes */
    double kh = m->kh, P0 = m->P0;
    eeh_model_destroy(m);

    double worst = 0;
    for (int j = 0; j < NV; j++) {
        const double *phi = Kv + j * NV;
        double f = sqrt(lam[j]) / (2 * EEHT_PI), T = 1 / f;
        double Mphi[NV];
        for (int i = 0; i < NV; i++) {
            Mphi[i] = 0;
            for (int k = 0; k < NV; k++) Mphi[i] += Mv[i + k * NV] * phi[k];
        }
        /* amplitude: 1 mm on the largest DOF, and at most 5 % of the static
         * load on any contact spring */
        double amax = 0, wmax = 0;
        for (int i = 0; i < NV; i++) amax = fmax(amax, fabs(phi[i]));
        for (int w = 0; w < 4; w++) wmax = fmax(wmax, fabs(phi[w]));
        double eps = fmin(1e-3 / amax, 0.05 * P0 / (kh * wmax));

        eeh_params pj = p;
        double dt = fmin(T / 200, 1e-2);
        ck_assert_int_eq(eeh_params_set_number(&pj, "solver.dt", dt, &err), EEH_OK);
        ck_assert_int_eq(eeh_params_set_number(&pj, "solver.duration", 12.25 * T, &err), EEH_OK);
        ck_assert_msg(eeh_model_create(&pj, &m, &err) == EEH_OK, "%s", err.msg);
        double *qs = malloc(m->n * sizeof *qs), *q0 = malloc(m->n * sizeof *q0), Ps[4];
        ck_assert_msg(eeh_model_static(m, qs, Ps, &err) == EEH_OK, "%s", err.msg);
        memcpy(q0, qs, m->n * sizeof *q0);
        size_t v0 = m->wheel[0].dof;
        for (int i = 0; i < NV; i++) q0[v0 + (size_t)i] += eps * phi[i];
        modal_obs o = {.v0 = v0, .qs = qs, .Mphi = Mphi, .Pmin = INFINITY};
        eeh_observer obs = {&o, sample};
        size_t steps;
        ck_assert_msg(eeh_newmark_run(m, q0, NULL, Ps, &obs, &steps, &err) == EEH_OK, "%s", err.msg);
        ck_assert_msg(o.crossings >= 20, "mode %d: only %d zero crossings", j + 1, o.crossings);
        double fsim = 0.5 * (o.crossings - 1) / (o.t_last - o.t_first);
        double e = fsim / f - 1;
        worst = fmax(worst, fabs(e));
        printf("mode %2d: eigen %9.4f Hz, free decay %9.4f Hz, error %+.4f %% (%zu steps, min P %.0f N)\n", j + 1,
               f, fsim, 100 * e, steps, o.Pmin);
        ck_assert_msg(o.Pmin > 0, "mode %d: contact lost", j + 1);
        ck_assert_msg(fabs(e) < 0.01, "mode %d: %g Hz vs %g Hz", j + 1, fsim, f);
        free(qs);
        free(q0);
        eeh_model_destroy(m);
    }
    printf("worst relative error %.3g\n", worst);
}
END_TEST

int main(void)
{
    Suite *s = suite_create("vehicle_modes");
    TCase *tc = tcase_create("core");
    tcase_add_test(tc, free_decay_matches_eigenvalues);
    suite_add_tcase(s, tc);
    return eeht_run_suite(s);
}
