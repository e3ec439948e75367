/* test_problem.c: problem files and --set: values reach the registry,
 * study sections are kept with their lines, and every bad input gives one
 * line naming file:line (or --set) and the key. */
#include <check.h>
#include <math.h>
#include <string.h>

#include "eeh/problem.h"
#include "io/io_testutil.h"
#include "testutil.h"

#define PROBLEMS EEH_SOURCE_DIR "/tests/problems/"

/* Parse text as file NAME; returns the status, message in err. */
static eeh_status parse(eeh_problem *pb, const char *text, eeh_error *err)
{
    return eeh_problem_parse(pb, "t.ini", text, strlen(text), err);
}

/* Expect failure whose message starts with prefix and contains needle. */
#define FAILS(text, prefix, needle)                                                                   \
    do {                                                                                              \
        eeh_problem pb_;                                                                              \
        eeh_problem_create(&pb_);                                                                       \
        eeh_error e_ = {0};                                                                           \
        ck_assert_int_eq(parse(&pb_, text, &e_), EEH_E_INPUT);                                        \
        ck_assert_msg(strncmp(e_.msg, prefix, strlen(prefix)) == 0, "message '%s' lacks prefix '%s'", \
                      e_.msg, prefix);                                                                \
        ck_assert_msg(strstr(e_.msg, needle), "message '%s' lacks '%s'", e_.msg, needle);             \
        ck_assert_ptr_null(strchr(e_.msg, '\n'));                                                     \
        eeh_problem_destroy(&pb_);                                                                       \
    } while (0)

START_TEST(good_file)
{
    eeh_problem pb;
    eeh_problem_create(&pb);
    ck_assert_str_eq(pb.name, "default");
    eeh_error err = {0};
    ck_assert_msg(eeh_problem_read(&pb, PROBLEMS "good.ini", &err) == EEH_OK, "%s", err.msg);
    ck_assert_str_eq(pb.name, "good");
    ck_assert_double_eq(pb.params.speed, 55.5);
    ck_assert_double_eq(pb.params.car_mass, 30000.0);
    ck_assert_int_eq(pb.params.integrator, EEH_INT_CVODE);
    ck_assert_double_eq(pb.params.dt, 2e-4);
    /* untouched keys keep their registry defaults */
    eeh_params def;
    eeh_params_default(&def);
    ck_assert_double_eq(pb.params.rail_EI, def.rail_EI);
    /* study sections, verbatim with their lines (see tests/problems/good.ini) */
    ck_assert_uint_eq(pb.n_extra, 3);
    ck_assert_str_eq(pb.extra[0].section, "study");
    ck_assert_str_eq(pb.extra[0].key, "algorithm");
    ck_assert_str_eq(pb.extra[0].value, "LN_COBYLA");
    ck_assert_int_eq(pb.extra[0].line, 12);
    ck_assert_str_eq(pb.extra[1].section, "variable lever.EI");
    ck_assert_str_eq(pb.extra[1].key, "min");
    ck_assert_int_eq(pb.extra[1].line, 15);
    ck_assert_str_eq(pb.extra[2].value, "1e4");
    ck_assert_int_eq(pb.extra[2].line, 16);
    eeh_problem_destroy(&pb);
}
END_TEST

START_TEST(unknown_key_names_file_line)
{
    eeh_problem pb;
    eeh_problem_create(&pb);
    eeh_error err = {0};
    ck_assert_int_eq(eeh_problem_read(&pb, PROBLEMS "bad_key.ini", &err), EEH_E_INPUT);
    ck_assert_msg(strstr(err.msg, "bad_key.ini:4: "), "%s", err.msg);
    ck_assert_msg(strstr(err.msg, "vehicle.sped"), "%s", err.msg);
    ck_assert_msg(strstr(err.msg, "eeh keys"), "%s", err.msg);
    /* a failed read leaves the problem as it was */
    eeh_params def;
    eeh_params_default(&def);
    ck_assert_double_eq(pb.params.speed, def.speed);
    ck_assert_str_eq(pb.name, "default");
    eeh_problem_destroy(&pb);
}
END_TEST

