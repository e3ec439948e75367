/* labels.c: words and units for plots and reports, from the ONE place that
 * names each quantity: the parameter registry (eeh/params.h) and the table
 * of summary figures (eeh/sim.h). A label is the first clause of the doc
 * ("lever bending stiffness E_l I_l") and the unit written as a reader
 * writes it ("N·m²", "m/s²"; "[–]" for a dimensionless ratio); no raw keys, no "m^2". */
#include <string.h>

#include "eeh/report.h"

/* "^2" -> "²", "^3" -> "³", "^-1" -> "⁻¹", a space between units -> "·". */
void eeh_unit_pretty(const char *unit, char *buf, size_t n)
{
    if (!n) return;
    size_t o = 0;
    buf[0] = '\0';
    if (!unit) return;
    for (const char *u = unit; *u && o + 4 < n; u++) {
        const char *rep = NULL;
        size_t skip = 0;
        if (u[0] == '^' && u[1] == '2') rep = "\xc2\xb2", skip = 1;
        else if (u[0] == '^' && u[1] == '3') rep = "\xc2\xb3", skip = 1;
        else if (u[0] == '^' && u[1] == '-' && u[2] == '1') rep = "\xe2\x81\xbb\xc2\xb9", skip = 2;
        else if (u[0] == ' ' && u[1] && u[1] != '(' && u > unit && u[-1] != ')') rep = "\xc2\xb7";
        if (rep) {
            size_t k = strlen(rep);
            if (o + k >= n) break;
            memcpy(buf + o, rep, k);
            o += k;
            u += skip;
        } else {
            buf[o++] = *u;
        }
    }
    buf[o] = '\0';
}

/* The first clause of a doc: up to " (", ", ", "; " or ": ". */
static size_t clause(const char *doc)
{
    size_t n = strlen(doc);
    static const char *const stops[] = {" (", ", ", "; ", ": "};
    for (size_t k = 0; k < sizeof stops / sizeof stops[0]; k++) {
        const char *p = strstr(doc, stops[k]);
        if (p && (size_t)(p - doc) < n) n = (size_t)(p - doc);
    }
    return n;
}

static void label(const char *doc, const char *unit, const char *fallback, char *buf, size_t n)
{
    char u[64];
    eeh_unit_pretty(unit, u, sizeof u);
    int dimless = !unit || !strcmp(unit, "1") || !strcmp(unit, "-") || !unit[0];
    if (!doc || !doc[0]) doc = fallback;
    int w = (int)clause(doc);
    if (dimless) snprintf(buf, n, "%.*s [\xe2\x80\x93]", w, doc); /* [–]: a ratio, said so on its axis */
    else snprintf(buf, n, "%.*s [%s]", w, doc, u);
}

void eeh_label_key(const char *key, char *buf, size_t n)
{
    const eeh_param_alias *al = eeh_param_alias_find(key);
    if (al) {
        label(al->doc, al->unit, key, buf, n);
        return;
    }
    const eeh_param_info *in = eeh_param_find(key);
    label(in ? in->doc : key, in ? in->unit : NULL, key, buf, n);
}

void eeh_label_figure(const char *figure, char *buf, size_t n)
{
    size_t nf;
    const eeh_summary_info *t = eeh_summary_table(&nf);
    for (size_t i = 0; i < nf; i++)
        if (!strcmp(t[i].name, figure)) {
            label(t[i].doc, t[i].unit, figure, buf, n);
            return;
        }
    label(figure, NULL, figure, buf, n);
}
