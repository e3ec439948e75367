/* problem_find.c: problem files found by name (`eeh optimize fig10b_ei_peak`
 * from any directory once eeh is installed).
 *
 * Lookup order (docs/problem-format.md, "Finding a problem by name"):
 *   1. the name as a path, if that file exists;
 *   2. ./problems/NAME, ./problems/NAME.ini (the source tree, or a project
 *      laid out like it);
 *   3. the installed problems: every directory of $EEH_PROBLEM_PATH
 *      (colon-separated) when it is set and not empty; otherwise
 *      DATADIR/eeh/problems of the installation this code belongs to,
 *      found from the place of the running libeeh.so or eeh binary (so a
 *      prefix moved elsewhere, or a DESTDIR staging tree, still works),
 *      then the configured CMAKE_INSTALL_FULL_DATADIR/eeh/problems.
 * In each directory NAME is tried as given, then with ".ini" appended.
 * Nothing is cached (no global state): the environment and the file system
 * are read on every call. */
#define _GNU_SOURCE /* dladdr */
#include <dirent.h>
#include <dlfcn.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "eeh/problem.h"

#ifndef EEH_PROBLEMS_INSTALL_DIR
#define EEH_PROBLEMS_INSTALL_DIR "/usr/local/share/eeh/problems"
#endif
#ifndef EEH_PROBLEMS_FROM_BINDIR
#define EEH_PROBLEMS_FROM_BINDIR "../share/eeh/problems"
#endif
#ifndef EEH_PROBLEMS_FROM_LIBDIR
#define EEH_PROBLEMS_FROM_LIBDIR "../share/eeh/problems"
#endif

static int is_file(const char *path)
{
    struct stat sb;
    return stat(path, &sb) == 0 && S_ISREG(sb.st_mode);
}

static int is_dir(const char *path)
{
    struct stat sb;
    return stat(path, &sb) == 0 && S_ISDIR(sb.st_mode);
}

/* Append dir to dirs[] unless it is empty, too long or already there. */
static void add_dir(char dirs[][EEH_PATH_LEN], size_t max, size_t *n, const char *dir, size_t len)
{
    if (*n >= max || len == 0 || len >= EEH_PATH_LEN) return;
    for (size_t i = 0; i < *n; i++)
        if (strlen(dirs[i]) == len && strncmp(dirs[i], dir, len) == 0) return;
    memcpy(dirs[*n], dir, len);
    dirs[*n][len] = '\0';
    (*n)++;
}

/* DATADIR/eeh/problems next to the object this function was loaded from:
 * libeeh.so (LIBDIR/../share/...) or the program it is linked into
 * (BINDIR/../share/...). 0 if it cannot be told. */
static int installed_dir(char *out, size_t n)
{
    char self[4096] = "";
    const char *rel = EEH_PROBLEMS_FROM_BINDIR;
    Dl_info info;
    if (dladdr((void *)installed_dir, &info) && info.dli_fname && strstr(info.dli_fname, "libeeh.so")) {
        snprintf(self, sizeof self, "%s", info.dli_fname);
        rel = EEH_PROBLEMS_FROM_LIBDIR;
    } else {
        ssize_t k = readlink("/proc/self/exe", self, sizeof self - 1);
        if (k <= 0) return 0;
        self[k] = '\0';
    }
    char *slash = strrchr(self, '/');
    if (!slash) return 0;
    *slash = '\0';
    return (size_t)snprintf(out, n, "%s/%s", self, rel) < n;
}

size_t eeh_problem_dirs(char dirs[][EEH_PATH_LEN], size_t max)
{
    size_t n = 0;
    add_dir(dirs, max, &n, "problems", strlen("problems"));
    const char *env = getenv("EEH_PROBLEM_PATH");
    if (env && env[0]) {
        for (const char *p = env; *p;) {
            size_t len = strcspn(p, ":");
            add_dir(dirs, max, &n, p, len);
            p += len;
            if (*p == ':') p++;
        }
        return n;
    }
    char here[EEH_PATH_LEN];
    if (installed_dir(here, sizeof here)) {
        char real[4096];
        /* canonical, so that the configured directory is not listed twice */
        if (realpath(here, real) && is_dir(real)) add_dir(dirs, max, &n, real, strlen(real));
    }
    add_dir(dirs, max, &n, EEH_PROBLEMS_INSTALL_DIR, strlen(EEH_PROBLEMS_INSTALL_DIR));
    return n;
}

int eeh_problem_is_name(const char *name)
{
    size_t n = strlen(name);
    return n > 0 && !strchr(name, '/') && !(n > 4 && strcmp(name + n - 4, ".ini") == 0);
}

int eeh_problem_find(const char *name, char *path, size_t n)
{
    if (!name || !name[0] || n == 0) return 0;
    if (is_file(name) || name[0] == '/') {
        if ((size_t)snprintf(path, n, "%s", name) >= n) return 0;
        return is_file(name);
    }
    char dirs[16][EEH_PATH_LEN];
    size_t nd = eeh_problem_dirs(dirs, 16);
    size_t len = strlen(name);
    int has_ini = len > 4 && strcmp(name + len - 4, ".ini") == 0;
    for (size_t i = 0; i < nd; i++) {
        for (int ext = 0; ext < (has_ini ? 1 : 2); ext++) {
            char cand[2 * EEH_PATH_LEN + 8];
            snprintf(cand, sizeof cand, "%s/%s%s", dirs[i], name, ext ? ".ini" : "");
            if (is_file(cand) && strlen(cand) < n) {
                snprintf(path, n, "%s", cand);
                return 1;
            }
        }
    }
    snprintf(path, n, "%s", name);
    return 0;
}

