/* test_run_length.c: the length of a run is limited (issue 7, item 1).
 *
 * Before: `--set vehicle.speed=1e-6` ran forever (3.2e7 s of simulated
 * time, 3.2e11 steps), 1e-300 exited 0 with every figure null (the step
 * count (size_t)ceil(t_end / dt) overflowed: undefined behaviour), 1e-320
 * failed with "internal: no rail node at the observation point". Now the
 * derived run time travel / speed is limited like solver.duration (its
 * registry maximum, 1000 s) and every run to EEH_MAX_STEPS steps; a run past
 * either is refused with EEH_E_INPUT naming the key, the derived time or
 * steps and the limit, before anything is built. A long run that is allowed
 * announces itself with an estimate. */
#define _DEFAULT_SOURCE /* usleep, kill */
#include <signal.h>
#include <stdarg.h>

#include "cli/cli_testutil.h"
#include "testutil.h"

static void refused(const char *speed, const char *duration, const char *dt, const char *key, const char *limit)
{
    eeh_params p;
    eeh_params_default(&p);
    SET(&p, "vehicle.speed", speed);
    SET(&p, "solver.duration", duration);
    SET(&p, "solver.dt", dt);
    eeh_error err = {0};
    eeh_run_plan pl;
    ck_assert_int_eq(eeh_run_plan_get(&p, &pl, &err), EEH_E_INPUT);
    printf("speed %s, duration %s, dt %s: %s\n", speed, duration, dt, err.msg);
    ck_assert_ptr_null(strchr(err.msg, '\n'));
    ck_assert_msg(strstr(err.msg, key), "'%s' lacks '%s'", err.msg, key);
    ck_assert_msg(strstr(err.msg, limit), "'%s' lacks the limit '%s'", err.msg, limit);
    /* the run itself is refused the same way, at once */
    eeh_summary s;
    eeh_error e2 = {0};
    eeh_trace tr = {0};
    ck_assert_int_eq(eeh_run(&p, &tr, &s, &e2), EEH_E_INPUT);
    ck_assert_str_eq(e2.msg, err.msg);
    ck_assert_uint_eq(tr.n_samples, 0);
    eeh_trace_destroy(&tr);
}

START_TEST(tiny_speeds_refused)
{
    /* travel 32.4 m (run-in 6 + 2 x 3 margins + 20.4 m of car) */
    refused("1e-6", "0", "1e-4", "key 'vehicle.speed' = 1e-06 m/s", "1000 s allowed");
    refused("1e-300", "0", "1e-4", "key 'vehicle.speed'", "1000 s allowed");
    {
        /* subnormal: its text is refused by the number parser (issue 20, item
         * 19: below the normal doubles); given as a number, by the run length
         * (t_end = inf) */
        eeh_params p;
        eeh_params_default(&p);
        SET(&p, "solver.duration", "0");
        SET(&p, "solver.dt", "1e-4");
        eeh_error err = {0};
        ck_assert_int_eq(eeh_params_set(&p, "vehicle.speed", "1e-320", &err), EEH_E_INPUT);
        ck_assert_msg(strstr(err.msg, "key 'vehicle.speed'") && strstr(err.msg, "below the range"), "%s", err.msg);
        ck_assert_int_eq(eeh_params_set_number(&p, "vehicle.speed", 1e-320, &err), EEH_OK);
        eeh_run_plan pl;
        ck_assert_int_eq(eeh_run_plan_get(&p, &pl, &err), EEH_E_INPUT);
        ck_assert_msg(strstr(err.msg, "key 'vehicle.speed'") && strstr(err.msg, "1000 s allowed"), "%s", err.msg);
    }
    refused("0.01", "0", "1e-4", "key 'vehicle.speed'", "1000 s allowed");   /* 3240 s */
    /* within 1000 s but more than 1e7 steps: 810 s at dt = 5e-5 s */
    refused("0.04", "0", "5e-5", "key 'vehicle.speed'", "1e+07 allowed");
    /* a given duration with a tiny step */
    refused("0", "1000", "1e-5", "key 'solver.dt' = 1e-05 s", "1e+07 allowed");
}
END_TEST

