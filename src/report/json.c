/* json.c: the summary document of a run, as a jansson value. Pure: no file
 * system; the caller writes it (atomically). */
#include <errno.h>
#include <math.h>
#include <stddef.h>
#include <string.h>

#include "eeh/api.h"
#include "eeh/problem.h"
#include "eeh/report.h"
#include "report/json.h"

json_t *eeh_json_number(double v) { return isfinite(v) ? json_real(v) : json_null(); }

json_t *eeh_params_json(const eeh_params *p)
{
    size_t n;
    const eeh_param_info *t = eeh_param_table(&n);
    json_t *o = json_object();
    if (!o) return NULL;
    for (size_t i = 0; i < n; i++) {
        const void *f = (const char *)p + t[i].offset;
        json_t *v = NULL;
        char buf[EEH_PATH_LEN + 16];
        switch (t[i].type) {
        case EEH_PT_REAL: v = eeh_json_number(*(const double *)f); break;
        case EEH_PT_INT:
            if (t[i].names && *(const int *)f == 0) v = json_string(t[i].names[0]); /* "auto" */
            else v = json_integer(*(const int *)f);
            break;
        case EEH_PT_ENUM:
        case EEH_PT_PATH:
        case EEH_PT_LIST:
            eeh_params_format(p, &t[i], buf, sizeof buf);
            v = json_string(buf);
            break;
        }
        if (!v || json_object_set_new(o, t[i].key, v)) {
            json_decref(o);
            return NULL;
        }
    }
    return o;
}

int eeh_json_header(json_t *doc, const eeh_report_info *info)
{
    const char *problem = info && info->problem ? info->problem : "default";
    const char *path = info && info->path ? info->path : "";
    int bad = json_object_set_new(doc, "tool", json_string("eeh")) != 0;
    bad |= json_object_set_new(doc, "version", json_string(eeh_version())) != 0;
    bad |= json_object_set_new(doc, "problem", json_string(problem)) != 0;
    bad |= json_object_set_new(doc, "problem_file", path[0] ? json_string(path) : json_null()) != 0;
    return bad ? -1 : 0;
}

/* Per-item figures: {"name": [v_0, ... v_{n-1}], ...} and their units
 * (*units), or NULL for n <= 0. */
typedef struct item_field {
    const char *name, *unit;
    size_t off; /* offsetof(eeh_summary, array) */
} item_field;

static json_t *items_json(const eeh_summary *s, const item_field *f, size_t nf, int n, json_t **units)
{
    *units = NULL;
    if (n <= 0) return NULL;
    json_t *o = json_object(), *u = json_object();
    int bad = !o || !u;
    for (size_t i = 0; i < nf && !bad; i++) {
        const double *v = (const double *)(const void *)((const char *)s + f[i].off);
        json_t *a = json_array();
        bad |= !a;
        for (int k = 0; k < n && !bad; k++) bad |= json_array_append_new(a, eeh_json_number(v[k])) != 0;
        bad |= json_object_set_new(o, f[i].name, a) != 0;
        bad |= json_object_set_new(u, f[i].name, json_string(f[i].unit)) != 0;
    }
    if (bad) {
        json_decref(o);
        json_decref(u);
        return NULL;
    }
    *units = u;
    return o;
}

