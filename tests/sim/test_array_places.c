/* test_array_places.c: every allowed harvester placement builds and runs,
 * every other is refused naming the rule (issue 20, item 7).
 *
 * Before the fix the observation point's node of the bay mesh could be
 * moved to a second harvester's place near it (eeh.positions = 0, 0.63 at
 * track.spacing 0.6: "internal: no rail node at the observation point",
 * also 0.57, 1.23, eeh.pitch 0.58 and 0.62), and eeh.positions = 0, 1e-300
 * ran two harvesters on one node (energy_per_metre 1.7e300 J/m).
 * The rule now: harvesters at least the minimum gap (track.spacing /
 * track.elements_per_bay / 100 = 1.5 mm at the defaults) apart, and each
 * harvester's place in its bay on a seat or another harvester's place, or
 * at least that gap from them. */
#include <check.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "eeh/evaluate.h"
#include "model/mesh.h"
#include "model/model.h"
#include "testutil.h"

START_TEST(observation_node_stays)
{
    /* n = 4: regular nodes 0, 0.25, 0.5, 0.75; the observation point at
     * 0.5 takes the regular node 0.5; a harvester at 0.55 is within a
     * quarter element of it and used to move it. Expected: both nodes. */
    double phis[2] = {0.5, 0.55}, fr[EEH_MESH_FR_MAX];
    int k = eeh_mesh_bay_fractions(4, phis, 2, fr);
    int obs = 0, second = 0;
    for (int j = 0; j < k; j++) obs |= fr[j] == 0.5, second |= fr[j] == 0.55;
    ck_assert_msg(obs && second, "fractions lack 0.5 (%d) or 0.55 (%d)", obs, second);
    ck_assert_int_eq(k, 5);
    /* a harvester near another regular node still takes it (no extra node) */
    double phis2[2] = {0.5, 0.27};
    ck_assert_int_eq(eeh_mesh_bay_fractions(4, phis2, 2, fr), 4);
}
END_TEST

/* Build the models of p a run needs (the lever on the rail, the PAF
 * reference harvester on the rail, the no-EEH companion): EEH_OK, or the
 * refusal of eeh_params_check. */
static eeh_status build(const eeh_params *p, eeh_error *err)
{
    eeh_status st = eeh_params_check(p, err);
    if (st) return st;
    const int mounts[3] = {p->mount, EEH_MOUNT_RAIL, EEH_MOUNT_NONE};
    for (int k = 0; k < 3 && st == EEH_OK; k++) {
        eeh_params q = *p;
        q.mount = mounts[k];
        eeh_model *m = NULL;
        st = eeh_model_create(&q, &m, err);
        if (st != EEH_OK) break;
        /* the observation point and every harvester on a node of their own x */
        ck_assert_double_eq_tol(m->node_x[m->obs_node], m->obs_x, 1e-12);
        for (int e = 0; e < m->n_place; e++) ck_assert_double_eq_tol(m->node_x[m->place[e].node], m->place[e].x, 1e-9);
        eeh_model_destroy(m);
    }
    return st;
}

START_TEST(pitch_sweep_builds_or_is_refused)
{
    /* eeh.count = 3, eeh.pitch over [0.5, 0.7] m every 0.5 mm (the issue's
     * scan failed at 0.58 and 0.62): each builds, or is refused by the gap
     * rule, exactly when a harvester's place in its bay is nearer than the
     * gap (but not equal) to a seat or to another harvester's place. */
    eeh_params p;
    eeh_params_default(&p);
    const double gap = eeh_params_min_gap(&p);
    ck_assert_double_eq_tol(gap, 0.6 / 4 / 100, 1e-15);
    int built = 0, refused = 0;
    for (int i = 0; i <= 400; i++) {
        SET(&p, "eeh.count", "3");
        char v[32];
        snprintf(v, sizeof v, "%.4f", 0.5 + 0.0005 * i);
        SET(&p, "eeh.pitch", v);
        eeh_error err = {0};
        eeh_status st = build(&p, &err);
        /* the rule by hand: places 0.3 + k pitch (mod 0.6), k = 1, 2 */
        int near = 0;
        for (int k = 0; k < 3; k++) {
            double a = fmod(0.3 + k * p.eeh_pitch, 0.6);
            double ds = fmin(a, 0.6 - a);
            if (k > 0 && ds > 1e-9 && ds < gap * (1 - 1e-9)) near = 1;
            for (int j = 0; j < k; j++) {
                double d = fabs(a - fmod(0.3 + j * p.eeh_pitch, 0.6));
                d = fmin(d, 0.6 - d);
                if (d > 1e-9 && d < gap * (1 - 1e-9)) near = 1;
            }
        }
        if (near) {
            ck_assert_msg(st == EEH_E_INPUT && strstr(err.msg, "minimum gap") && strstr(err.msg, "eeh.pitch"),
                          "pitch %s: %s", v, err.msg);
            refused++;
        } else {
            ck_assert_msg(st == EEH_OK, "pitch %s: %s", v, err.msg);
            built++;
        }
    }
    printf("pitch sweep: %d built, %d refused by the gap rule\n", built, refused);
    ck_assert_int_gt(refused, 0);
    ck_assert_int_gt(built, 390);
}
END_TEST