START_TEST(bad_inputs)
{
    FAILS("; x\n[vehicel]\nspeed = 1\n", "t.ini:2: ", "unknown section [vehicel]");
    FAILS("[vehicle]\nspeed = 8o\n", "t.ini:2: ", "vehicle.speed");
    FAILS("[vehicle]\nspeed = \n", "t.ini:2: ", "vehicle.speed");
    FAILS("[vehicle]\nspeed = 80\n\nspeed = 81\n", "t.ini:4: ", "given twice (first at line 2)");
    FAILS("[vehicle]\nspeed = 80\n[vehicle]\nspeed = 81\n", "t.ini:4: ", "vehicle.speed");
    FAILS("[vehicle]\nspeed = inf\n", "t.ini:2: ", "vehicle.speed");
    FAILS("[vehicle]\nspeed = nan\n", "t.ini:2: ", "vehicle.speed");
    FAILS("[vehicle]\ncar_mass = -1\n", "t.ini:2: ", "vehicle.car_mass");
    FAILS("speed = 80\n", "t.ini:1: ", "outside a section");
    FAILS("[vehicle]\nthis is not an assignment\n", "t.ini:2: ", "expected");
    FAILS("[vehicle\nspeed = 80\n", "t.ini:1: ", "expected");
    FAILS("[solver]\nintegrator = euler\n", "t.ini:2: ", "newmark");
    FAILS("[variable lever.EI]\nmin = 1\nmin = 2\n", "t.ini:3: ", "given twice");
    /* cross-key check, located at the line that set the key */
    FAILS("[track]\nspacing = 0.6\n[observe]\noffset = 0.7\n", "t.ini:4: ", "observe.offset");
    /* embedded NUL byte (would otherwise hide the rest of the line) */
    {
        eeh_problem pb;
        eeh_problem_create(&pb);
        eeh_error err = {0};
        const char text[] = "[vehicle]\nspeed = 8\0" "0\n";
        ck_assert_int_eq(eeh_problem_parse(&pb, "t.ini", text, sizeof text - 1, &err), EEH_E_INPUT);
        ck_assert_msg(strstr(err.msg, "t.ini:2: ") && strstr(err.msg, "NUL"), "%s", err.msg);
        eeh_problem_destroy(&pb);
    }
}
END_TEST

START_TEST(long_lines)
{
    /* libinih's buffer is 200 bytes; a longer line must be refused, not cut. */
    char text[1200];
    char pad[400];
    memset(pad, '0', 300);
    pad[300] = '\0';
    snprintf(text, sizeof text, "[vehicle]\n\nspeed = 5%s\n", pad);
    FAILS(text, "t.ini:3: ", "line too long");
    /* ... but a long comment is fine: comments are removed first */
    snprintf(text, sizeof text, "[vehicle]\nspeed = 50 ; %s\n; %s\n", pad, pad);
    eeh_problem pb;
    eeh_problem_create(&pb);
    eeh_error err = {0};
    ck_assert_msg(parse(&pb, text, &err) == EEH_OK, "%s", err.msg);
    ck_assert_double_eq(pb.params.speed, 50.0);
    eeh_problem_destroy(&pb);
    /* section names beyond libinih's 50-byte section buffer */
    memset(pad, 'x', 60);
    pad[60] = '\0';
    snprintf(text, sizeof text, "[variable %s]\nmin = 1\n", pad);
    FAILS(text, "t.ini:1: ", "section name too long");
}
END_TEST

START_TEST(indentation_is_not_continuation)
{
    /* libinih would read an indented line as the continuation of the
     * previous value; here indentation is cosmetic. */
    eeh_problem pb;
    eeh_problem_create(&pb);
    eeh_error err = {0};
    ck_assert_msg(parse(&pb, "[vehicle]\n  speed = 40\n    car_mass = 20000\r\n\t[ study ]\n\tx = 1\n", &err) == EEH_OK,
                  "%s", err.msg);
    ck_assert_double_eq(pb.params.speed, 40.0);
    ck_assert_double_eq(pb.params.car_mass, 20000.0);
    ck_assert_uint_eq(pb.n_extra, 1);
    ck_assert_str_eq(pb.extra[0].section, "study");
    ck_assert_int_eq(pb.extra[0].line, 5);
    eeh_problem_destroy(&pb);
}
END_TEST

