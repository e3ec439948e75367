/* test_attach.c: the attachment interface (src/model/attach.h) with a kind
 * defined here, as a new kind (a rail damper, a sensor mass) would be: a
 * spring k1 from the rail to an own DOF, a spring k2 from it to the seat's
 * base (the slab share), and a small mass on the own DOF. Appended to the
 * list with eeh_model_create_with, it must be meshed, numbered, placed and
 * stamped like the EEH.
 *
 * Reference (static, closed form): the track without it has the point
 * stiffness kp = P / w0 at the observation DOF for a load P standing there.
 * With layers = 1 the base is rigid ground, the two springs in series add
 * k1 k2 / (k1 + k2) at that DOF, and static condensation of the linear
 * model gives exactly w = P / (kp + k1 k2 / (k1 + k2)); tolerance 1e-9
 * relative (measured ~1e-15: LDL^T rounding). With layers = 2 the base is
 * the slab share and the chain is no longer a closed form: only the
 * numbering is checked there. */
#include "testutil.h"

#include "eeh/evaluate.h"
#include "model/assembler.h"

#define K1 4e7 /* N/m */
#define K2 1e8 /* N/m */

static size_t probe_ndof(const eeh_params *p)
{
    (void)p;
    return 1;
}

static eeh_status probe_place(eeh_attachment *at, const eeh_model *m, eeh_error *err)
{
    (void)at;
    (void)m;
    (void)err;
    return EEH_OK;
}

static void probe_stamp(const eeh_attachment *at, const eeh_model *m, eeh_asm *a)
{
    (void)m;
    eeh_asm_spring(a, at->rail_dof, at->first_dof, K1, 0.0);
    eeh_asm_spring(a, at->first_dof, at->base_dof, K2, 0.0);
    eeh_asm_mass(a, at->first_dof, 1.0);
}

/* designated: the fields a harvesting kind adds (run_name, reference, ...) stay NULL */
static const eeh_attach_ops probe_ops = {
    .kind = "test spring", .ndof = probe_ndof, .place = probe_place, .stamp = probe_stamp, .sample = NULL};

static void standing_load(eeh_params *p, const char *layers)
{
    eeht_params_track(p);
    SET(p, "track.layers", layers);
    SET(p, "vehicle.kind", "loads");
    SET(p, "vehicle.n_loads", "1");
    SET(p, "vehicle.speed", "0");
    SET(p, "solver.duration", "0.01");
}

static double obs_deflection(const eeh_model *m)
{
    double *q = malloc(m->n * sizeof *q), P[1];
    eeh_error err = {0};
    ck_assert_msg(eeh_model_static(m, q, P, &err) == EEH_OK, "%s", err.msg);
    double w = eeh_model_obs(m, q);
    free(q);
    return w;
}

START_TEST(spring_adds_closed_form_stiffness)
{
    eeh_params p;
    standing_load(&p, "1");
    eeh_error err = {0};
    eeh_model *m0 = NULL, *m = NULL;
    ck_assert_msg(eeh_model_create(&p, &m0, &err) == EEH_OK, "%s", err.msg);
    eeh_attachment extra = {.ops = &probe_ops, .x = p.obs_offset};
    ck_assert_msg(eeh_model_create_with(&p, &extra, 1, &m, &err) == EEH_OK, "%s", err.msg);
    ck_assert_uint_eq(m->n_att, 1);
    const eeh_attachment *at = &m->att[0];
    /* numbered right after its rail node (no seat masses with layers = 1) */
    ck_assert_uint_eq(m->n, m0->n + 1);
    ck_assert_uint_eq(at->node, m->obs_node);
    ck_assert_uint_eq(at->rail_dof, m->node_dof[m->obs_node]);
    ck_assert_uint_eq(at->first_dof, m->node_dof[m->obs_node] + 2);
    ck_assert(at->base_dof == EEH_NONE);
    ck_assert(eeh_model_harvester(m) == NULL); /* it harvests nothing */
    double w0 = obs_deflection(m0), w = obs_deflection(m), P = m0->P0;
    double kp = P / w0, expect = P / (kp + K1 * K2 / (K1 + K2));
    printf("point stiffness %.6g N/m; with the attachment w = %.9g m, closed form %.9g m (rel %.2g)\n", kp, w, expect,
           fabs(w - expect) / expect);
    ck_assert_double_eq_tol(w, expect, 1e-9 * expect);
    eeh_model_destroy(m0);
    eeh_model_destroy(m);
}
END_TEST

