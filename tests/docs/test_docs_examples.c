/* test_docs_examples.c: the examples in README.md and docs/NAME.md work when
 * copied.
 *
 * - Every ```ini block is read as a problem file (named after its first
 *   line when that is a "; NAME.ini" comment): it must parse; a block with
 *   study sections must also validate as a study (eeh_study_load, the same
 *   checks `eeh optimize|scan|pareto` make before the first evaluation); a
 *   block of model sections only must pass the cross-key checks and is
 *   simulated (`eeh simulate FILE --quiet`, exit 0).
 * - Every example command (inline `eeh ...` code and the lines of ```sh
 *   blocks that start with eeh or build/eeh) that is not a synopsis (no
 *   [ ] | ... or CAPITAL placeholders): the cheap commands (keys, simulate,
 *   modes, irregularity, help) are run in a scratch directory holding the
 *   named blocks and a link to problems/, and must exit 0; the study
 *   commands must name a problem file (or report) that exists and loads.
 * The counts are asserted, so a docs change that drops the examples (or
 * breaks the extraction) fails too. */
#include <check.h>
#include <ctype.h>
#include <dirent.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "eeh/study.h"

#define SRC EEH_SOURCE_DIR
#define WORK EEH_TEST_TMP
/* Buffers holding these paths are sized from them, so that the test builds
 * from a clone at any path (issue 20, item 15; tests/scripts/deep_path_build.sh). */
#define MD_LEN (sizeof SRC + 256)                 /* SRC/docs/NAME.md */
#define WORK_LEN (sizeof WORK + sizeof SRC + 512) /* WORK/NAME or SRC/NAME */

static char *slurp(const char *path)
{
    FILE *f = fopen(path, "rb");
    if (!f) return NULL;
    fseek(f, 0, SEEK_END);
    long n = ftell(f);
    fseek(f, 0, SEEK_SET);
    char *b = malloc((size_t)n + 1);
    if (b && fread(b, 1, (size_t)n, f) != (size_t)n) n = 0;
    if (b) b[n] = '\0';
    fclose(f);
    return b;
}

/* The Markdown files: README.md and docs/NAME.md (sorted, so failures repeat). */
static int md_files(char (*out)[MD_LEN], int max)
{
    int n = 0;
    snprintf(out[n++], MD_LEN, "%s/README.md", SRC);
    DIR *d = opendir(SRC "/docs");
    ck_assert_ptr_nonnull(d);
    struct dirent *e;
    while ((e = readdir(d)) && n < max) {
        size_t l = strlen(e->d_name);
        if (l > 3 && !strcmp(e->d_name + l - 3, ".md")) snprintf(out[n++], MD_LEN, "%s/docs/%s", SRC, e->d_name);
    }
    closedir(d);
    qsort(out + 1, (size_t)(n - 1), MD_LEN, (int (*)(const void *, const void *))strcmp);
    return n;
}

static const char *base(const char *path)
{
    const char *s = strstr(path, SRC);
    return s ? path + strlen(SRC) + 1 : path;
}

static int n_ini, n_study, n_sim, n_calib, n_cmd_run, n_cmd_checked, n_links;

/* Every relative link [text](path) of a line resolves to a file of the
 * repository (README's link to the paper targets pointed outside it). */
static void check_links(const char *md, int line, const char *p, size_t len)
{
    const char *end = p + len;
    for (const char *q = p; q + 2 < end; q++) {
        if (q[0] != ']' || q[1] != '(') continue;
        const char *a = q + 2, *b = memchr(a, ')', (size_t)(end - a));
        if (!b) break;
        char target[512];
        snprintf(target, sizeof target, "%.*s", (int)(b - a), a);
        target[strcspn(target, "# ")] = '\0';
        q = b;
        if (!target[0] || strstr(target, "://") || !strncmp(target, "mailto:", 7)) continue;
        char dir[MD_LEN], path[MD_LEN + 512];
        snprintf(dir, sizeof dir, "%.*s", (int)sizeof dir - 1, md);
        *strrchr(dir, '/') = '\0';
        snprintf(path, sizeof path, "%s/%s", dir, target);
        struct stat sb;
        ck_assert_msg(stat(path, &sb) == 0, "%s:%d: link to %s: no such file in the repository", base(md), line, target);
        n_links++;
    }
}

static int run(const char *cmd)
{
    char line[2 * sizeof WORK + 4096];
    snprintf(line, sizeof line, "cd '%s' && %s >/dev/null 2>'%s/cmd.err'", WORK, cmd, WORK);
    int rc = system(line);
    return rc == -1 ? -1 : WEXITSTATUS(rc);
}

