/* test_corpus.c: the bad-input corpus (issue 7, "keep them out").
 *
 * Every row of tests/cli/corpus.tsv is one run of the eeh binary that must
 * fail: its exit status, its stderr (exactly one line "eeh: ...", matching
 * a POSIX extended regular expression) and that it writes NO file: the run
 * happens in a fresh empty directory (created directories listed in the
 * row's setup column are made first), and afterwards that directory must
 * hold exactly what it held before (so neither --out DIR nor the default
 * results/<name>/ may appear, nor a temporary file).
 *
 * To add a case, append a row to corpus.tsv (and an input file under
 * tests/cli/corpus/ if it needs one); no code changes. The format is
 * described at the top of corpus.tsv. Each row is its own Check test
 * (named after the row), so one failure names its row. */
#define _GNU_SOURCE
#include <check.h>
#include <errno.h>
#include <ftw.h>
#include <regex.h>
#include <signal.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <unistd.h>

#include "cli/cli_testutil.h"
#include "testutil.h"

#define CORPUS_TSV EEH_SOURCE_DIR "/tests/cli/corpus.tsv"
#define CORPUS_DIR EEH_SOURCE_DIR "/tests/cli/corpus"
/* A row that runs longer than this has hung (s). */
#define ROW_TIMEOUT 120

typedef struct row {
    int lineno;
    char name[64];
    int code;
    char regex[512];
    char args[1024];
    char setup[512];
} row;

static row *rows;
static size_t n_rows;

/* Split s at tabs into at most n fields (in place). */
static size_t split_tabs(char *s, char **f, size_t n)
{
    size_t k = 0;
    while (k < n) {
        f[k++] = s;
        char *t = strchr(s, '\t');
        if (!t) break;
        *t = '\0';
        s = t + 1;
    }
    return k;
}

static void load_rows(void)
{
    FILE *fp = fopen(CORPUS_TSV, "r");
    if (!fp) {
        fprintf(stderr, "cannot open %s\n", CORPUS_TSV);
        exit(1);
    }
    char line[4096];
    int lineno = 0;
    size_t cap = 0;
    while (fgets(line, sizeof line, fp)) {
        lineno++;
        line[strcspn(line, "\r\n")] = '\0';
        if (line[0] == '\0' || line[0] == '#') continue;
        char *f[5];
        size_t nf = split_tabs(line, f, 5);
        if (nf < 4) {
            fprintf(stderr, "%s:%d: expected NAME<TAB>EXIT<TAB>REGEX<TAB>ARGS[<TAB>SETUP]\n", CORPUS_TSV, lineno);
            exit(1);
        }
        if (n_rows == cap) {
            cap = cap ? 2 * cap : 64;
            rows = realloc(rows, cap * sizeof *rows);
            if (!rows) abort();
        }
        row *r = &rows[n_rows++];
        memset(r, 0, sizeof *r);
        r->lineno = lineno;
        snprintf(r->name, sizeof r->name, "%.63s", f[0]);
        r->code = atoi(f[1]);
        snprintf(r->regex, sizeof r->regex, "%.511s", f[2]);
        snprintf(r->args, sizeof r->args, "%.1023s", f[3]);
        if (nf > 4) snprintf(r->setup, sizeof r->setup, "%.511s", f[4]);
    }
    fclose(fp);
}

/* One argument: {in} -> the corpus directory, \xNN -> that byte, \s -> a
 * space, \\ -> a backslash. */
static char *expand(const char *tok)
{
    char *out = malloc(strlen(tok) + sizeof CORPUS_DIR * 4 + 1), *o = out;
    for (const char *c = tok; *c;) {
        if (strncmp(c, "{in}", 4) == 0) {
            o += sprintf(o, "%s", CORPUS_DIR);
            c += 4;
        } else if (c[0] == '\\' && c[1] == 'x' && c[2] && c[3]) {
            char hex[3] = {c[2], c[3], 0};
            *o++ = (char)strtol(hex, NULL, 16);
            c += 4;
        } else if (c[0] == '\\' && c[1] == 's') {
            *o++ = ' ';
            c += 2;
        } else if (c[0] == '\\' && c[1] == '\\') {
            *o++ = '\\';
            c += 2;
        } else {
            *o++ = *c++;
        }
    }
    *o = '\0';
    return out;
}

/* The tree under a directory as a sorted, newline-separated list. */
static char *tree_buf;
static size_t tree_len, tree_cap;
static size_t tree_root;

static int tree_add(const char *path, const struct stat *sb, int type, struct FTW *ftw)
{
    (void)sb, (void)type, (void)ftw;
    size_t n = strlen(path);
    if (n <= tree_root) return 0;
    if (tree_len + n + 2 > tree_cap) {
        tree_cap = 2 * (tree_len + n + 2);
        tree_buf = realloc(tree_buf, tree_cap);
        if (!tree_buf) abort();
    }
    memcpy(tree_buf + tree_len, path + tree_root, n - tree_root);
    tree_len += n - tree_root;
    tree_buf[tree_len++] = '\n';
    tree_buf[tree_len] = '\0';
    return 0;
}

static int cmp_str(const void *a, const void *b) { return strcmp(*(char *const *)a, *(char *const *)b); }

