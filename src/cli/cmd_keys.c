/* cmd_keys.c: `eeh keys` — the parameter reference, straight from the
 * registry. */
#include <jansson.h>
#include <math.h>
#include <string.h>

#include "cli/cli.h"
#include "eeh/params.h"
#include "eeh/report.h"
#include "report/json.h"

const char eeh_usage_keys[] =
    "usage: eeh keys [--json]\n\n"
    "Lists every model parameter as it is written in a problem file: the\n"
    "section, the key, its default, its SI unit, the allowed values and its\n"
    "meaning (with the source of the default), then the aliases (another\n"
    "name and unit for a parameter, e.g. vehicle.speed_kmh) and what the\n"
    "abbreviated sources stand for (TP, MN, Table 2, ...). Problem files,\n"
    "`--set SECTION.KEY=VALUE` and [variable KEY] take the same keys.\n\n"
    "  --json   print the table as a JSON array instead (aliases as entries\n"
    "           with \"alias_of\" and \"per_si\")\n";

static int keys_json(void)
{
    eeh_error err = {0};
    json_t *arr = eeh_keys_doc();
    eeh_status st = arr ? eeh_json_write(stdout, arr, &err) : eeh_fail(&err, EEH_E_NOMEM, "out of memory");
    json_decref(arr);
    if (st == EEH_OK && fflush(stdout) != 0) st = eeh_fail(&err, EEH_E_IO, "cannot write to stdout");
    return st ? eeh_cli_error(&err) : EEH_EXIT_OK;
}

static int set_flag(void *user, int k, const char *v)
{
    (void)v;
    ((int *)user)[k] = 1;
    return 0;
}

int eeh_cmd_keys(int argc, char **argv)
{
    static const eeh_cli_opt opts[] = {{"json", 0, 0}};
    int json = 0;
    int r = eeh_cli_parse(argc, argv, opts, 1, set_flag, NULL, &json);
    if (r) return r > 0 ? EEH_EXIT_OK : EEH_EXIT_INPUT;
    size_t n;
    const eeh_param_info *t = eeh_param_table(&n);
    eeh_params def;
    eeh_params_default(&def);
    if (json) return keys_json();

    /* Readable form, grouped by section like a problem file:
     *   [vehicle]
     *     speed          = 83.33333333   m/s     allowed (0, 150]
     *                      train speed (default 300 km/h; ...) */
    int wk = 0, wv = 0, wu = 0;
    for (size_t i = 0; i < n; i++) {
        const char *dot = strchr(t[i].key, '.');
        char buf[EEH_PATH_LEN + 16];
        eeh_params_format(&def, &t[i], buf, sizeof buf);
        int k = (int)strlen(dot ? dot + 1 : t[i].key), v = (int)strlen(buf), u = (int)strlen(t[i].unit);
        if (k > wk) wk = k;
        if (v > wv) wv = v;
        if (u > wu) wu = u;
    }
    if (wv < 2) wv = 2;
    size_t na, ns;
    const eeh_param_alias *al = eeh_param_aliases(&na);
    const eeh_param_source *src = eeh_param_sources(&ns);
    printf("# every model parameter: [section] then  key = default  unit  allowed values\n"
           "# (units SI; '1' = dimensionless, '-' = a name or a path;\n"
           "#  --set SECTION.KEY=VALUE)\n");
    const char *prev = "";
    size_t prev_len = 0;
    int width = eeh_cli_width(stdout), col0 = 2 + wk + 3 + wv + 2 + wu + 2; /* "  key = default  unit  " */
    for (size_t i = 0; i < n; i++) {
        const char *dot = strchr(t[i].key, '.');
        size_t sl = dot ? (size_t)(dot - t[i].key) : 0;
        if (sl != prev_len || strncmp(prev, t[i].key, sl) != 0) {
            printf("\n[%.*s]\n", (int)sl, t[i].key);
            prev = t[i].key;
            prev_len = sl;
        }
        char buf[EEH_PATH_LEN + 16], range[512];
        eeh_params_format(&def, &t[i], buf, sizeof buf);
        eeh_param_range_text(&t[i], range, sizeof range);
        printf("  %-*s = %-*s  %-*s  ", wk, dot ? dot + 1 : t[i].key, wv, buf[0] ? buf : "\"\"", wu, t[i].unit);
        char allowed[600];
        snprintf(allowed, sizeof allowed, "allowed %s", range);
        eeh_cli_wrap(stdout, allowed, col0, col0 + 8, width);
        printf("  %*s   ", wk, "");
        eeh_cli_wrap(stdout, t[i].doc, wk + 5, wk + 5, width);
        /* its aliases: another name and unit, accepted wherever the key is */
        for (size_t a = 0; a < na; a++) {
            if (strcmp(al[a].target, t[i].key)) continue;
            const char *adot = strchr(al[a].key, '.');
            char v[64];
            snprintf(v, sizeof v, "%.10g", t[i].def * al[a].per_si);
            printf("  %-*s = %-*s  %-*s  ", wk, adot ? adot + 1 : al[a].key, wv, v, wu, al[a].unit);
            char what[200];
            snprintf(what, sizeof what, "alias of %s: sets it to value / %g %s", dot ? dot + 1 : t[i].key, al[a].per_si,
                     t[i].unit);
            eeh_cli_wrap(stdout, what, col0, col0 + 2, width);
            printf("  %*s   ", wk, "");
            eeh_cli_wrap(stdout, al[a].doc, wk + 5, wk + 5, width);
        }
    }
    printf("\n# sources cited above\n");
    for (size_t i = 0; i < ns; i++) {
        printf("  %-16s ", src[i].abbrev);
        eeh_cli_wrap(stdout, src[i].meaning, 19, 19, width);
    }
    if (fflush(stdout) != 0) {
        fprintf(stderr, "eeh: cannot write to stdout\n");
        return EEH_EXIT_RUNTIME;
    }
    return EEH_EXIT_OK;
}
