/* test_quasistatic.c: verification test 6 (issue 2) - a constant load moving
 * slowly (1 m/s; critical speed of this track ~900 m/s) over the rail on
 * pads (track.layers = 1, vehicle.kind = loads, one load) reproduces the
 * static influence line at the observation point.
 *
 * Reference: at every output time t, a static solve K q = u(x_load(t)) P of
 * the same model (its K factored by the skyline LDL^T, the load placed with
 * the same contact geometry), read at the observation point; by Maxwell's
 * reciprocity this is the static influence line w(x_obs - x_load).
 * Expected dynamic difference: inertia ~ (v / v_cr)^2 ~ 1e-6 and the pad
 * damping's lag (c / k) v = 0.8 mm of travel, ~0.1 % of the peak.
 * Tolerance: 0.2 % of the static peak deflection at every sample of the
 * window (measured: 0.044 %, largest where the influence line is steepest,
 * as the damping lag predicts). The peak is also compared with Zimmermann's w0 (2 %, as in
 * test_static_beam: the observation point is mid-bay). */
#include "testutil.h"

START_TEST(slow_load_follows_static_influence_line)
{
    eeh_params p;
    eeht_params_track(&p);
    SET(&p, "track.layers", "1");
    SET(&p, "vehicle.kind", "loads");
    SET(&p, "vehicle.n_loads", "1");
    SET(&p, "vehicle.speed", "1");
    SET(&p, "solver.dt", "1e-3");
    SET(&p, "observe.window_margin", "2");
    SET(&p, "observe.run_in", "1");
    eeh_error err = {0};
    eeh_trace tr = {0};
    eeh_summary s;
    ck_assert_msg(eeh_run(&p, &tr, &s, &err) == EEH_OK, "%s", err.msg);

    eeh_model *m = NULL; /* the same model, for the static reference */
    ck_assert_msg(eeh_model_create(&p, &m, &err) == EEH_OK, "%s", err.msg);
    double *Kf = malloc(m->prof.nnz * sizeof *Kf), *r = malloc(m->n * sizeof *r);
    memcpy(Kf, m->K, m->prof.nnz * sizeof *Kf);
    ck_assert_uint_eq(eeh_sky_factor(&m->prof, Kf), 0);

    int ct = eeh_trace_channel(&tr, "t"), cz = eeh_trace_channel(&tr, "z_rail"), cx = eeh_trace_channel(&tr, "x_front");
    ck_assert(ct >= 0 && cz >= 0 && cx >= 0);
    double peak = 0, dmax = 0, zpeak = 0, xworst = 0;
    size_t nwin = 0;
    double *zs = malloc(tr.n_samples * sizeof *zs);
    for (size_t i = 0; i < tr.n_samples; i++) {
        double t = eeh_trace_at(&tr, i, ct);
        eeh_cgeom g[4];
        eeh_model_contacts(m, t, g);
        memset(r, 0, m->n * sizeof *r);
        eeh_cgeom_axpy(&g[0], EEH_NONE, m->P0, r);
        eeh_sky_solve(&m->prof, Kf, r);
        zs[i] = eeh_model_obs(m, r);
        if (t < m->t_win0 || t > m->t_win1) continue;
        nwin++;
        if (zs[i] > peak) peak = zs[i];
    }
    for (size_t i = 0; i < tr.n_samples; i++) {
        double t = eeh_trace_at(&tr, i, ct);
        if (t < m->t_win0 || t > m->t_win1) continue;
        double z = eeh_trace_at(&tr, i, cz), d = fabs(z - zs[i]);
        if (z > zpeak) zpeak = z;
        if (d > dmax) {
            dmax = d;
            xworst = eeh_trace_at(&tr, i, cx);
        }
    }
    double beta = pow(p.pad_k / p.spacing / (4 * p.rail_EI), 0.25), w0 = m->P0 * beta / (2 * p.pad_k / p.spacing);
    printf("window %zu samples: static peak %.5e m, simulated peak %.5e m, Zimmermann %.5e m; max |diff| %.3g m = "
           "%.4f %% of peak (load at %+.3f m from the point)\n",
           nwin, peak, zpeak, w0, dmax, 100 * dmax / peak, xworst);
    ck_assert(nwin > 3000);
    ck_assert_msg(dmax <= 2e-3 * peak, "dynamic differs from static influence line by %g m (peak %g m)", dmax, peak);
    ck_assert_msg(fabs(peak / w0 - 1) < 0.02, "static peak %g m vs Zimmermann %g m", peak, w0);
    free(zs);
    free(Kf);
    free(r);
    eeh_model_destroy(m);
    eeh_trace_destroy(&tr);
}
END_TEST

int main(void)
{
    Suite *s = suite_create("quasistatic");
    TCase *tc = tcase_create("core");
    tcase_add_test(tc, slow_load_follows_static_influence_line);
    suite_add_tcase(s, tc);
    return eeht_run_suite(s);
}