START_TEST(relative_paths_follow_the_file)
{
    eeh_problem pb;
    eeh_problem_create(&pb);
    eeh_error err = {0};
    const char *text = "[irregularity]\nkind = csv\nfile = profile.csv\n";
    ck_assert_msg(eeh_problem_parse(&pb, "some/dir/p.ini", text, strlen(text), &err) == EEH_OK, "%s", err.msg);
    ck_assert_str_eq(pb.params.irr_file, "some/dir/profile.csv");
    eeh_problem_destroy(&pb);
    eeh_problem_create(&pb);
    text = "[irregularity]\nkind = csv\nfile = /abs/profile.csv\n";
    ck_assert_int_eq(eeh_problem_parse(&pb, "some/dir/p.ini", text, strlen(text), &err), EEH_OK);
    ck_assert_str_eq(pb.params.irr_file, "/abs/profile.csv");
    eeh_problem_destroy(&pb);
}
END_TEST

START_TEST(set_overrides)
{
    eeh_problem pb;
    eeh_problem_create(&pb);
    eeh_error err = {0};
    ck_assert_int_eq(eeh_problem_set(&pb, "vehicle.speed=70", &err), EEH_OK);
    ck_assert_double_eq(pb.params.speed, 70.0);
    ck_assert_int_eq(eeh_problem_set(&pb, " solver.integrator = cvode ", &err), EEH_OK);
    ck_assert_int_eq(pb.params.integrator, EEH_INT_CVODE);

    ck_assert_int_eq(eeh_problem_set(&pb, "vehicle.sped=1", &err), EEH_E_INPUT);
    ck_assert_msg(strncmp(err.msg, "--set vehicle.sped=1: ", 22) == 0 && strstr(err.msg, "unknown key"), "%s",
                  err.msg);
    ck_assert_int_eq(eeh_problem_set(&pb, "vehicle.speed=fast", &err), EEH_E_INPUT);
    ck_assert_msg(strncmp(err.msg, "--set vehicle.speed=fast: ", 26) == 0, "%s", err.msg);
    ck_assert_double_eq(pb.params.speed, 70.0); /* unchanged */
    ck_assert_int_eq(eeh_problem_set(&pb, "vehicle.speed", &err), EEH_E_INPUT);
    ck_assert_msg(strstr(err.msg, "expected key=value"), "%s", err.msg);
    ck_assert_int_eq(eeh_problem_set(&pb, "=3", &err), EEH_E_INPUT);
    ck_assert_int_eq(eeh_problem_set(&pb, "study.algorithm=LN_SBPLX", &err), EEH_E_INPUT);
    ck_assert_msg(strstr(err.msg, "--set study.algorithm=LN_SBPLX: "), "%s", err.msg);
    eeh_problem_destroy(&pb);
}
END_TEST

/* Issue 7 item 2: no key is ever dropped silently. libinih alone ignores
 * text after a section's ']' (so "[vehicle] speed = 10" set nothing) and
 * sees a CR-only file as one line (every key ignored). */
START_TEST(no_key_dropped)
{
    /* one line: refused with file:line (a comment after ']' is fine) */
    FAILS("[vehicle] speed = 10\n", "t.ini:1: ", "text after ']'");
    FAILS("; c\n[vehicle]x\nspeed = 10\n", "t.ini:2: ", "text after ']' of [vehicle]: 'x'");
    FAILS("[vehicle]]\n", "t.ini:1: ", "text after ']'");
    FAILS("[vehicle]\n[solver] dt = 1e-4\n", "t.ini:2: ", "'dt = 1e-4'");
    eeh_problem pb;
    eeh_error err = {0};
    eeh_problem_create(&pb);
    ck_assert_msg(parse(&pb, "[vehicle] ; comment\nspeed = 10\n[solver];x\ndt = 1e-4\n", &err) == EEH_OK, "%s",
                  err.msg);
    ck_assert_double_eq(pb.params.speed, 10.0);
    ck_assert_double_eq(pb.params.dt, 1e-4);
    eeh_problem_destroy(&pb);
    /* CR-only and CRLF line ends are line ends (lines counted the same) */
    const char *ends[] = {"\r", "\r\n", "\n"};
    for (int k = 0; k < 3; k++) {
        char text[256];
        snprintf(text, sizeof text, "[vehicle]%sspeed = 12.5%s%s[solver]%sdt = 2e-4%s", ends[k], ends[k], ends[k],
                 ends[k], ends[k]);
        eeh_problem_create(&pb);
        ck_assert_msg(parse(&pb, text, &err) == EEH_OK, "ends %d: %s", k, err.msg);
        ck_assert_double_eq(pb.params.speed, 12.5);
        ck_assert_double_eq(pb.params.dt, 2e-4);
        eeh_problem_destroy(&pb);
        snprintf(text, sizeof text, "[vehicle]%sspeed = 12.5%s%s[solver]%sdt = x%s", ends[k], ends[k], ends[k], ends[k],
                 ends[k]);
        FAILS(text, "t.ini:5: ", "solver.dt");
    }
}
END_TEST

