#include <check.h>
#include <math.h>
#include <stdio.h>
#include "eeh/sim.h"
START_TEST(default_runs)
{
    eeh_params p; eeh_params_default(&p);
    p.mount = EEH_MOUNT_NONE; p.irr_kind = EEH_IRR_NONE;
    eeh_summary s; eeh_error err = {0}; eeh_trace tr = {0};
    eeh_status st = eeh_run(&p, &tr, &s, &err);
    ck_assert_msg(st == EEH_OK, "%s", err.msg);
    printf("P0 %g Fmax %g Fmin %g zmax %g vrms %g arms %g steps %g wall %g n %zu\n", s.static_wheel_load, s.force_max, s.force_min, s.rail_disp_max, s.rail_vel_rms, s.rail_acc_rms, s.steps, s.wall_time, tr.n_samples);
    eeh_trace_free(&tr);
}
END_TEST
int main(void)
{
    Suite *s = suite_create("smoke"); TCase *tc = tcase_create("c"); tcase_add_test(tc, default_runs); suite_add_tcase(s, tc);
    SRunner *sr = srunner_create(s); srunner_run_all(sr, CK_NORMAL); int f = srunner_ntests_failed(sr); srunner_free(sr); return f != 0;
}
