/* io_testutil.h: small helpers shared by the io, report and cli tests. */
#ifndef EEH_IO_TESTUTIL_H
#define EEH_IO_TESTUTIL_H

#include <dirent.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "eeh/io.h"
#include "util/util.h"

/* EEH_TEST_TMP/name (the directory is created). */
static inline const char *tmp_path(const char *name)
{
    static char buf[4096];
    eeh_mkdir_p(EEH_TEST_TMP, NULL);
    snprintf(buf, sizeof buf, "%s/%s", EEH_TEST_TMP, name);
    return buf;
}

static inline void write_text(const char *path, const char *text)
{
    FILE *fp = fopen(path, "wb");
    if (!fp) abort();
    fputs(text, fp);
    fclose(fp);
}

/* Whole file as a malloc'ed string, or NULL. */
static inline char *read_text(const char *path)
{
    FILE *fp = fopen(path, "rb");
    if (!fp) return NULL;
    fseek(fp, 0, SEEK_END);
    long n = ftell(fp);
    fseek(fp, 0, SEEK_SET);
    char *s = malloc((size_t)n + 1);
    size_t got = fread(s, 1, (size_t)n, fp);
    s[got] = '\0';
    fclose(fp);
    return s;
}

static inline int path_exists(const char *path)
{
    struct stat st;
    return stat(path, &st) == 0;
}

/* Entries of dir other than . and .., or -1 if it does not exist. */
static inline int dir_entries(const char *dir)
{
    DIR *d = opendir(dir);
    if (!d) return -1;
    int n = 0;
    struct dirent *e;
    while ((e = readdir(d)))
        if (strcmp(e->d_name, ".") && strcmp(e->d_name, "..")) n++;
    closedir(d);
    return n;
}

/* rm -rf of a test scratch directory (only ever under EEH_TEST_TMP). */
static inline void remove_tree(const char *dir)
{
    if (strncmp(dir, EEH_TEST_TMP, strlen(EEH_TEST_TMP)) != 0) abort();
    char cmd[4200];
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", dir);
    if (system(cmd) != 0) abort();
}

#endif
