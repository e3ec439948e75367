/* cmd_keys.c: `eeh keys` — the parameter reference, straight from the
 * registry. */
#include <jansson.h>
#include <string.h>

#include "cli/cli.h"
#include "eeh/params.h"
#include "eeh/report.h"

const char eeh_usage_keys[] =
    "usage: eeh keys [--json]\n\n"
    "Lists every model parameter as it is written in a problem file: the\n"
    "section, the key, its default, its SI unit, the allowed values and its\n"
    "meaning (with the source of the default). `--set SECTION.KEY=VALUE`\n"
    "uses the same keys.\n\n"
    "  --json   print the table as a JSON array instead\n";

static const char *type_name(eeh_param_type t)
{
    switch (t) {
    case EEH_PT_REAL: return "real";
    case EEH_PT_INT: return "integer";
    case EEH_PT_ENUM: return "enum";
    case EEH_PT_PATH: return "path";
    }
    return "?";
}

static int keys_json(const eeh_param_info *t, size_t n, const eeh_params *def)
{
    json_t *arr = json_array();
    for (size_t i = 0; i < n; i++) {
        char buf[EEH_PATH_LEN + 16], range[512];
        eeh_params_format(def, &t[i], buf, sizeof buf);
        eeh_param_range_text(&t[i], range, sizeof range);
        json_t *o = json_object();
        json_object_set_new(o, "key", json_string(t[i].key));
        json_object_set_new(o, "type", json_string(type_name(t[i].type)));
        json_object_set_new(o, "unit", json_string(t[i].unit));
        if (t[i].type == EEH_PT_REAL) json_object_set_new(o, "default", eeh_json_number(t[i].def));
        else if (t[i].type == EEH_PT_INT) json_object_set_new(o, "default", json_integer((json_int_t)t[i].def));
        else json_object_set_new(o, "default", json_string(buf));
        json_object_set_new(o, "allowed", json_string(range));
        if (t[i].type == EEH_PT_REAL || t[i].type == EEH_PT_INT) {
            json_object_set_new(o, "min", eeh_json_number(t[i].lo));
            json_object_set_new(o, "max", eeh_json_number(t[i].hi));
            json_object_set_new(o, "min_excluded", json_boolean(t[i].lo_open));
        }
        if (t[i].names) {
            json_t *v = json_array();
            for (int k = 0; t[i].names[k]; k++) json_array_append_new(v, json_string(t[i].names[k]));
            json_object_set_new(o, "values", v);
        }
        json_object_set_new(o, "doc", json_string(t[i].doc));
        json_array_append_new(arr, o);
    }
    eeh_error err = {0};
    eeh_status st = eeh_json_write(stdout, arr, &err);
    json_decref(arr);
    if (st == EEH_OK && fflush(stdout) != 0) st = eeh_fail(&err, EEH_E_IO, "cannot write to stdout");
    return st ? eeh_cli_error(&err) : EEH_EXIT_OK;
}

int eeh_cmd_keys(int argc, char **argv)
{
    int json = 0;
    for (int i = 1; i < argc; i++) {
        if (eeh_cli_flag(argv[i], "--json")) json = 1;
        else return eeh_cli_usage_error("keys", "unexpected argument '%s'", argv[i]);
    }
    size_t n;
    const eeh_param_info *t = eeh_param_table(&n);
    eeh_params def;
    eeh_params_default(&def);
    if (json) return keys_json(t, n, &def);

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
    printf("# every model parameter: [section] then  key = default  unit  allowed values\n"
           "# (units SI; '1' = dimensionless, '-' = a name or a path; --set SECTION.KEY=VALUE)\n");
    const char *prev = "";
    size_t prev_len = 0;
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
        printf("  %-*s = %-*s  %-*s  allowed %s\n", wk, dot ? dot + 1 : t[i].key, wv, buf[0] ? buf : "\"\"", wu,
               t[i].unit, range);
        printf("  %*s   %s\n", wk, "", t[i].doc);
    }
    if (fflush(stdout) != 0) {
        fprintf(stderr, "eeh: cannot write to stdout\n");
        return EEH_EXIT_RUNTIME;
    }
    return EEH_EXIT_OK;
}