START_TEST(limits_are_not_overstated)
{
    /* the speed the message allows is accepted: 32.4 m / 1000 s */
    eeh_params p;
    eeh_params_default(&p);
    SET(&p, "vehicle.speed", "0.0324");
    eeh_run_plan pl;
    eeh_error err = {0};
    ck_assert_msg(eeh_run_plan_get(&p, &pl, &err) == EEH_OK, "%s", err.msg);
    ck_assert_double_eq_tol(pl.t_end, 1000.0, 1e-9);
    ck_assert_double_eq(pl.steps, 1e7);
    ck_assert_int_eq(pl.runs, 3); /* lever, PAF reference, no-EEH */
    /* the default plan: 3888 steps, and its DOF estimate within 5 % of the model */
    eeh_params_default(&p);
    ck_assert(eeh_run_plan_get(&p, &pl, &err) == EEH_OK);
    ck_assert_double_eq(pl.steps, 3888);
    eeh_model *m = NULL;
    ck_assert(eeh_model_create(&p, &m, &err) == EEH_OK);
    ck_assert_msg(fabs(pl.dofs / (double)m->n - 1) < 0.05, "estimate %g DOFs, model %zu", pl.dofs, m->n);
    ck_assert_double_eq(pl.t_end, m->t_end);
    eeh_model_destroy(m);
}
END_TEST

START_TEST(step_count_guard)
{
    size_t n = 7;
    ck_assert_int_eq(eeh_step_count(INFINITY, 1e-4, &n), -1);
    ck_assert_int_eq(eeh_step_count(NAN, 1e-4, &n), -1);
    ck_assert_int_eq(eeh_step_count(1e300, 1e-4, &n), -1);
    ck_assert_int_eq(eeh_step_count(1.0, 0.0, &n), -1);
    ck_assert_uint_eq(n, 7);
    ck_assert_int_eq(eeh_step_count(0.3888, 1e-4, &n), 0);
    ck_assert_uint_eq(n, 3888);
    ck_assert_int_eq(eeh_step_count(1000.0, 1e-4, &n), 0);
    ck_assert_uint_eq(n, 10000000);
}
END_TEST

START_TEST(cli_refuses_and_writes_nothing)
{
    const char *cwd = tmp_path("speed");
    remove_tree(cwd);
    run_result r = run_eeh(cwd, NULL, "simulate", "--set", "vehicle.speed=1e-6", "--out", "out", NULL);
    ck_assert_int_eq(r.code, 2);
    one_line_error(&r, "vehicle.speed");
    ck_assert_msg(strstr(r.err, "1000 s"), "%s", r.err);
    ck_assert_int_eq(dir_entries(cwd), 0);
    run_free(&r);
}
END_TEST

/* Start EEH_BIN with the NULL-terminated arguments in cwd (created), its
 * stderr to *errp; the child's pid. */
static pid_t spawn_eeh(const char *cwd, char *errp, size_t n, ...)
{
    const char *argv[32] = {EEH_BIN};
    int argc = 1;
    va_list ap;
    va_start(ap, n);
    const char *a;
    while ((a = va_arg(ap, const char *)) && argc < 31) argv[argc++] = a;
    va_end(ap);
    argv[argc] = NULL;
    eeh_mkdir_p(cwd, NULL);
    snprintf(errp, n, "%s/../%s.stderr", cwd, strrchr(cwd, '/') + 1);
    unlink(errp);
    pid_t pid = fork();
    if (pid == 0) {
        int fe = open(errp, O_WRONLY | O_CREAT | O_TRUNC, 0644), fo = open("/dev/null", O_WRONLY);
        dup2(fo, 1);
        dup2(fe, 2);
        if (chdir(cwd) != 0) _exit(99);
        execv(EEH_BIN, (char *const *)argv);
        _exit(98);
    }
    return pid;
}

