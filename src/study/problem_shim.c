/* problem_shim.c: TEMPORARY minimal problem-file reader for the study code
 * until src/io/problem.c (eeh_problem_read) lands on main; then these three
 * functions become one-line calls of eeh_problem_init/read/free and this
 * reader goes away. Handles "[section]", "key = value", ';' and '#'
 * comments; model keys go through eeh_params_set, study sections into
 * pb->extra with their line numbers. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "study/internal.h"

void study_problem_init(eeh_problem *pb)
{
    memset(pb, 0, sizeof *pb);
    eeh_params_default(&pb->params);
    snprintf(pb->name, sizeof pb->name, "default");
}

void study_problem_free(eeh_problem *pb)
{
    free(pb->extra);
    pb->extra = NULL;
    pb->n_extra = pb->cap_extra = 0;
}

static char *trim(char *s)
{
    while (*s == ' ' || *s == '\t') s++;
    size_t n = strlen(s);
    while (n && (s[n - 1] == ' ' || s[n - 1] == '\t' || s[n - 1] == '\r' || s[n - 1] == '\n')) s[--n] = '\0';
    return s;
}

static int study_section(const char *s)
{
    return !strcmp(s, "study") || !strncmp(s, "variable ", 9) || !strcmp(s, "objective") ||
           !strncmp(s, "constraint ", 11) || !strcmp(s, "scan") || !strcmp(s, "pareto") || !strcmp(s, "check");
}

eeh_status study_problem_read(eeh_problem *pb, const char *path, eeh_error *err)
{
    FILE *f = fopen(path, "r");
    if (!f) return eeh_fail(err, EEH_E_IO, "%s: cannot open", path);
    snprintf(pb->path, sizeof pb->path, "%s", path);
    const char *base = strrchr(path, '/');
    base = base ? base + 1 : path;
    snprintf(pb->name, sizeof pb->name, "%s", base);
    char *dot = strrchr(pb->name, '.');
    if (dot && dot != pb->name) *dot = '\0';
    char line[1024], section[96] = "";
    int lineno = 0;
    eeh_status st = EEH_OK;
    while (fgets(line, sizeof line, f)) {
        lineno++;
        char *s = trim(line);
        char *c = strpbrk(s, ";#");
        if (c) *c = '\0', s = trim(s);
        if (!*s) continue;
        if (*s == '[') {
            char *e = strchr(s, ']');
            if (!e) { st = eeh_fail(err, EEH_E_INPUT, "%s:%d: unterminated section header", path, lineno); break; }
            *e = '\0';
            snprintf(section, sizeof section, "%s", trim(s + 1));
            continue;
        }
        char *eq = strchr(s, '=');
        if (!eq) { st = eeh_fail(err, EEH_E_INPUT, "%s:%d: expected key = value", path, lineno); break; }
        *eq = '\0';
        char *k = trim(s), *v = trim(eq + 1);
        if (study_section(section)) {
            if (pb->n_extra == pb->cap_extra) {
                size_t cap = pb->cap_extra ? 2 * pb->cap_extra : 16;
                eeh_problem_entry *n = realloc(pb->extra, cap * sizeof *n);
                if (!n) { st = eeh_fail(err, EEH_E_NOMEM, "out of memory"); break; }
                pb->extra = n, pb->cap_extra = cap;
            }
            eeh_problem_entry *en = &pb->extra[pb->n_extra++];
            snprintf(en->section, sizeof en->section, "%s", section);
            snprintf(en->key, sizeof en->key, "%s", k);
            snprintf(en->value, sizeof en->value, "%s", v);
            en->line = lineno;
        } else {
            char key[200];
            snprintf(key, sizeof key, "%s.%s", section, k);
            if ((st = eeh_params_set(&pb->params, key, v, err))) {
                eeh_error_prefix(err, "%s:%d: ", path, lineno);
                break;
            }
        }
    }
    fclose(f);
    if (st == EEH_OK && (st = eeh_params_check(&pb->params, err))) eeh_error_prefix(err, "%s: ", path);
    return st;
}
