/* test_energy.c: verification test 9 (issue 2) - Newmark average
 * acceleration (beta = 1/4, gamma = 1/2) conserves the energy of an undamped,
 * unforced linear system.
 *
 * Reference: the trapezoidal rule conserves E = 1/2 v^T M v + 1/2 q^T K q
 * exactly for M q'' + K q = 0 (e.g. Hughes, The Finite Element Method,
 * Sec. 9.3), so the only drift is round-off. Tolerance: 1e-6 relative over
 * 10000 steps (issue 2); measured ~1e-13.
 * eeh_newmark_run starts with a = 0 (it assumes the static equilibrium); from
 * a displaced start that acceleration is inconsistent, so the first step
 * changes E once. Energy is therefore compared with E after step 1; the size
 * of that first-step change is printed (per mode E1 = E0 / (1 + (w dt)^2 / 4);
 * 9-12 % here, from the rail's ~1 kHz content - a start-up artefact, not a
 * drift; real runs start from the static equilibrium where a = 0 is exact). */
#include "solve/integrator.h"
#include "testutil.h"

typedef struct {
    const eeh_model *m;
    const double *qs; /* static equilibrium */
    const double *Ks; /* static tangent on the model's profile (K + contact springs), NULL = K */
    double *dq, *tmp;
    double E0, E1, dmax;
    double Pmin;
    size_t k;
} energy_obs;

static double energy(energy_obs *o, const double *q, const double *v)
{
    const eeh_model *m = o->m;
    for (size_t i = 0; i < m->n; i++) o->dq[i] = q[i] - o->qs[i];
    double e = 0;
    eeh_sky_mul(&m->prof, m->M, v, o->tmp);
    for (size_t i = 0; i < m->n; i++) e += 0.5 * v[i] * o->tmp[i];
    eeh_sky_mul(&m->prof, m->K, o->dq, o->tmp);
    for (size_t i = 0; i < m->n; i++) e += 0.5 * o->dq[i] * o->tmp[i];
    /* contact springs (linear law, wheels standing still: fixed geometry) */
    eeh_cgeom g[4];
    eeh_model_contacts(m, 0.0, g);
    for (int w = 0; w < m->n_wheels; w++)
        if (m->wheel[w].dof != EEH_NONE) {
            double d = eeh_cgeom_dot(m, &g[w], m->wheel[w].dof, o->dq);
            e += 0.5 * m->kh * d * d;
        }
    return e;
}

static int sample(void *ctx, double t, const double *q, const double *v, const double *a, const double *P,
                  const eeh_cgeom *g)
{
    (void)t, (void)a, (void)g;
    energy_obs *o = ctx;
    double e = energy(o, q, v);
    if (o->k == 0) o->E0 = e;
    if (o->k == 1) o->E1 = e;
    if (o->k >= 1 && fabs(e - o->E1) > o->dmax) o->dmax = fabs(e - o->E1);
    for (int w = 0; w < o->m->n_wheels; w++)
        if (o->m->wheel[w].dof != EEH_NONE && P[w] < o->Pmin) o->Pmin = P[w];
    o->k++;
    return 0;
}

/* Deterministic, smooth initial displacement field about the static
 * equilibrium: a rail bump (w and its slope, width 0.5 m), the support masses
 * under it at a fifth of the rail's amplitude, and every vehicle DOF offset.
 * Smooth on purpose: the start with a = 0 is inconsistent, and a field with
 * content at w dt >> 1 would lose most of its energy in the first step. */
static void initial_field(const eeh_model *m, const double *qs, double *q0, double amp)
{
    memcpy(q0, qs, m->n * sizeof *q0);
    for (size_t k = 0; k < m->n_nodes; k++) {
        double x = m->node_x[k] - m->obs_x, s = 0.5;
        double b = exp(-x * x / (s * s));
        size_t d = m->node_dof[k], next = k + 1 < m->n_nodes ? m->node_dof[k + 1] : m->n;
        q0[d] += amp * b;
        q0[d + 1] += amp * b * (-2 * x / (s * s));
        for (size_t j = d + 2; j < next && (m->n_wheels == 0 || m->wheel[0].dof == EEH_NONE || j < m->wheel[0].dof); j++)
            q0[j] += 0.2 * amp * b; /* support masses of node k */
    }
    if (m->n_wheels && m->wheel[0].dof != EEH_NONE)
        for (size_t j = m->wheel[0].dof; j < m->n; j++) q0[j] += amp * (0.5 + 0.1 * (double)(j - m->wheel[0].dof));
}