/* Issue 7 item 11: an error raised later from the parameters (building the
 * model) is located at the key's line, or its --set. */
START_TEST(later_errors_located)
{
    eeh_problem pb;
    eeh_problem_create(&pb);
    eeh_error err = {0};
    const char *text = "[vehicle]\n\nspeed = 0\n[irregularity]\nkind = harmonic\n";
    ck_assert_msg(eeh_problem_parse(&pb, "d/p.ini", text, strlen(text), &err) == EEH_OK, "%s", err.msg);
    snprintf(pb.path, sizeof pb.path, "d/p.ini");
    eeh_fail(&err, EEH_E_INPUT, "key 'irregularity.kind' = 7: allowed ...");
    eeh_problem_locate(&pb, &err);
    ck_assert_str_eq(err.msg, "d/p.ini:5: key 'irregularity.kind' = 7: allowed ...");
    /* the key named first is a default: the next one named from the file */
    eeh_fail(&err, EEH_E_INPUT, "key 'solver.duration': must be > 0 s when vehicle.speed = 0");
    eeh_problem_locate(&pb, &err);
    ck_assert_str_eq(err.msg, "d/p.ini:3: key 'solver.duration': must be > 0 s when vehicle.speed = 0");
    /* --set */
    ck_assert_int_eq(eeh_problem_set(&pb, "solver.duration=0", &err), EEH_OK);
    eeh_fail(&err, EEH_E_INPUT, "key 'solver.duration': must be > 0 s");
    eeh_problem_locate(&pb, &err);
    ck_assert_str_eq(err.msg, "--set solver.duration=0: key 'solver.duration': must be > 0 s");
    /* nothing known: the file; other messages are left alone */
    eeh_fail(&err, EEH_E_INPUT, "key 'rail.EI': bad");
    eeh_problem_locate(&pb, &err);
    ck_assert_str_eq(err.msg, "d/p.ini: key 'rail.EI': bad");
    eeh_fail(&err, EEH_E_INPUT, "x.csv:3: key 'irregularity.file': bad row");
    eeh_problem_locate(&pb, &err);
    ck_assert_str_eq(err.msg, "x.csv:3: key 'irregularity.file': bad row");
    eeh_problem_destroy(&pb);
    /* the registry fits the line table */
    size_t n;
    eeh_param_table(&n);
    ck_assert_uint_le(n, EEH_PROBLEM_MAX_KEYS);
}
END_TEST

START_TEST(missing_file)
{
    eeh_problem pb;
    eeh_problem_create(&pb);
    eeh_error err = {0};
    ck_assert_int_eq(eeh_problem_read(&pb, PROBLEMS "no_such_file.ini", &err), EEH_E_IO);
    ck_assert_msg(strstr(err.msg, "no_such_file.ini") && strstr(err.msg, "No such file"), "%s", err.msg);
    eeh_problem_destroy(&pb);
}
END_TEST

int main(void)
{
    Suite *s = suite_create("problem");
    TCase *tc = tcase_create("core");
    tcase_add_test(tc, good_file);
    tcase_add_test(tc, unknown_key_names_file_line);
    tcase_add_test(tc, bad_inputs);
    tcase_add_test(tc, long_lines);
    tcase_add_test(tc, indentation_is_not_continuation);
    tcase_add_test(tc, relative_paths_follow_the_file);
    tcase_add_test(tc, set_overrides);
    tcase_add_test(tc, no_key_dropped);
    tcase_add_test(tc, later_errors_located);
    tcase_add_test(tc, missing_file);
    suite_add_tcase(s, tc);
    return eeht_run_suite(s);
}