/* per harvester of the array (k = 0 at the observation point), NULL without an EEH */
static const item_field eeh_fields[] = {
    {"x", "m", offsetof(eeh_summary, eeh_x)},
    {"power_mean", "W", offsetof(eeh_summary, eeh_power_mean)},
    {"energy", "J", offsetof(eeh_summary, eeh_energy)},
    {"paf", "1", offsetof(eeh_summary, eeh_paf)},
    {"stroke", "m", offsetof(eeh_summary, eeh_stroke)},
    {"tip_vel_rms", "m/s", offsetof(eeh_summary, eeh_tip_vel_rms)},
    {"ref_vel_rms", "m/s", offsetof(eeh_summary, eeh_ref_vel_rms)},
    {"force_max_at", "N", offsetof(eeh_summary, eeh_force_max_at)},
    {"noeeh_force_max_at", "N", offsetof(eeh_summary, eeh_noeeh_force_max_at)},
    {"force_increase_at", "1", offsetof(eeh_summary, eeh_force_increase_at)},
};
/* per car of a train (c = 0 the lead car), only for vehicle.cars > 1 */
static const item_field car_fields[] = {
    {"force_max_at_eeh", "N", offsetof(eeh_summary, car_force_max_at_eeh)},
    {"force_min_at_eeh", "N", offsetof(eeh_summary, car_force_min_at_eeh)},
    {"noeeh_force_max_at_eeh", "N", offsetof(eeh_summary, car_noeeh_force_max_at_eeh)},
    {"force_increase_at_eeh", "1", offsetof(eeh_summary, car_force_increase_at_eeh)},
};

json_t *eeh_summary_json(const eeh_params *p, const eeh_summary *s, const eeh_report_info *info)
{
    size_t n;
    const eeh_summary_info *t = eeh_summary_table(&n);
    const eeh_param_info *integ = eeh_param_find("solver.integrator");
    char integrator[64] = "";
    if (integ) eeh_params_format(p, integ, integrator, sizeof integrator);

    json_t *summary = json_object(), *units = json_object();
    json_t *doc = json_object();
    int bad = !summary || !units || !doc;
    for (size_t i = 0; i < n && !bad; i++) {
        double v = *(const double *)((const char *)s + t[i].offset);
        bad |= json_object_set_new(summary, t[i].name, eeh_json_number(v)) != 0;
        bad |= json_object_set_new(units, t[i].name, json_string(t[i].unit)) != 0;
    }
    if (!bad) {
        bad |= eeh_json_header(doc, info) != 0;
        bad |= json_object_set_new(doc, "integrator", json_string(integrator)) != 0;
        bad |= json_object_set_new(doc, "window",
                                   json_pack("[oo]", eeh_json_number(s->window_start), eeh_json_number(s->window_end))) != 0;
        char w[8][EEH_WARNING_LEN];
        size_t nw = eeh_summary_warnings(s, w, 8);
        json_t *wa = json_array();
        bad |= !wa;
        for (size_t i = 0; i < nw && i < 8 && !bad; i++) bad |= json_array_append_new(wa, json_string(w[i])) != 0;
        bad |= json_object_set_new(doc, "valid", json_boolean(eeh_summary_valid(s))) != 0;
        bad |= json_object_set_new(doc, "warnings", wa) != 0;
        if (info && info->estimate) bad |= json_object_set_new(doc, "estimate", json_string(info->estimate)) != 0;
        bad |= json_object_set(doc, "summary", summary) != 0;
        bad |= json_object_set(doc, "units", units) != 0;
        /* per harvester of the array (k = 0 at the observation point) */
        json_t *au = NULL, *arr = items_json(s, eeh_fields, sizeof eeh_fields / sizeof eeh_fields[0], s->n_eeh, &au);
        if (arr) {
            bad |= json_object_set_new(doc, "eeh", arr) != 0;
            bad |= json_object_set_new(doc, "eeh_units", au) != 0;
        }
        /* per car of a train (c = 0 the lead car) */
        json_t *cu = NULL, *cars = s->n_cars > 1 ? items_json(s, car_fields, sizeof car_fields / sizeof car_fields[0],
                                                               s->n_cars, &cu)
                                                 : NULL;
        if (cars) {
            bad |= json_object_set_new(doc, "cars", cars) != 0;
            bad |= json_object_set_new(doc, "cars_units", cu) != 0;
        }
        bad |= json_object_set_new(doc, "params", eeh_params_json(p)) != 0;
    }
    json_decref(summary);
    json_decref(units);
    if (bad) {
        json_decref(doc);
        return NULL;
    }
    return doc;
}