START_TEST(issue_cases)
{
    eeh_params p;
    eeh_error err = {0};
    /* the failures of the issue: now run, and the same array given either way is the same run */
    const char *ok[] = {"0, 0.63", "0, 0.57", "0, 1.23", "0, 0.0015", "0, 0.3015", "0, 0.6015"};
    for (size_t i = 0; i < sizeof ok / sizeof ok[0]; i++) {
        eeh_params_default(&p);
        SET(&p, "eeh.positions", ok[i]);
        ck_assert_msg(build(&p, &err) == EEH_OK, "%s: %s", ok[i], err.msg);
    }
    /* refused, naming the rule */
    struct {
        const char *key, *value, *needle;
    } bad[] = {
        {"eeh.positions", "0, 1e-300", "harvesters 1 and 2 are 1e-300 m apart: allowed at least the minimum gap 0.0015 m"},
        {"eeh.positions", "0, 0.001", "harvesters 1 and 2 are 0.001 m apart"},
        {"eeh.positions", "0, 0.6001", "sits 0.0001 m from the place of harvester 1"},
        {"eeh.positions", "0, 0.3006", "is 0.0006 m from a rail seat"},
        {"eeh.pitch", "1e-300", "key 'eeh.pitch' = 1e-300: harvesters 1 and 2 are 1e-300 m apart"},
    };
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        eeh_params_default(&p);
        if (!strcmp(bad[i].key, "eeh.pitch")) SET(&p, "eeh.count", "2");
        SET(&p, bad[i].key, bad[i].value);
        ck_assert_int_eq(build(&p, &err), EEH_E_INPUT);
        ck_assert_msg(strstr(err.msg, bad[i].needle) && strstr(err.msg, "minimum gap"), "%s = %s: %s", bad[i].key,
                      bad[i].value, err.msg);
    }
    /* the gap scales with the mesh: 0.15 mm at 40 elements per bay */
    eeh_params_default(&p);
    SET(&p, "track.elements_per_bay", "40");
    SET(&p, "eeh.positions", "0, 0.00015, 0.30015");
    ck_assert_msg(build(&p, &err) == EEH_OK, "%s", err.msg);
    /* a whole run at the issue's first case: eeh.positions = 0, 0.63 is
     * eeh.count = 2 at eeh.pitch = 0.63, bit for bit (cheap loads vehicle) */
    eeh_params a, b;
    eeh_params_default(&a);
    a.vehicle_kind = EEH_VEH_LOADS;
    a.irr_kind = EEH_IRR_NONE;
    b = a;
    SET(&a, "eeh.positions", "0, 0.63");
    SET(&b, "eeh.count", "2");
    SET(&b, "eeh.pitch", "0.63");
    eeh_evaluator *ev;
    ck_assert_int_eq(eeh_evaluator_create(&ev, &err), EEH_OK);
    eeh_summary sa, sb;
    ck_assert_msg(eeh_evaluate(ev, &a, NULL, &sa, &err) == EEH_OK, "%s", err.msg);
    ck_assert_msg(eeh_evaluate(ev, &b, NULL, &sb, &err) == EEH_OK, "%s", err.msg);
    eeh_evaluator_destroy(ev);
    ck_assert_int_eq(sa.n_eeh, 2);
    ck_assert(sa.eeh_energy[1] > 0 && isfinite(sa.energy_per_metre));
    eeht_same_summary(&sa, &sb, "positions 0, 0.63 vs pitch 0.63");
}
END_TEST

int main(void)
{
    Suite *s = suite_create("array_places");
    TCase *tc = tcase_create("core");
    tcase_set_timeout(tc, 300);
    tcase_add_test(tc, observation_node_stays);
    tcase_add_test(tc, pitch_sweep_builds_or_is_refused);
    tcase_add_test(tc, issue_cases);
    suite_add_tcase(s, tc);
    return eeht_run_suite(s);
}