START_TEST(cli_announces_a_long_run)
{
    /* 0.05 m/s: 648 s simulated, 6.48e6 steps x 3 runs: announced on stderr
     * before it starts; the test reads the announcement from the running
     * process and stops it (it does not pay for the run) */
    const char *cwd = tmp_path("long");
    remove_tree(cwd);
    char errp[4200];
    pid_t pid = spawn_eeh(cwd, errp, sizeof errp, "simulate", "--set", "vehicle.speed=0.05", "--set",
                          "irregularity.kind=none", "--out", "out", (const char *)NULL);
    ck_assert(pid > 0);
    char *err = NULL;
    for (int i = 0; i < 600; i++) { /* up to 60 s on a loaded machine */
        free(err);
        err = read_text(errp);
        if (err && strchr(err, '\n')) break;
        usleep(100000);
    }
    kill(pid, SIGTERM);
    waitpid(pid, NULL, 0);
    ck_assert_msg(err && strncmp(err, "eeh: simulate: a long run: 6.48e+06 steps x 3 runs", 50) == 0, "%s",
                  err ? err : "(no stderr)");
    ck_assert_msg(strstr(err, "estimated "), "%s", err);
    free(err);
    /* an input error of the model build (the missing CSV) comes first, alone: no announcement */
    run_result r = run_eeh(cwd, NULL, "simulate", "--set", "vehicle.speed=0.05", "--set", "irregularity.kind=csv",
                           "--set", "irregularity.file=/nonexistent.csv", "--out", "out", NULL);
    ck_assert_int_ne(r.code, 0);
    one_line_error(&r, "irregularity.file");
    run_free(&r);
    /* --quiet: no announcement, only the error */
    r = run_eeh(cwd, NULL, "simulate", "--quiet", "--set", "vehicle.speed=0.05", "--set", "irregularity.kind=csv",
                "--set", "irregularity.file=/nonexistent.csv", "--out", "out", NULL);
    ck_assert_msg(!strstr(r.err, "long run"), "%s", r.err);
    one_line_error(&r, "irregularity.file");
    run_free(&r);
}
END_TEST


/* Issue 20, item 14: the memory of the recorded trace is estimated with
 * the time and a run that needs more than solver.max_memory (default 4e9 B)
 * is refused before anything is built. Before: `--set vehicle.cars=16 --set
 * eeh.count=32 --set vehicle.speed=1` printed a time estimate only and grew
 * by 15 MB/s towards ~19 GB of data (548 channels x 4.26e6 samples x 8 B).
 * Expected figures, by hand: 64 wheels, 32 harvesters: channels bound
 * 5 + 2 x 64 + 1 + 1 + 3 + 8 + 31 x 14 = 580; travel 6 + 6 + 15 x 25 + 20.4
 * + 31 x 0.6 ... / 1 m/s at dt 1e-4 s gives pl.steps, the capacity the
 * first 4096 x 2^k above steps + 1. The bound is checked against the
 * recorder's own channel list (eeh_recorder_init) for several vehicles and
 * arrays: never below it. */
#include "model/model.h"
#include "observe/record.h"

