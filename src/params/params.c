/* params.c: defaults, parsing, range checks and formatting, all driven by
 * the registry in registry.c. Nothing here knows what a parameter means. */
#include <errno.h>
#include <float.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "eeh/params.h"

static void *field(eeh_params *p, const eeh_param_info *in) { return (char *)p + in->offset; }
static const void *cfield(const eeh_params *p, const eeh_param_info *in) { return (const char *)p + in->offset; }

void eeh_params_default(eeh_params *p)
{
    size_t n;
    const eeh_param_info *t = eeh_param_table(&n);
    memset(p, 0, sizeof *p);
    for (size_t i = 0; i < n; i++) {
        if (t[i].type == EEH_PT_REAL)
            *(double *)field(p, &t[i]) = t[i].def;
        else if (t[i].type == EEH_PT_INT || t[i].type == EEH_PT_ENUM)
            *(int *)field(p, &t[i]) = (int)t[i].def;
    }
}

void eeh_param_range_text(const eeh_param_info *in, char *buf, size_t n)
{
    if (in->type == EEH_PT_ENUM) {
        size_t off = (size_t)snprintf(buf, n, "one of:");
        for (int i = 0; in->names[i] && off < n; i++)
            off += (size_t)snprintf(buf + off, n - off, "%s %s", i ? "," : "", in->names[i]);
    } else if (in->type == EEH_PT_PATH) {
        snprintf(buf, n, "a file path (< %d chars)", EEH_PATH_LEN);
    } else if (in->type == EEH_PT_LIST) {
        snprintf(buf, n, "a list of up to %d values in [%.6g, %.6g], strictly ascending, separated by commas or "
                 "blanks (empty = none)", EEH_MAX_EEH, in->lo, in->hi);
    } else if (in->type == EEH_PT_INT) {
        snprintf(buf, n, "%s%sinteger in [%.0f, %.0f]", in->names ? in->names[0] : "", in->names ? " or an " : "",
                 in->lo, in->hi);
    } else {
        snprintf(buf, n, "%c%.6g, %.6g]", in->lo_open ? '(' : '[', in->lo, in->hi);
    }
}

static eeh_status range_error(const eeh_param_info *in, const char *value, eeh_error *err)
{
    char r[256];
    eeh_param_range_text(in, r, sizeof r);
    return eeh_fail(err, EEH_E_INPUT, "key '%s' = '%s': allowed %s%s%s", in->key, value, r,
                    in->unit[0] != '-' && strcmp(in->unit, "1") ? " " : "",
                    in->unit[0] != '-' && strcmp(in->unit, "1") ? in->unit : "");
}

static int in_range(const eeh_param_info *in, double v)
{
    if (!isfinite(v)) return 0;
    if (in->type == EEH_PT_INT && in->names && v == 0) return 1; /* its word ("auto") */
    if (in->lo_open ? !(v > in->lo) : !(v >= in->lo)) return 0;
    return v <= in->hi;
}

static eeh_status unknown_key(const char *key, eeh_error *err)
{
    return eeh_fail(err, EEH_E_INPUT, "unknown key '%s' (run `eeh keys` for the list)", key);
}

/* A value eeh_parse_number does not take: say which rule it breaks (in:
 * the key's entry, for inf and nan, which are out of every range). */
static eeh_status range_error(const eeh_param_info *in, const char *value, eeh_error *err);
static eeh_status not_a_number(const char *key, const char *value, const eeh_param_info *in, eeh_error *err)
{
    const char *c = value;
    while (*c == ' ' || *c == '\t' || *c == '+' || *c == '-') c++;
    if (c[0] == '0' && (c[1] == 'x' || c[1] == 'X'))
        return eeh_fail(err, EEH_E_INPUT, "key '%s' = '%s': not a number (decimal numbers only, no hexadecimal)", key,
                        value);
    errno = 0;
    char *end = NULL;
    double x = strtod(value, &end);
    while (end && end != value && (*end == ' ' || *end == '\t')) end++;
    int whole = end && end != value && *end == '\0';
    if (whole && errno == ERANGE)
        return eeh_fail(err, EEH_E_INPUT, "key '%s' = '%s': %s the range of double-precision numbers (normal magnitudes "
                        "%g to %g, or 0)", key, value, fabs(x) < 1 ? "below" : "beyond", DBL_MIN, DBL_MAX);
    if (whole && !isfinite(x) && in) return range_error(in, value, err);
    return eeh_fail(err, EEH_E_INPUT, "key '%s' = '%s': not a number", key, value);
}

