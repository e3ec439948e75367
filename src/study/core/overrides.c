/* overrides.c: `set = KEY=VALUE, ...` lists of [target] and [scenario]
 * sections (study/core/overrides.h). */
#include <stdarg.h>
#include <stdio.h>
#include <string.h>

#include "study/core/overrides.h"

static eeh_status bad(const char *file, const eeh_problem_entry *en, const char *text, eeh_error *err,
                      const char *fmt, ...) __attribute__((format(printf, 5, 6)));
static eeh_status bad(const char *file, const eeh_problem_entry *en, const char *text, eeh_error *err,
                      const char *fmt, ...)
{
    char what[320];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(what, sizeof what, fmt, ap);
    va_end(ap);
    if (en)
        return eeh_fail(err, EEH_E_INPUT, "%s:%d: [%s] %s = '%s': %s", file, en->line, en->section, en->key, text,
                        what);
    return eeh_fail(err, EEH_E_INPUT, "%s: set = '%s': %s", file, text, what);
}

/* Copy [b, e) into out with surrounding blanks removed; 0 if it does not fit. */
static int trimmed(const char *b, const char *e, char *out, size_t n)
{
    while (b < e && (*b == ' ' || *b == '\t')) b++;
    while (e > b && (e[-1] == ' ' || e[-1] == '\t')) e--;
    if ((size_t)(e - b) >= n) return 0;
    memcpy(out, b, (size_t)(e - b));
    out[e - b] = '\0';
    return 1;
}

eeh_status study_overrides_parse(study_overrides *ov, const char *file, const eeh_problem_entry *en,
                                 const char *text, const eeh_params *base, eeh_error *err)
{
    study_overrides o;
    memset(&o, 0, sizeof o);
    const char *p = text;
    int after_comma = 0;
    for (;;) {
        const char *comma = strchr(p, ',');
        const char *end = comma ? comma : p + strlen(p);
        char item[STUDY_OVERRIDE_KEY_LEN + STUDY_OVERRIDE_VALUE_LEN + 2];
        if (!trimmed(p, end, item, sizeof item)) return bad(file, en, text, err, "assignment too long");
        if (item[0] == '\0') {
            if (comma || after_comma) return bad(file, en, text, err, "empty assignment (expected KEY=VALUE, KEY=VALUE)");
            break;
        }
        const char *eq = strchr(item, '=');
        if (!eq) return bad(file, en, text, err, "'%s' is not KEY=VALUE", item);
        if (o.n == STUDY_MAX_OVERRIDES)
            return bad(file, en, text, err, "more than %d assignments", STUDY_MAX_OVERRIDES);
        char *k = o.key[o.n], *v = o.value[o.n];
        if (!trimmed(item, eq, k, STUDY_OVERRIDE_KEY_LEN) || k[0] == '\0')
            return bad(file, en, text, err, "'%s': bad key", item);
        if (!trimmed(eq + 1, item + strlen(item), v, STUDY_OVERRIDE_VALUE_LEN) || v[0] == '\0')
            return bad(file, en, text, err, "'%s': missing or too long value", item);
        if (!eeh_param_find(k))
            return bad(file, en, text, err, "unknown key '%s' (the keys are listed by `eeh keys`)", k);
        if (study_overrides_has(&o, k)) return bad(file, en, text, err, "key '%s' given twice", k);
        o.n++;
        if (!comma) break;
        p = comma + 1;
        after_comma = 1;
    }
    /* Values: apply to a copy of base, so every range and cross-key rule of
     * the registry is the one a problem file gets. */
    eeh_params q = *base;
    eeh_error e2 = {0};
    for (size_t i = 0; i < o.n; i++)
        if (eeh_params_set(&q, o.key[i], o.value[i], &e2) != EEH_OK)
            return bad(file, en, text, err, "%s", e2.msg);
    if (eeh_params_check(&q, &e2) != EEH_OK) return bad(file, en, text, err, "%s", e2.msg);
    *ov = o;
    return EEH_OK;
}

eeh_status study_overrides_apply(const study_overrides *ov, eeh_params *p, eeh_error *err)
{
    for (size_t i = 0; i < ov->n; i++) {
        eeh_status s = eeh_params_set(p, ov->key[i], ov->value[i], err);
        if (s) return s;
    }
    return EEH_OK;
}

int study_overrides_has(const study_overrides *ov, const char *key)
{
    for (size_t i = 0; i < ov->n; i++)
        if (strcmp(ov->key[i], key) == 0 || eeh_param_same(ov->key[i], key)) return 1;
    return 0;
}

void study_overrides_format(const study_overrides *ov, char *buf, size_t n)
{
    if (n == 0) return;
    buf[0] = '\0';
    size_t used = 0;
    for (size_t i = 0; i < ov->n && used + 1 < n; i++) {
        int w = snprintf(buf + used, n - used, "%s%s=%s", i ? ", " : "", ov->key[i], ov->value[i]);
        if (w < 0) break;
        used += (size_t)w;
        if (used >= n) used = n - 1;
    }
}