static int dump_cb(const char *buf, size_t size, void *data)
{
    return fwrite(buf, 1, size, (FILE *)data) == size ? 0 : -1;
}

eeh_status eeh_json_write(FILE *fp, const json_t *j, eeh_error *err)
{
    errno = 0;
    if (json_dump_callback(j, dump_cb, fp, EEH_JSON_FLAGS) != 0 || fputc('\n', fp) == EOF)
        return eeh_fail(err, EEH_E_IO, "cannot write JSON: %s", strerror(errno ? errno : EIO));
    return EEH_OK;
}

static const char *type_name(eeh_param_type t)
{
    switch (t) {
    case EEH_PT_REAL: return "real";
    case EEH_PT_INT: return "integer";
    case EEH_PT_ENUM: return "enum";
    case EEH_PT_PATH: return "path";
    case EEH_PT_LIST: return "list";
    }
    return "?";
}

json_t *eeh_keys_doc(void)
{
    size_t n;
    const eeh_param_info *t = eeh_param_table(&n);
    eeh_params defaults;
    eeh_params_default(&defaults);
    const eeh_params *def = &defaults;
    json_t *arr = json_array();
    if (!arr) return NULL;
    for (size_t i = 0; i < n; i++) {
        char buf[EEH_PATH_LEN + 16], range[512];
        eeh_params_format(def, &t[i], buf, sizeof buf);
        eeh_param_range_text(&t[i], range, sizeof range);
        json_t *o = json_object();
        if (!o || json_array_append_new(arr, o)) {
            json_decref(arr);
            return NULL;
        }
        json_object_set_new(o, "key", json_string(t[i].key));
        json_object_set_new(o, "type", json_string(type_name(t[i].type)));
        json_object_set_new(o, "unit", json_string(t[i].unit));
        if (t[i].type == EEH_PT_REAL) json_object_set_new(o, "default", eeh_json_number(t[i].def));
        else if (t[i].type == EEH_PT_INT && !(t[i].names && t[i].def == 0))
            json_object_set_new(o, "default", json_integer((json_int_t)t[i].def));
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
        /* its aliases (another name and unit; accepted wherever the key is) */
        size_t na;
        const eeh_param_alias *al = eeh_param_aliases(&na);
        json_t *aa = NULL;
        for (size_t k = 0; k < na; k++) {
            if (strcmp(al[k].target, t[i].key)) continue;
            if (!aa) json_object_set_new(o, "aliases", aa = json_array());
            json_t *a = json_object();
            json_object_set_new(a, "key", json_string(al[k].key));
            json_object_set_new(a, "unit", json_string(al[k].unit));
            json_object_set_new(a, "per_si", json_real(al[k].per_si));
            json_object_set_new(a, "doc", json_string(al[k].doc));
            json_array_append_new(aa, a);
        }
    }
    return arr;
}

json_t *eeh_figures_doc(void)
{
    size_t n;
    const eeh_summary_info *t = eeh_summary_table(&n);
    json_t *arr = json_array();
    int bad = !arr;
    for (size_t i = 0; i < n && !bad; i++)
        bad |= json_array_append_new(arr, json_pack("{ssssss}", "name", t[i].name, "unit", t[i].unit, "doc",
                                                      t[i].doc)) != 0;
    if (bad) {
        json_decref(arr);
        return NULL;
    }
    return arr;
}

typedef struct problems_ctx {
    json_t *arr;
    int bad;
} problems_ctx;

static void problems_one(void *user, const char *name, const char *path, const char *about)
{
    problems_ctx *c = user;
    c->bad |= json_array_append_new(c->arr, json_pack("{ssssss}", "name", name, "path", path, "about", about)) != 0;
}

json_t *eeh_problems_doc(void)
{
    problems_ctx c = {json_array(), 0};
    eeh_error err;
    if (!c.arr || eeh_problem_list(problems_one, &c, &err) != EEH_OK || c.bad) {
        json_decref(c.arr);
        return NULL;
    }
    return c.arr;
}