/* The target's range in the alias's unit ("(0, 540] km/h"). */
static eeh_status alias_range_error(const eeh_param_alias *a, const eeh_param_info *in, const char *value,
                                    eeh_error *err)
{
    return eeh_fail(err, EEH_E_INPUT, "key '%s' = '%s': allowed %c%.6g, %.6g] %s (%s %c%.6g, %.6g] %s)", a->key, value,
                    in->lo_open ? '(' : '[', in->lo * a->per_si, in->hi * a->per_si, a->unit, in->key,
                    in->lo_open ? '(' : '[', in->lo, in->hi, in->unit);
}

/* Set an alias from its value v in its own unit. */
static eeh_status alias_set(eeh_params *p, const eeh_param_alias *a, double v, const char *text, eeh_error *err)
{
    const eeh_param_info *in = eeh_param_find(a->target);
    double si = v / a->per_si;
    if (!in || in->type != EEH_PT_REAL) return unknown_key(a->target, err); /* aliases are of real keys */
    if (!in_range(in, si)) return alias_range_error(a, in, text, err);
    *(double *)field(p, in) = si;
    return EEH_OK;
}

int eeh_parse_number(const char *text, double *v, const char **end_out)
{
    const char *c = text;
    while (*c == ' ' || *c == '\t') c++;
    const char *start = c;
    if (*c == '+' || *c == '-') c++;
    int digits = 0;
    while (*c >= '0' && *c <= '9') c++, digits++;
    if (*c == '.') {
        c++;
        while (*c >= '0' && *c <= '9') c++, digits++;
    }
    if (digits == 0) return 0;
    if (*c == 'e' || *c == 'E') {
        const char *e = c + 1;
        if (*e == '+' || *e == '-') e++;
        if (!(*e >= '0' && *e <= '9')) return 0;
        while (*e >= '0' && *e <= '9') e++;
        c = e;
    }
    /* the syntax is decimal; strtod now reads exactly [start, c) */
    char buf[128];
    if ((size_t)(c - start) >= sizeof buf) return 0;
    memcpy(buf, start, (size_t)(c - start));
    buf[c - start] = '\0';
    errno = 0;
    char *end = NULL;
    double x = strtod(buf, &end);
    if (end != buf + (c - start) || errno == ERANGE || !isfinite(x)) return 0; /* ERANGE: 1e999, 1e-400, 1e-310 */
    if (end_out) {
        *end_out = c;
    } else {
        while (*c == ' ' || *c == '\t') c++;
        if (*c != '\0') return 0;
    }
    *v = x;
    return 1;
}

int eeh_params_list_parse(const char *text, double *x, int max)
{
    int n = 0;
    const char *c = text;
    for (;;) {
        while (*c == ' ' || *c == '\t' || *c == ',') c++;
        if (*c == '\0') return n;
        const char *end = NULL;
        double v;
        if (!eeh_parse_number(c, &v, &end) || (*end && *end != ' ' && *end != '\t' && *end != ',')) return -1;
        if (n > 0 && n <= max && !(v > x[n - 1])) return -1; /* strictly ascending */
        if (n < max) x[n] = v;
        n++;
        c = end;
    }
}

/* A list key: every value in range, ascending, at most EEH_MAX_EEH; stored
 * in canonical text (shortest round-trip form, ", " between values). */
static eeh_status list_set(eeh_params *p, const eeh_param_info *in, const char *value, eeh_error *err)
{
    double x[EEH_MAX_EEH];
    int n = eeh_params_list_parse(value, x, EEH_MAX_EEH);
    if (n < 0 || n > EEH_MAX_EEH) return range_error(in, value, err);
    for (int i = 0; i < n; i++)
        if (!in_range(in, x[i])) return range_error(in, value, err);
    char buf[EEH_PATH_LEN * 2] = "";
    size_t off = 0;
    for (int i = 0; i < n; i++) {
        char num[32];
        snprintf(num, sizeof num, "%.15g", x[i]);
        if (strtod(num, NULL) != x[i]) snprintf(num, sizeof num, "%.17g", x[i]);
        off += (size_t)snprintf(buf + off, sizeof buf - off, "%s%s", i ? ", " : "", num);
    }
    if (off >= EEH_PATH_LEN) return range_error(in, value, err);
    memcpy(field(p, in), buf, off + 1);
    return EEH_OK;
}