START_TEST(numbered_after_node_and_seat)
{
    eeh_params p;
    standing_load(&p, "2");
    eeh_error err = {0};
    eeh_model *m0 = NULL, *m = NULL;
    ck_assert_msg(eeh_model_create(&p, &m0, &err) == EEH_OK, "%s", err.msg);
    /* one at a seat (x = 0: its DOF after the seat's slab mass), one at a
     * point of the bay no node has yet (0.17 of 0.6 m, 4 elements: a node
     * of its own in every bay) */
    eeh_attachment extra[2] = {{.ops = &probe_ops, .x = 0.0}, {.ops = &probe_ops, .x = 0.17 * p.spacing}};
    ck_assert_msg(eeh_model_create_with(&p, extra, 2, &m, &err) == EEH_OK, "%s", err.msg);
    ck_assert_uint_eq(m->n_att, 2);
    size_t bays = m->n_seats - 1;
    ck_assert_uint_eq(m->n_nodes, m0->n_nodes + bays); /* one more node per bay */
    ck_assert_uint_eq(m->n, m0->n + 2 * bays + 2);
    for (int k = 0; k < 2; k++) {
        const eeh_attachment *at = &m->att[k];
        ck_assert_double_eq_tol(m->node_x[at->node], extra[k].x, 1e-12);
        ck_assert(at->seat != EEH_NONE);
        const eeh_seat *st = &m->seat[at->seat];
        ck_assert_uint_eq(at->base_dof, st->mass_dof[0]); /* the slab share */
        size_t after = m->node_dof[at->node] + 2 + (st->node == at->node ? (size_t)m->support.n_mass : 0);
        ck_assert_uint_eq(at->first_dof, after);
    }
    /* the static solve of the assembled system works with both */
    double w0 = obs_deflection(m0), w = obs_deflection(m);
    ck_assert(w > 0 && w < w0);
    eeh_model_destroy(m0);
    eeh_model_destroy(m);
}
END_TEST

/* The kinds eeh.mount names (the table of src/model/attach.c) and what
 * they tell the evaluation. Expected values: the model as documented in
 * src/sim/evaluate.c (eeh.mount = lever, two-way: the lever run, its PAF
 * reference with the same harvester on the rail, and the run without the
 * EEH; one-way: the no-EEH run drives the lever alone; rail: paf = 1, its
 * own reference, and the no-EEH run; none: one run). The run plan's count
 * (eeh_run_plan.runs) is checked against the companion runs the evaluator
 * actually makes, so the plan and the evaluation cannot drift apart. */
START_TEST(kinds_table_and_runs)
{
    static const struct {
        const char *mount, *coupling;
        int runs, full, companions, reference; /* reference: the kind has one (a run of its own two-way) */
    } c[] = {
        {"none", "two_way", 1, 1, 0, 0},
        {"rail", "two_way", 2, 2, 1, 0},
        {"rail", "one_way", 2, 2, 1, 0}, /* the rail harvester has no one-way path */
        {"lever", "two_way", 3, 3, 2, 1},
        {"lever", "one_way", 2, 1, 1, 1},
    };
    eeh_params rail;
    eeh_params_default(&rail);
    SET(&rail, "eeh.mount", "rail");
    const eeh_attach_ops *rail_kind = eeh_attach_kind(&rail);
    ck_assert(rail_kind != NULL && rail_kind->sample != NULL);
    for (size_t i = 0; i < sizeof c / sizeof c[0]; i++) {
        eeh_params p, q;
        eeh_params_default(&p);
        SET(&p, "vehicle.kind", "wheelset"); /* cheap: one wheelset passes */
        SET(&p, "irregularity.kind", "none");
        SET(&p, "eeh.mount", c[i].mount);
        SET(&p, "eeh.coupling", c[i].coupling);
        const eeh_attach_ops *k = eeh_attach_kind(&p);
        ck_assert_msg((k == NULL) == !strcmp(c[i].mount, "none"), "%s", c[i].mount);
        q = p;
        q.mount = -1;
        eeh_attach_set_kind(&q, k); /* the table both ways */
        ck_assert_int_eq(q.mount, p.mount);
        if (k) ck_assert(k->reference == (c[i].reference ? rail_kind : NULL));
        eeh_error err = {0};
        eeh_run_plan pl;
        ck_assert_msg(eeh_run_plan_get(&p, &pl, &err) == EEH_OK, "%s", err.msg);
        eeh_evaluator *ev = NULL;
        ck_assert(eeh_evaluator_create(&ev, &err) == EEH_OK);
        eeh_summary s;
        ck_assert_msg(eeh_evaluate(ev, &p, NULL, &s, &err) == EEH_OK, "%s", err.msg);
        long comp = eeh_evaluator_companion_runs(ev);
        printf("eeh.mount = %s, %s: plan %d runs, %ld companion runs, paf %g\n", c[i].mount, c[i].coupling, pl.runs,
               comp, s.paf);
        ck_assert_int_eq(pl.runs, c[i].runs);
        int full;
        ck_assert_int_eq(eeh_attach_runs(&p, &full), c[i].runs);
        ck_assert_int_eq(full, c[i].full);
        ck_assert_int_eq(comp, c[i].companions);
        /* the one-way path's lever runs are the runs the plan counts beyond the full ones */
        ck_assert_int_eq(eeh_attach_oneway(&p), c[i].full < c[i].runs);
        if (k && !k->reference) ck_assert(s.paf == 1.0); /* its own reference */
        eeh_evaluator_destroy(ev);
    }
}
END_TEST

int main(void)
{
    Suite *s = suite_create("attach");
    TCase *tc = tcase_create("interface");
    tcase_add_test(tc, spring_adds_closed_form_stiffness);
    tcase_add_test(tc, numbered_after_node_and_seat);
    tcase_add_test(tc, kinds_table_and_runs);
    suite_add_tcase(s, tc);
    return eeht_run_suite(s);
}