static void check_block(const char *md, int line, const char *text, size_t len)
{
    char source[600], name[128] = "";
    snprintf(source, sizeof source, "%.500s:%d", base(md), line);
    /* "; NAME.ini" on the first line names the file (README: my_problem.ini) */
    const char *p = text;
    while (*p == ' ') p++;
    if (*p == ';' || *p == '#') {
        p++;
        while (*p == ' ') p++;
        size_t w = strcspn(p, " :\n");
        if (w > 4 && w < sizeof name && !strncmp(p + w - 4, ".ini", 4)) snprintf(name, sizeof name, "%.*s", (int)w, p);
    }
    char file[WORK_LEN];
    if (name[0]) snprintf(file, sizeof file, "%s/%s", WORK, name);
    else snprintf(file, sizeof file, "%s/block-%d-%s.ini", WORK, n_ini, strrchr(md, '/') + 1);
    FILE *f = fopen(file, "w");
    ck_assert_ptr_nonnull(f);
    fwrite(text, 1, len, f);
    fclose(f);
    n_ini++;

    eeh_problem pb;
    eeh_problem_create(&pb);
    eeh_error err = {0};
    ck_assert_msg(eeh_problem_parse(&pb, source, text, len, &err) == EEH_OK, "%s: ```ini block: %s", source, err.msg);
    ck_assert_msg(eeh_params_check(&pb.params, &err) == EEH_OK, "%s: ```ini block: %s", source, err.msg);
    size_t extra = pb.n_extra;
    eeh_problem_destroy(&pb);
    int calibration = 0; /* a [target NAME] section inside this block (text is not NUL-terminated) */
    for (size_t k = 0; k + 8 <= len && !calibration; k++) calibration = !memcmp(text + k, "[target ", 8);
    if (extra && calibration) {
        /* a calibration fragment (docs/study-format.md): its targets name
         * files (trace = field.csv) that a copy does not have, so it is
         * parsed only */
        n_calib++;
    } else if (extra) {
        eeh_study st;
        ck_assert_msg(eeh_study_load(&st, file, &err) == EEH_OK, "%s: ```ini block as a study: %s", source, err.msg);
        n_study++;
    } else {
        char cmd[sizeof EEH_BIN + WORK_LEN + 64];
        snprintf(cmd, sizeof cmd, "'%s' simulate '%s' --quiet --out sim-%d", EEH_BIN, file, n_ini);
        ck_assert_msg(run(cmd) == 0, "%s: `eeh simulate` of the ```ini block failed (see %s/cmd.err)", source, WORK);
        n_sim++;
    }
}

/* An example command: argv words of `eeh ...`. */
static void check_command(const char *md, int line, const char *cmd)
{
    if (strpbrk(cmd, "[]|<>") || strstr(cmd, "...") || strstr(cmd, "--out")) return; /* a synopsis; or it would write */
    char w[16][256];
    int n = 0;
    for (const char *p = cmd; *p && n < 16;) {
        while (*p == ' ') p++;
        size_t k = strcspn(p, " ");
        if (!k) break;
        snprintf(w[n++], sizeof w[0], "%.*s", (int)k, p);
        p += k;
    }
    if (n < 2) return;
    static const char *const valued[] = {"--set", "--out", "--json", "--length", "--format", "-j", "--jobs", NULL};
    for (int k = 0; valued[k]; k++)
        if (!strcmp(w[n - 1], valued[k])) return; /* an option named in prose ("`eeh simulate --set` runs") */
    for (int i = 1; i < n; i++) {
        int caps = 1;
        for (const char *c = w[i]; *c; c++)
            if (islower((unsigned char)*c)) caps = 0;
        if (caps) return; /* PROBLEM, REPORT, X: a placeholder */
        if (strstr(w[i], "/P/") || strstr(w[i], "/X.")) return;
    }
    const char *c = w[1];
    char full[sizeof EEH_BIN + 2048];
    size_t o = (size_t)snprintf(full, sizeof full, "'%s'", EEH_BIN);
    for (int i = 1; i < n; i++) o += (size_t)snprintf(full + o, sizeof full - o, " '%s'", w[i]);
    if (!strcmp(c, "keys") || !strcmp(c, "simulate") || !strcmp(c, "modes") || !strcmp(c, "irregularity") ||
        !strcmp(c, "help")) {
        if (!strcmp(c, "simulate") || !strcmp(c, "irregularity"))
            snprintf(full + o, sizeof full - o, " --out cmd-%d", n_cmd_run);
        ck_assert_msg(run(full) == 0, "%s:%d: `%s` failed (see %s/cmd.err)", base(md), line, cmd, WORK);
        n_cmd_run++;
    } else if (!strcmp(c, "optimize") || !strcmp(c, "scan") || !strcmp(c, "pareto") || !strcmp(c, "check")) {
        for (int i = 2; i < n; i++) {
            if (w[i][0] == '-') continue;
            char path[WORK_LEN];
            struct stat sb;
            if (!strchr(w[i], '/')) {
                /* a bare file name: one of the named blocks, else a placeholder in prose */
                snprintf(path, sizeof path, "%s/%s", WORK, w[i]);
                if (stat(path, &sb) != 0) continue;
            } else {
                snprintf(path, sizeof path, "%s/%s", SRC, w[i]);
            }
            ck_assert_msg(stat(path, &sb) == 0, "%s:%d: `%s`: %s does not exist", base(md), line, cmd, w[i]);
            if (strcmp(c, "check")) {
                eeh_study st;
                eeh_error err = {0};
                ck_assert_msg(eeh_study_load(&st, path, &err) == EEH_OK, "%s:%d: `%s`: %s", base(md), line, cmd, err.msg);
            }
        }
        n_cmd_checked++;
    }
}