int eeh_params_eeh_offsets(const eeh_params *p, double x[EEH_MAX_EEH])
{
    int n = p->eeh_positions[0] ? eeh_params_list_parse(p->eeh_positions, x, EEH_MAX_EEH) : 0;
    if (n > 0 && n <= EEH_MAX_EEH) return n;
    n = p->eeh_count < 1 ? 1 : p->eeh_count > EEH_MAX_EEH ? EEH_MAX_EEH : p->eeh_count;
    double d = p->eeh_pitch > 0 ? p->eeh_pitch : p->spacing;
    for (int i = 0; i < n; i++) x[i] = i * d;
    return n;
}

eeh_status eeh_params_set(eeh_params *p, const char *key, const char *value, eeh_error *err)
{
    const eeh_param_alias *al = eeh_param_alias_find(key);
    if (al) {
        while (*value == ' ' || *value == '\t') value++;
        double v;
        if (!eeh_parse_number(value, &v, NULL)) return not_a_number(key, value, NULL, err);
        return alias_set(p, al, v, value, err);
    }
    const eeh_param_info *in = eeh_param_find(key);
    if (!in) return unknown_key(key, err);
    while (*value == ' ' || *value == '\t') value++;
    if (in->type == EEH_PT_PATH) {
        if (strlen(value) >= EEH_PATH_LEN) return range_error(in, value, err);
        snprintf((char *)field(p, in), EEH_PATH_LEN, "%s", value);
        return EEH_OK;
    }
    if (in->type == EEH_PT_LIST) return list_set(p, in, value, err);
    if (in->type == EEH_PT_ENUM) {
        for (int i = 0; in->names[i]; i++)
            if (strcmp(in->names[i], value) == 0) {
                *(int *)field(p, in) = i;
                return EEH_OK;
            }
        return range_error(in, value, err);
    }
    if (in->type == EEH_PT_INT && in->names && strcmp(value, in->names[0]) == 0) {
        *(int *)field(p, in) = 0;
        return EEH_OK;
    }
    double v;
    if (!eeh_parse_number(value, &v, NULL)) return not_a_number(key, value, in, err);
    if (in->type == EEH_PT_INT && (v != floor(v)))
        return eeh_fail(err, EEH_E_INPUT, "key '%s' = '%s': not an integer", key, value);
    if (!in_range(in, v)) return range_error(in, value, err);
    if (in->type == EEH_PT_INT)
        *(int *)field(p, in) = (int)v;
    else
        *(double *)field(p, in) = v;
    return EEH_OK;
}

eeh_status eeh_params_set_number(eeh_params *p, const char *key, double v, eeh_error *err)
{
    char txt[64];
    snprintf(txt, sizeof txt, "%.17g", v);
    const eeh_param_alias *al = eeh_param_alias_find(key);
    if (al) return alias_set(p, al, v, txt, err);
    const eeh_param_info *in = eeh_param_find(key);
    if (!in) return unknown_key(key, err);
    if (in->type == EEH_PT_PATH || in->type == EEH_PT_LIST)
        return eeh_fail(err, EEH_E_INPUT, "key '%s' is a %s, not a number", key,
                        in->type == EEH_PT_PATH ? "path" : "list");
    if (in->type != EEH_PT_REAL) v = nearbyint(v);
    if (!in_range(in, v)) return range_error(in, txt, err);
    if (in->type == EEH_PT_REAL)
        *(double *)field(p, in) = v;
    else
        *(int *)field(p, in) = (int)v;
    return EEH_OK;
}

eeh_status eeh_params_get_number(const eeh_params *p, const char *key, double *v, eeh_error *err)
{
    const eeh_param_info *in = eeh_param_find(key);
    if (!in) return unknown_key(key, err);
    if (in->type == EEH_PT_PATH || in->type == EEH_PT_LIST)
        return eeh_fail(err, EEH_E_INPUT, "key '%s' is a %s, not a number", key,
                        in->type == EEH_PT_PATH ? "path" : "list");
    *v = in->type == EEH_PT_REAL ? *(const double *)cfield(p, in) : (double)*(const int *)cfield(p, in);
    const eeh_param_alias *al = eeh_param_alias_find(key);
    if (al) *v *= al->per_si;
    return EEH_OK;
}