/* ---- listing (`eeh problems`) ---- */

/* The first paragraph of the file's leading comment, without its
 * "NAME.ini: " (or "problems/.../NAME.ini: ") label, up to its first
 * sentence end ('.' then a blank and a capital, or the paragraph's end). */
static void about_text(const char *path, char *about, size_t n)
{
    about[0] = '\0';
    FILE *f = fopen(path, "r");
    if (!f) return;
    char line[512];
    size_t len = 0;
    while (fgets(line, sizeof line, f)) {
        if (line[0] != ';' && line[0] != '#') break;
        char *p = line + 1;
        while (*p == ' ' || *p == '\t') p++;
        p[strcspn(p, "\r\n")] = '\0';
        if (!*p) {
            if (len) break; /* end of the first paragraph */
            continue;
        }
        if (len == 0) { /* drop the "NAME.ini:" label */
            char *c = strstr(p, ".ini: ");
            if (c && !memchr(p, ' ', (size_t)(c - p))) p = c + 6;
        }
        int k = snprintf(about + len, n - len, "%s%s", len ? " " : "", p);
        if (k < 0 || (size_t)k >= n - len) {
            len = n - 1;
            break;
        }
        len += (size_t)k;
    }
    fclose(f);
    for (char *q = about; *q; q++)
        if (q[0] == '.' && q[1] == ' ' && q[2] >= 'A' && q[2] <= 'Z') {
            q[1] = '\0';
            break;
        }
}

typedef struct entry {
    char name[EEH_PATH_LEN];
    char path[2 * EEH_PATH_LEN + 8];
} entry;

static int by_name(const void *a, const void *b) { return strcmp(((const entry *)a)->name, ((const entry *)b)->name); }

/* The *.ini of dir (and of its subdirectories, one level: "paper/NAME")
 * appended to *e; returns 0, or -1 out of memory. */
static int scan_dir(const char *dir, const char *sub, entry **e, size_t *n, size_t *cap)
{
    char d[2 * EEH_PATH_LEN + 8];
    snprintf(d, sizeof d, "%s%s%s", dir, sub[0] ? "/" : "", sub);
    DIR *dp = opendir(d);
    if (!dp) return 0;
    struct dirent *de;
    int rc = 0;
    while (rc == 0 && (de = readdir(dp))) {
        if (de->d_name[0] == '.') continue;
        char p[3 * EEH_PATH_LEN + 16];
        if ((size_t)snprintf(p, sizeof p, "%s/%s", d, de->d_name) >= sizeof p) continue;
        if (!sub[0] && is_dir(p)) {
            if (strlen(de->d_name) < EEH_PATH_LEN) rc = scan_dir(dir, de->d_name, e, n, cap);
            continue;
        }
        size_t len = strlen(de->d_name);
        if (len <= 4 || strcmp(de->d_name + len - 4, ".ini") != 0 || !is_file(p)) continue;
        if (*n == *cap) {
            size_t c = *cap ? 2 * *cap : 64;
            entry *ne = realloc(*e, c * sizeof *ne);
            if (!ne) {
                rc = -1;
                break;
            }
            *e = ne;
            *cap = c;
        }
        entry *x = &(*e)[*n];
        if ((size_t)snprintf(x->name, sizeof x->name, "%s%s%.*s", sub, sub[0] ? "/" : "", (int)(len - 4), de->d_name) >=
                sizeof x->name ||
            (size_t)snprintf(x->path, sizeof x->path, "%s", p) >= sizeof x->path)
            continue;
        (*n)++;
    }
    closedir(dp);
    return rc;
}

eeh_status eeh_problem_list(eeh_problem_list_fn fn, void *user, eeh_error *err)
{
    char dirs[16][EEH_PATH_LEN];
    size_t nd = eeh_problem_dirs(dirs, 16);
    entry *all = NULL;
    size_t n = 0, cap = 0;
    for (size_t i = 0; i < nd; i++) {
        size_t first = n;
        if (scan_dir(dirs[i], "", &all, &n, &cap)) {
            free(all);
            return eeh_fail(err, EEH_E_NOMEM, "out of memory listing %s", dirs[i]);
        }
        if (n > first) qsort(all + first, n - first, sizeof *all, by_name); /* (all is NULL while empty) */
        /* a name an earlier directory has is shadowed (found there first) */
        size_t keep = first;
        for (size_t k = first; k < n; k++) {
            int seen = 0;
            for (size_t j = 0; j < first && !seen; j++) seen = strcmp(all[j].name, all[k].name) == 0;
            if (!seen) all[keep++] = all[k];
        }
        n = keep;
    }
    for (size_t k = 0; k < n; k++) {
        char about[1024];
        about_text(all[k].path, about, sizeof about);
        fn(user, all[k].name, all[k].path, about);
    }
    free(all);
    return EEH_OK;
}