static char *tree(const char *dir)
{
    tree_buf = calloc(1, 1);
    tree_len = 0, tree_cap = 1;
    tree_root = strlen(dir);
    nftw(dir, tree_add, 16, FTW_PHYS);
    /* sort the lines (nftw's order is the directory's) */
    size_t n = 0;
    for (char *c = tree_buf; *c; c++) n += *c == '\n';
    char **lines = calloc(n + 1, sizeof *lines);
    size_t k = 0;
    for (char *c = strtok(tree_buf, "\n"); c; c = strtok(NULL, "\n")) lines[k++] = c;
    qsort(lines, k, sizeof *lines, cmp_str);
    size_t total = 1;
    for (size_t i = 0; i < k; i++) total += strlen(lines[i]) + 1;
    char *out = malloc(total), *o = out;
    for (size_t i = 0; i < k; i++) o += sprintf(o, "%s\n", lines[i]);
    *o = '\0';
    free(lines);
    free(tree_buf);
    tree_buf = NULL;
    return out;
}

START_TEST(corpus_row)
{
    const row *r = &rows[_i];
    char cwd[3000];
    snprintf(cwd, sizeof cwd, "%.2900s/%s", tmp_path("corpus"), r->name);
    remove_tree(cwd);
    ck_assert_int_eq(eeh_mkdir_p(cwd, NULL), EEH_OK);
    char setup[sizeof r->setup];
    memcpy(setup, r->setup, sizeof setup);
    for (char *d = strtok(setup, " "); d; d = strtok(NULL, " ")) {
        char p[3600];
        snprintf(p, sizeof p, "%s/%s", cwd, d);
        ck_assert_int_eq(eeh_mkdir_p(p, NULL), EEH_OK);
    }
    char *before = tree(cwd);

    char *argv[64] = {EEH_BIN};
    int argc = 1;
    char args[sizeof r->args];
    memcpy(args, r->args, sizeof args);
    if (strcmp(args, "-") != 0) /* "-": no arguments at all */
        for (char *t = strtok(args, " "); t && argc < 63; t = strtok(NULL, " ")) argv[argc++] = expand(t);
    argv[argc] = NULL;

    char outp[3100], errp[3100];
    snprintf(outp, sizeof outp, "%s.stdout", cwd);
    snprintf(errp, sizeof errp, "%s.stderr", cwd);
    pid_t pid = fork();
    if (pid == 0) {
        int fo = open(outp, O_WRONLY | O_CREAT | O_TRUNC, 0644), fe = open(errp, O_WRONLY | O_CREAT | O_TRUNC, 0644);
        dup2(fo, 1);
        dup2(fe, 2);
        if (chdir(cwd) != 0) _exit(99);
        alarm(ROW_TIMEOUT);
        execv(EEH_BIN, argv);
        _exit(98);
    }
    int status = 0;
    waitpid(pid, &status, 0);
    for (int i = 1; i < argc; i++) free(argv[i]);
    char *err = read_text(errp);
    ck_assert_ptr_nonnull(err);
    ck_assert_msg(WIFEXITED(status), "corpus.tsv:%d %s: killed by signal %d (timeout %d s?)", r->lineno, r->name,
                  WIFSIGNALED(status) ? WTERMSIG(status) : 0, ROW_TIMEOUT);
    ck_assert_msg(WEXITSTATUS(status) == r->code, "corpus.tsv:%d %s: exit %d, expected %d; stderr: %s", r->lineno,
                  r->name, WEXITSTATUS(status), r->code, err);
    size_t n = strlen(err);
    ck_assert_msg(strncmp(err, "eeh: ", 5) == 0 && n > 0 && err[n - 1] == '\n' && strchr(err, '\n') == err + n - 1,
                  "corpus.tsv:%d %s: stderr is not one line 'eeh: ...': '%s'", r->lineno, r->name, err);
    for (size_t i = 0; i + 1 < n; i++)
        ck_assert_msg((unsigned char)err[i] >= 0x20 && err[i] != 0x7f, "corpus.tsv:%d %s: control byte 0x%02x in stderr",
                      r->lineno, r->name, (unsigned char)err[i]);
    regex_t re;
    int rc = regcomp(&re, r->regex, REG_EXTENDED | REG_NOSUB);
    ck_assert_msg(rc == 0, "corpus.tsv:%d %s: bad regex '%s'", r->lineno, r->name, r->regex);
    err[n - 1] = '\0';
    ck_assert_msg(regexec(&re, err, 0, NULL, 0) == 0, "corpus.tsv:%d %s: stderr '%s' does not match '%s'", r->lineno,
                  r->name, err, r->regex);
    regfree(&re);
    char *after = tree(cwd);
    ck_assert_msg(strcmp(before, after) == 0, "corpus.tsv:%d %s: files written:\n--- before\n%s--- after\n%s",
                  r->lineno, r->name, before, after);
    free(before);
    free(after);
    free(err);
    remove_tree(cwd);
}
END_TEST

int main(void)
{
    load_rows();
    Suite *s = suite_create("corpus");
    TCase *tc = tcase_create("rows");
    tcase_set_timeout(tc, ROW_TIMEOUT + 30);
    tcase_add_loop_test(tc, corpus_row, 0, (int)n_rows);
    suite_add_tcase(s, tc);
    printf("%zu corpus rows from %s\n", n_rows, CORPUS_TSV);
    return eeht_run_suite(s);
}