void eeh_params_format(const eeh_params *p, const eeh_param_info *in, char *buf, size_t n)
{
    switch (in->type) {
    case EEH_PT_REAL: snprintf(buf, n, "%.10g", *(const double *)cfield(p, in)); break;
    case EEH_PT_INT:
        if (in->names && *(const int *)cfield(p, in) == 0) snprintf(buf, n, "%s", in->names[0]);
        else snprintf(buf, n, "%d", *(const int *)cfield(p, in));
        break;
    case EEH_PT_ENUM: snprintf(buf, n, "%s", in->names[*(const int *)cfield(p, in)]); break;
    case EEH_PT_PATH:
    case EEH_PT_LIST: snprintf(buf, n, "%s", (const char *)cfield(p, in)); break;
    }
}

eeh_status eeh_params_check(const eeh_params *p, eeh_error *err)
{
    if (p->obs_offset >= p->spacing)
        return eeh_fail(err, EEH_E_INPUT, "key 'observe.offset' = %g: allowed [0, track.spacing = %g) m",
                        p->obs_offset, p->spacing);
    if (p->irr_lambda_min >= p->irr_lambda_max)
        return eeh_fail(err, EEH_E_INPUT,
                        "key 'irregularity.lambda_min' = %g: allowed below irregularity.lambda_max = %g m",
                        p->irr_lambda_min, p->irr_lambda_max);
    if (p->irr_kind == EEH_IRR_CSV && p->irr_file[0] == '\0')
        return eeh_fail(err, EEH_E_INPUT, "key 'irregularity.file': required when irregularity.kind = csv");
    if (p->half_axle_spacing >= p->half_bogie_spacing)
        return eeh_fail(err, EEH_E_INPUT, "key 'vehicle.lt' = %g: allowed below vehicle.lc = %g m",
                        p->half_axle_spacing, p->half_bogie_spacing);
    if (p->cars > 1 && p->vehicle_kind == EEH_VEH_WHEELSET)
        return eeh_fail(err, EEH_E_INPUT, "key 'vehicle.cars' = %d: allowed 1 with vehicle.kind = wheelset", p->cars);
    if (p->cars > 1 && !(p->car_length > 2 * (p->half_bogie_spacing + p->half_axle_spacing)))
        return eeh_fail(err, EEH_E_INPUT,
                        "key 'vehicle.car_length' = %g: allowed above 2 vehicle.lc + 2 vehicle.lt = %g m (the car's "
                        "first-to-last axle distance) when vehicle.cars > 1",
                        p->car_length, 2 * (p->half_bogie_spacing + p->half_axle_spacing));
    if (p->stroke_limit > 0 && p->mount == EEH_MOUNT_LEVER && p->run_kind == EEH_RUN_TRACK) {
        if (p->integrator != EEH_INT_NEWMARK)
            return eeh_fail(err, EEH_E_INPUT,
                            "key 'harvester.stroke_limit' = %g: end stops need solver.integrator = newmark (CVODE "
                            "does not model them)", p->stroke_limit);
        if (!(p->stop_k > 0))
            return eeh_fail(err, EEH_E_INPUT,
                            "key 'harvester.stop_k' = %g: allowed (0, 1e12] N/m with harvester.stroke_limit > 0",
                            p->stop_k);
    }
    if (p->circuit == EEH_CIRCUIT_BRIDGE && p->mount == EEH_MOUNT_LEVER && p->run_kind == EEH_RUN_TRACK) {
        if (!(p->Bl > 0) || !(p->inductance > 0))
            return eeh_fail(err, EEH_E_INPUT,
                            "key 'harvester.circuit' = bridge: needs harvester.Bl > 0 N/A and harvester.L > 0 H (the "
                            "coil current is a state; given Bl = %g, L = %g)", p->Bl, p->inductance);
        if (p->integrator != EEH_INT_NEWMARK)
            return eeh_fail(err, EEH_E_INPUT,
                            "key 'harvester.circuit' = bridge: needs solver.integrator = newmark (CVODE does not "
                            "model the diodes)");
    }
    if (p->Bl > 0 && !(p->R_internal + p->R_load > 0))
        return eeh_fail(err, EEH_E_INPUT, "key 'harvester.R_load': R_internal + R_load must be > 0 ohm");
    if (p->eeh_positions[0]) {
        double x[EEH_MAX_EEH];
        int n = eeh_params_list_parse(p->eeh_positions, x, EEH_MAX_EEH);
        if (n > 0 && x[0] != 0.0)
            return eeh_fail(err, EEH_E_INPUT,
                            "key 'eeh.positions' = '%s': the first position must be 0 (the observation point, "
                            "where the first harvester sits)", p->eeh_positions);
        if (p->eeh_count != 1 && p->eeh_count != n)
            return eeh_fail(err, EEH_E_INPUT,
                            "key 'eeh.count' = %d: with eeh.positions (%d values) allowed 1 or %d (the positions "
                            "give the count)", p->eeh_count, n, n);
    }
    return eeh_params_check_places(p, err);
}