START_TEST(memory_refused_with_the_need)
{
    eeh_params p;
    eeh_params_default(&p);
    SET(&p, "vehicle.cars", "16");
    SET(&p, "eeh.count", "32");
    SET(&p, "vehicle.speed", "1");
    eeh_error err = {0};
    eeh_run_plan pl;
    ck_assert_int_eq(eeh_run_plan_get(&p, &pl, &err), EEH_E_INPUT);
    printf("%s\n", err.msg);
    ck_assert_ptr_nonnull(strstr(err.msg, "key 'solver.max_memory' = 4e+09 B"));
    ck_assert_ptr_nonnull(strstr(err.msg, "580 channels"));
    eeh_summary s;
    eeh_trace tr = {0};
    eeh_error e2 = {0};
    ck_assert_int_eq(eeh_run(&p, &tr, &s, &e2), EEH_E_INPUT); /* at once, nothing recorded */
    ck_assert_str_eq(e2.msg, err.msg);
    ck_assert_uint_eq(tr.n_samples, 0);
    /* overridable: with a larger limit the plan holds, and says what it needs */
    SET(&p, "solver.max_memory", "1e11");
    ck_assert_msg(eeh_run_plan_get(&p, &pl, &err) == EEH_OK, "%s", err.msg);
    double cap = 4096;
    while (cap < pl.steps + 1) cap *= 2;
    ck_assert(cap / 2 < pl.steps + 1);
    ck_assert_double_eq(pl.channels, 580);
    ck_assert_double_eq(pl.trace_bytes, 580 * cap * 8);
    printf("16 cars x 32 harvesters at 1 m/s: %.3g steps, trace %.3g B\n", pl.steps, pl.trace_bytes);
    ck_assert(pl.trace_bytes > 1.8e10 && pl.trace_bytes < 4e10);

    /* the bound against the recorder's list */
    static const char *const cfg[][6] = {
        {"vehicle.cars", "1", "eeh.count", "1", "", ""},     {"vehicle.cars", "2", "eeh.count", "3", "", ""},
        {"eeh.mount", "none", "eeh.count", "1", "", ""},     {"eeh.mount", "rail", "eeh.count", "4", "", ""},
        {"track.layers", "1", "eeh.count", "2", "", ""},     {"lever.E", "2e11", "eeh.count", "5", "", ""},
        {"vehicle.kind", "wheelset", "eeh.count", "1", "", ""},
        /* the fatigue model's M_hinge per harvester (issue 23) */
        {"lever.E", "2e11", "eeh.count", "3", "lever.material", "steel"},
    };
    for (size_t k = 0; k < sizeof cfg / sizeof *cfg; k++) {
        eeh_params q;
        eeh_params_default(&q);
        SET(&q, cfg[k][0], cfg[k][1]);
        SET(&q, cfg[k][2], cfg[k][3]);
        if (*cfg[k][4]) SET(&q, cfg[k][4], cfg[k][5]);
        SET(&q, "solver.duration", "0.01");
        ck_assert_msg(eeh_run_plan_get(&q, &pl, &err) == EEH_OK, "%s", err.msg);
        eeh_model *m = NULL;
        ck_assert_msg(eeh_model_create(&q, &m, &err) == EEH_OK, "%s=%s: %s", cfg[k][0], cfg[k][1], err.msg);
        eeh_recorder rec;
        eeh_trace t = {0};
        ck_assert_int_eq(eeh_recorder_init(&rec, m, &t), 0);
        printf("%s=%s %s=%s: %zu channels recorded, bound %.0f\n", cfg[k][0], cfg[k][1], cfg[k][2], cfg[k][3],
               t.n_channels, pl.channels);
        ck_assert((double)t.n_channels <= pl.channels);
        /* only optional ones missing: body, and per place its slab (3) and M_lever */
        ck_assert((double)t.n_channels >= pl.channels - 1 - 4 * atof(cfg[k][3]));
        eeh_trace_destroy(&t);
        eeh_model_destroy(m);
    }
}
END_TEST

int main(void)
{
    Suite *s = suite_create("run_length");
    TCase *tc = tcase_create("core");
    tcase_set_timeout(tc, 120); /* before the fix, tiny speeds ran (near) forever */
    tcase_add_test(tc, tiny_speeds_refused);
    tcase_add_test(tc, limits_are_not_overstated);
    tcase_add_test(tc, step_count_guard);
    tcase_add_test(tc, cli_refuses_and_writes_nothing);
    tcase_add_test(tc, cli_announces_a_long_run);
    tcase_add_test(tc, memory_refused_with_the_need);
    suite_add_tcase(s, tc);
    return eeht_run_suite(s);
}