static void run_energy(eeh_params *p, double amp, const char *label)
{
    SET(p, "vehicle.speed", "0");
    SET(p, "solver.duration", "1");
    SET(p, "track.pad_c", "0");
    SET(p, "track.c2", "0");
    SET(p, "track.c3", "0");
    SET(p, "vehicle.c_primary", "0");
    SET(p, "vehicle.c_secondary", "0");
    SET(p, "track.end_margin", "4");
    eeh_error err = {0};
    eeh_model *m = NULL;
    ck_assert_msg(eeh_model_create(p, &m, &err) == EEH_OK, "%s", err.msg);
    for (size_t i = 0; i < m->prof.nnz; i++) ck_assert(m->C[i] == 0.0);
    double *qs = malloc(m->n * sizeof *qs), *q0 = malloc(m->n * sizeof *q0), Ps[4];
    ck_assert_msg(eeh_model_static(m, qs, Ps, &err) == EEH_OK, "%s", err.msg);
    initial_field(m, qs, q0, amp);
    energy_obs o = {.m = m, .qs = qs, .dq = malloc(m->n * sizeof(double)), .tmp = malloc(m->n * sizeof(double)),
                    .Pmin = INFINITY};
    eeh_observer obs = {&o, sample};
    size_t steps;
    ck_assert_msg(eeh_newmark_run(m, q0, NULL, Ps, &obs, &steps, &err) == EEH_OK, "%s", err.msg);
    printf("%s: n = %zu DOFs, %zu steps; E0 = %.6e J, E1/E0 - 1 = %.3g (first step), max |E - E1| / E1 = %.3g\n",
           label, m->n, steps, o.E0, o.E1 / o.E0 - 1, o.dmax / o.E1);
    ck_assert_uint_ge(steps, 10000);
    ck_assert(o.E1 > 0);
    if (m->n_wheels && m->wheel[0].dof != EEH_NONE) ck_assert_msg(o.Pmin > 0, "contact lost: energy not quadratic");
    ck_assert_msg(o.dmax <= 1e-6 * o.E1, "%s: energy drift %g relative", label, o.dmax / o.E1);
    free(o.dq);
    free(o.tmp);
    free(qs);
    free(q0);
    eeh_model_destroy(m);
}

START_TEST(track_only_energy_conserved)
{
    /* slab track (two layers), no vehicle load: kind loads with gravity 0
     * gives zero loads, so the system is unforced */
    eeh_params p;
    eeht_params_track(&p);
    SET(&p, "vehicle.kind", "loads");
    SET(&p, "vehicle.n_loads", "1");
    SET(&p, "vehicle.gravity", "0");
    run_energy(&p, 1e-4, "slab track");
}
END_TEST

START_TEST(car_on_track_energy_conserved)
{
    /* car standing on the slab track, all damping zero, linear contact:
     * oscillation about the static equilibrium (gravity and the preload are
     * constant forces, so the energy about equilibrium is conserved, with the
     * contact springs' 1/2 k_h d^2 included) */
    eeh_params p;
    eeht_params_track(&p);
    SET(&p, "contact.law", "linear");
    run_energy(&p, 1e-5, "car on slab track");
}
END_TEST

int main(void)
{
    Suite *s = suite_create("energy");
    TCase *tc = tcase_create("core");
    tcase_add_test(tc, track_only_energy_conserved);
    tcase_add_test(tc, car_on_track_energy_conserved);
    suite_add_tcase(s, tc);
    return eeht_run_suite(s);
}