double eeh_params_min_gap(const eeh_params *p)
{
    return p->spacing / (100.0 * (p->elements_per_bay > 0 ? p->elements_per_bay : 1));
}

eeh_status eeh_params_check_places(const eeh_params *p, eeh_error *err)
{
    double x[EEH_MAX_EEH];
    int ne = eeh_params_eeh_offsets(p, x);
    if (ne < 2) return EEH_OK; /* the observation point alone: observe.offset's own range */
    /* lim: the gap less a rounding allowance (fmod of 0.3 + 0.3015 is not 0.0015 exactly) */
    const double s = p->spacing, gap = eeh_params_min_gap(p), same = 1e-9 * s, lim = gap * (1 - 1e-9);
    const char *key = p->eeh_positions[0] ? "eeh.positions" : "eeh.pitch";
    char val[EEH_PATH_LEN + 8];
    if (p->eeh_positions[0]) snprintf(val, sizeof val, "'%s'", p->eeh_positions);
    else snprintf(val, sizeof val, "%g", p->eeh_pitch > 0 ? p->eeh_pitch : s);
    /* two harvesters closer than the gap (1e-300 m apart: one place, energy per metre 1e300) */
    for (int e = 1; e < ne; e++)
        if (!(x[e] - x[e - 1] >= lim))
            return eeh_fail(err, EEH_E_INPUT,
                            "key '%s' = %s: harvesters %d and %d are %g m apart: allowed at least the minimum gap %g m "
                            "(1 %% of a rail element, track.spacing / track.elements_per_bay / 100)",
                            key, val, e, e + 1, x[e] - x[e - 1], gap);
    /* The rail mesh repeats every support bay: each harvester's place in
     * its bay is a node of every bay, beside the rail seat (the bay's
     * start) and the observation point's place (harvester 1). Two such
     * places are one node or at least the gap apart (closer nodes make
     * elements the solvers cannot handle). */
    for (int e = 0; e < ne; e++) {
        double a = fmod(p->obs_offset + x[e], s); /* place in its bay, [0, s) */
        double ds = fmin(a, s - a);               /* from the nearest seat */
        if (e > 0 && ds > same && ds < lim)
            return eeh_fail(err, EEH_E_INPUT,
                            "key '%s' = %s: harvester %d (offset %g m, observe.offset + offset = %g m) is %g m from a "
                            "rail seat (every track.spacing = %g m): allowed on the seat or at least the minimum gap "
                            "%g m from it (1 %% of a rail element, track.spacing / track.elements_per_bay / 100)",
                            key, val, e + 1, x[e], p->obs_offset + x[e], ds, s, gap);
        for (int f = 0; f < e; f++) {
            double b = fmod(p->obs_offset + x[f], s), d = fabs(a - b);
            d = fmin(d, s - d);
            if (d > same && d < lim)
                return eeh_fail(err, EEH_E_INPUT,
                                "key '%s' = %s: harvester %d (offset %g m) sits %g m from the place of harvester %d "
                                "(offset %g m) in its support bay (the rail mesh repeats every track.spacing = %g m): "
                                "allowed the same place or at least the minimum gap %g m apart (1 %% of a rail "
                                "element, track.spacing / track.elements_per_bay / 100)",
                                key, val, e + 1, x[e], d, f + 1, x[f], s, gap);
        }
    }
    return EEH_OK;
}
