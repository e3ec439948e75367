/* cmd_keys.c: `eeh keys` — the parameter reference, straight from the
 * registry. */
#include <jansson.h>
#include <math.h>
#include <string.h>

#include "cli/cli.h"
#include "eeh/params.h"
#include "eeh/report.h"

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
    size_t na;
    const eeh_param_alias *al = eeh_param_aliases(&na);
    for (size_t i = 0; i < na; i++) {
        const eeh_param_info *in = eeh_param_find(al[i].target);
        json_t *o = json_object();
        json_object_set_new(o, "key", json_string(al[i].key));
        json_object_set_new(o, "type", json_string("real"));
        json_object_set_new(o, "unit", json_string(al[i].unit));
        json_object_set_new(o, "alias_of", json_string(al[i].target));
        json_object_set_new(o, "per_si", json_real(al[i].per_si));
        json_object_set_new(o, "default", eeh_json_number(in ? in->def * al[i].per_si : NAN));
        if (in) {
            json_object_set_new(o, "min", eeh_json_number(in->lo * al[i].per_si));
            json_object_set_new(o, "max", eeh_json_number(in->hi * al[i].per_si));
            json_object_set_new(o, "min_excluded", json_boolean(in->lo_open));
        }
        json_object_set_new(o, "doc", json_string(al[i].doc));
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
    size_t na, ns;
    const eeh_param_alias *al = eeh_param_aliases(&na);
    const eeh_param_source *src = eeh_param_sources(&ns);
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
        /* its aliases: another name and unit, accepted wherever the key is */
        for (size_t a = 0; a < na; a++) {
            if (strcmp(al[a].target, t[i].key)) continue;
            const char *adot = strchr(al[a].key, '.');
            char v[64];
            snprintf(v, sizeof v, "%.10g", t[i].def * al[a].per_si);
            printf("  %-*s = %-*s  %-*s  alias of %s: sets it to value / %g %s\n", wk, adot ? adot + 1 : al[a].key, wv,
                   v, wu, al[a].unit, dot ? dot + 1 : t[i].key, al[a].per_si, t[i].unit);
            printf("  %*s   %s\n", wk, "", al[a].doc);
        }
    }
    printf("\n# sources cited above\n");
    for (size_t i = 0; i < ns; i++) printf("  %-16s %s\n", src[i].abbrev, src[i].meaning);
    if (fflush(stdout) != 0) {
        fprintf(stderr, "eeh: cannot write to stdout\n");
        return EEH_EXIT_RUNTIME;
    }
    return EEH_EXIT_OK;
}