static void scan_md(const char *md)
{
    char *t = slurp(md);
    ck_assert_msg(t != NULL, "%s: cannot read", md);
    int line = 1, in_block = 0, block_line = 0;
    const char *block = NULL, *kind = "";
    char fence[16] = "";
    for (char *p = t; *p;) {
        char *nl = strchr(p, '\n');
        size_t len = nl ? (size_t)(nl - p) : strlen(p);
        if (!strncmp(p, "```", 3)) {
            if (!in_block) {
                in_block = 1;
                snprintf(fence, sizeof fence, "%.*s", (int)(len - 3 < 15 ? len - 3 : 15), p + 3);
                kind = fence;
                block = nl ? nl + 1 : p + len;
                block_line = line + 1;
            } else {
                in_block = 0;
                if (!strcmp(kind, "ini")) check_block(md, block_line, block, (size_t)(p - block));
            }
        } else if (in_block && !strcmp(kind, "sh")) {
            /* each command of a && chain */
            char cmd[1024];
            snprintf(cmd, sizeof cmd, "%.*s", (int)len, p);
            for (char *s = strtok(cmd, "&"); s; s = strtok(NULL, "&")) {
                while (*s == ' ') s++;
                if (!strncmp(s, "build/eeh ", 10)) s += 6;
                if (!strncmp(s, "eeh ", 4)) check_command(md, line, s);
            }
        } else if (!in_block) {
            check_links(md, line, p, len);
            /* inline `eeh ...` */
            for (char *q = p; q < p + len;) {
                char *a = memchr(q, '`', (size_t)(p + len - q));
                if (!a) break;
                char *b = memchr(a + 1, '`', (size_t)(p + len - a - 1));
                if (!b) break;
                if (b - a > 5 && !strncmp(a + 1, "eeh ", 4)) {
                    char cmd[512];
                    snprintf(cmd, sizeof cmd, "%.*s", (int)(b - a - 1), a + 1);
                    check_command(md, line, cmd);
                }
                q = b + 1;
            }
        }
        if (!nl) break;
        p = nl + 1;
        line++;
    }
    free(t);
}

START_TEST(docs_examples_work)
{
    char cmd[3 * sizeof WORK + sizeof SRC + 64];
    snprintf(cmd, sizeof cmd, "rm -rf '%s' && mkdir -p '%s' && ln -s '%s/problems' '%s/problems'", WORK, WORK, SRC, WORK);
    ck_assert_int_eq(system(cmd), 0);
    char files[64][MD_LEN];
    int n = md_files(files, 64);
    /* the named blocks first (commands refer to them), then everything */
    for (int i = 0; i < n; i++) scan_md(files[i]);
    /* README: my_problem.ini and its command; problem-format: a model and a
     * study; study-format: every study section */
    ck_assert_msg(n_ini >= 4, "only %d ```ini blocks found", n_ini);
    ck_assert_msg(n_study >= 3 && n_calib >= 1 && n_sim >= 2, "%d study blocks, %d calibrations, %d model blocks",
                  n_study, n_calib, n_sim);
    ck_assert_msg(n_cmd_run >= 4, "only %d example commands run", n_cmd_run);
    ck_assert_msg(n_cmd_checked >= 1, "no study command checked");
    ck_assert_msg(n_links >= 10, "only %d links checked", n_links);
    printf("docs examples: %d ini blocks (%d studies validated, %d simulated, %d calibrations parsed), %d commands run, "
           "%d study commands checked, %d links resolved\n",
           n_ini, n_study, n_sim, n_calib, n_cmd_run, n_cmd_checked, n_links);
}
END_TEST

int main(void)
{
    Suite *s = suite_create("docs");
    TCase *tc = tcase_create("examples");
    tcase_set_timeout(tc, 600);
    tcase_add_test(tc, docs_examples_work);
    suite_add_tcase(s, tc);
    SRunner *sr = srunner_create(s);
    srunner_set_fork_status(sr, CK_NOFORK);
    srunner_run_all(sr, CK_NORMAL);
    int failed = srunner_ntests_failed(sr);
    srunner_free(sr);
    return failed ? 1 : 0;
}
