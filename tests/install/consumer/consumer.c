/* consumer.c: a program outside the eeh tree, built against an INSTALLED
 * eeh (tests/install/install_test.sh: once with find_package(eeh), shared
 * and static, once with pkg-config). Uses only <eeh/eeh.h>. Exit 0 = every
 * check held; each failure prints one line. */
#include <eeh/eeh.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static int failures;

static void check(int ok, const char *what)
{
    if (!ok) {
        fprintf(stderr, "consumer: FAIL: %s\n", what);
        failures++;
    }
}

/* The number after "name": in a JSON text (NAN if absent). */
static double json_figure(const char *json, const char *name)
{
    char pat[96];
    snprintf(pat, sizeof pat, "\"%s\":", name);
    const char *p = strstr(json, pat);
    return p ? strtod(p + strlen(pat), NULL) : NAN;
}

int main(void)
{
    /* headers and library of the same version */
    printf("eeh %s (headers %s)\n", eeh_version(), EEH_VERSION_STRING);
    check(strcmp(eeh_version(), EEH_VERSION_STRING) == 0, "eeh_version() == EEH_VERSION_STRING");

    /* the stable API: an opaque case, parameters by key, results as JSON */
    eeh_error err = {0};
    eeh_case *c = NULL;
    check(eeh_case_create(&c, NULL, &err) == EEH_OK && c, "eeh_case_create(NULL)");
    if (!c) return 1;
    check(eeh_case_set(c, "run.kind", "analytic", &err) == EEH_OK, "set run.kind = analytic");
    check(eeh_case_set_number(c, "analytic.x", 1.3, &err) == EEH_OK, "set analytic.x");
    check(eeh_case_set(c, "analytic.y", "-0.7", &err) == EEH_OK, "set analytic.y");
    double x = 0;
    check(eeh_case_get_number(c, "analytic.x", &x, &err) == EEH_OK && x == 1.3, "get analytic.x back");
    check(eeh_case_set(c, "vehicle.no_such_key", "1", &err) == EEH_E_INPUT && strstr(err.msg, "no_such_key"),
          "an unknown key is refused, naming it");
    char *json = NULL;
    check(eeh_case_simulate(c, NULL, &json, &err) == EEH_OK && json, "eeh_case_simulate");
    /* shifted Rastrigin at dx = 1, dy = 0: f = 1 + 10 (2 - cos 2pi - cos 0) = 1 exactly */
    double f = json ? json_figure(json, "analytic_f") : NAN;
    printf("analytic_f(1.3, -0.7) = %.17g (closed form 1)\n", f);
    check(fabs(f - 1.0) < 1e-9, "analytic_f = 1 at (1.3, -0.7)");
    eeh_free(json);
    eeh_case_destroy(c);

    char *keys = eeh_keys_json();
    check(keys && strstr(keys, "\"vehicle.speed\""), "eeh_keys_json lists vehicle.speed");
    eeh_free(keys);

    /* the struct API of the other headers */
    eeh_params p;
    eeh_params_default(&p);
    double v = 0;
    check(eeh_params_get_number(&p, "vehicle.speed", &v, &err) == EEH_OK && v > 0, "eeh_params_get_number");
    check(eeh_param_find("lever.EI") != NULL, "eeh_param_find(lever.EI)");

    if (failures) return 1;
    printf("consumer: all checks passed\n");
    return 0;
}
