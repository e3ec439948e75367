/* test_journal.c: the study journal and the output folder (issue #7 items
 * 5, 6, 7): a record cut at any byte is dropped, never taken as a design;
 * damaged or invalid records are counted and skipped; an older (v1)
 * journal is refused; a journal write error (RLIMIT_FSIZE, a full disk)
 * stops the study naming the file and the reason, with no partial record
 * and no report; a second study on the same --out is refused; a bad
 * irregularity CSV is the problem's input error before any evaluation; a
 * study with no successful evaluation writes no report.
 *
 * The study is the analytic one (run.kind = analytic: shifted Rastrigin,
 * microseconds per evaluation), so every case runs in milliseconds. */
#include <errno.h>
#include <fcntl.h>
#include <signal.h>
#include <sys/file.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include "study/core/internal.h"
#include "study_test.h"

static const char *text = "[run]\nkind = analytic\n"
                          "[variable analytic.x]\nlower = -3\nupper = 3\n"
                          "[variable analytic.y]\nlower = -3\nupper = 3\n"
                          "[objective]\nminimize = analytic_f\n"
                          "[study]\nalgorithm = GN_DIRECT_L\nlocal = LN_BOBYQA\nmaxeval = 40\nlocal_maxeval = 20\n"
                          "slice_points = 0\n";

static char *slurp(const char *path, size_t *n)
{
    char *d = NULL;
    size_t k = 0;
    eeh_error err = {0};
    ck_assert_msg(study_read_file(path, &d, &k, &err) == EEH_OK, "%s", err.msg);
    if (n) *n = k;
    d = realloc(d, k + 1);
    d[k] = '\0';
    return d;
}

static void spit(const char *path, const char *data, size_t n)
{
    FILE *f = fopen(path, "wb");
    ck_assert_ptr_nonnull(f);
    ck_assert_uint_eq(fwrite(data, 1, n, f), n);
    fclose(f);
}

static void path_in(char *out, size_t n, const char *dir, const char *name) { snprintf(out, n, "%s/%s", dir, name); }

/* A fresh directory of this name with the uninterrupted study's journal in it. */
static void full_run(eeh_study *st, char *dir, size_t n, const char *name, eeh_study_result *r)
{
    load_text(st, "journal.ini", text);
    tmp_dir(dir, n, name);
    char cmd[1200];
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", dir);
    ck_assert_int_eq(system(cmd), 0);
    run_study(eeh_study_optimize, st, name, NULL, r, NULL);
}

static size_t count_char(const char *s, size_t n, char c)
{
    size_t k = 0;
    for (size_t i = 0; i < n; i++) k += s[i] == c;
    return k;
}

START_TEST(cut_at_every_byte)
{
    /* Every prefix of a complete journal: exactly the records whose whole
     * line (newline included) is in the prefix are loaded; the rest is a
     * cut record (dropped, never a design) or nothing; no prefix is an
     * error or a "bad" record. */
    eeh_study st;
    char dir[512], jp[600];
    eeh_study_result r;
    full_run(&st, dir, sizeof dir, "cut", &r);
    path_in(jp, sizeof jp, dir, "journal-optimize.tsv");
    size_t len;
    char *j = slurp(jp, &len);
    ck_assert_int_eq((long)count_char(j, len, '\n') - 2, r.counts.simulated);
    size_t header = (size_t)(strchr(strchr(j, '\n') + 1, '\n') - j) + 1;
    for (size_t k = 0; k <= len; k++) {
        study_engine *e;
        eeh_error err = {0};
        eeh_study_options o = {0};
        o.quiet = 1;
        ck_assert_int_eq(study_engine_create(&e, &st, &o, "optimize", NULL, 0, &err), EEH_OK);
        study_journal_scan js;
        ck_assert_msg(study_journal_parse(e, "j", j, k, &js, &err) == EEH_OK, "cut at %zu: %s", k, err.msg);
        size_t lines = count_char(j, k, '\n');
        long want = k < header ? 0 : (long)lines - 2;
        eeh_study_counts c = study_counts(e);
        ck_assert_msg(c.resumed == want, "cut at byte %zu: %ld records loaded, want %ld", k, c.resumed, want);
        ck_assert_int_eq(js.bad, 0);
        int at_boundary = k == 0 || j[k - 1] == '\n';
        ck_assert_int_eq(js.cut, k < header ? k > 0 : !at_boundary); /* a part of the header counts as cut */
        if (k >= header) {
            size_t last = k;
            while (last > 0 && j[last - 1] != '\n') last--;
            ck_assert_uint_eq(js.keep, last);
        } else {
            ck_assert_uint_eq(js.keep, 0);
        }
        study_engine_destroy(e);
    }
    free(j);
    eeh_study_result_destroy(&r);
}
END_TEST

/* Replace line `lineno` (1-based) of the journal text with `repl` (no newline). */
static char *with_line(const char *j, int lineno, const char *repl)
{
    const char *p = j;
    for (int i = 1; i < lineno; i++) p = strchr(p, '\n') + 1;
    const char *q = strchr(p, '\n');
    size_t a = (size_t)(p - j), b = strlen(q);
    char *out = malloc(a + strlen(repl) + b + 1);
    memcpy(out, j, a);
    strcpy(out + a, repl);
    strcat(out, q);
    return out;
}

static char *line_of(const char *j, int lineno)
{
    const char *p = j;
    for (int i = 1; i < lineno; i++) p = strchr(p, '\n') + 1;
    size_t n = (size_t)(strchr(p, '\n') - p);
    char *l = malloc(n + 1);
    memcpy(l, p, n);
    l[n] = '\0';
    return l;
}

/* Resume on journal text; returns the counts (status in *s, message in err). */
static eeh_study_counts resume_on(const eeh_study *st, const char *dir, const char *journal, eeh_status *s,
                                  eeh_study_result *r, eeh_error *err)
{
    char jp[600];
    path_in(jp, sizeof jp, dir, "journal-optimize.tsv");
    spit(jp, journal, strlen(journal));
    eeh_study_options o = {0};
    o.quiet = 1;
    o.out_dir = dir;
    o.resume = 1;
    memset(err, 0, sizeof *err);
    *s = eeh_study_optimize(st, &o, r, err);
    return r->counts;
}

START_TEST(bad_records_are_skipped)
{
    /* Each damage to record 3 (line 5) of a complete journal: the line is
     * counted bad and skipped, its design is simulated again, every other
     * record is taken, and the optimum is the uninterrupted one. */
    eeh_study st;
    char dir[512], jp[600];
    eeh_study_result full;
    full_run(&st, dir, sizeof dir, "bad", &full);
    path_in(jp, sizeof jp, dir, "journal-optimize.tsv");
    char *j = slurp(jp, NULL);
    char *l5 = line_of(j, 5), *l6 = line_of(j, 6);
    size_t n5 = strlen(l5);

    char extra[4096], big[4096], flip[4096], nocheck[4096], glued[8192];
    snprintf(extra, sizeof extra, "%s\t0.5", l5);               /* an extra column */
    snprintf(flip, sizeof flip, "%s", l5);
    flip[n5 / 2] = flip[n5 / 2] == '1' ? '2' : '1';              /* one byte changed */
    snprintf(nocheck, sizeof nocheck, "%.*s", (int)(strrchr(l5, '\t') - l5), l5); /* checksum cut off */
    snprintf(glued, sizeof glued, "%s%s", l5, l6);               /* two records glued (lost newline) */
    /* x = 1e400 with a correct checksum: still refused (not finite) */
    {
        char body[4096];
        snprintf(body, sizeof body, "%.*s", (int)(strrchr(l5, '\t') - l5), l5);
        char *x = strchr(strchr(body, '\t') + 1, '\t') + 1; /* first design value */
        char *xe = strchr(x, '\t');
        char rebuilt[4096];
        snprintf(rebuilt, sizeof rebuilt, "%.*s1e400%s", (int)(x - body), body, xe);
        snprintf(big, sizeof big, "%s\t%016llx", rebuilt,
                 (unsigned long long)eeh_fnv1a64(rebuilt, strlen(rebuilt), 0));
    }
    char *tabs = malloc(5002);
    memset(tabs, '\t', 5000);
    tabs[5000] = '\0';
    const char *cases[] = {extra, big, flip, nocheck, glued, tabs, "", l6 /* line 6 again: journaled twice */};
    const char *names[] = {"extra column", "1e400", "flipped byte", "no checksum", "glued", "5000 tabs", "empty", "repeat"};
    for (size_t c = 0; c < sizeof cases / sizeof cases[0]; c++) {
        char *bad = with_line(j, 5, cases[c]);
        eeh_status s;
        eeh_error err;
        eeh_study_result r;
        eeh_study_counts k = resume_on(&st, dir, bad, &s, &r, &err);
        ck_assert_msg(s == EEH_OK, "%s: %s", names[c], err.msg);
        /* one line bad: record 3 is lost (in "repeat", record 4's second copy is the bad line) */
        ck_assert_msg(k.journal_bad == 1, "%s: %ld bad", names[c], k.journal_bad);
        ck_assert_msg(k.resumed == full.counts.simulated - 1, "%s: %ld resumed", names[c], k.resumed);
        /* the lost design is simulated again, nothing else */
        ck_assert_msg(k.simulated == 1, "%s: %ld simulated", names[c], k.simulated);
        ck_assert(r.best.f == full.best.f && r.best.x[0] == full.best.x[0] && r.best.x[1] == full.best.x[1]);
        eeh_study_result_destroy(&r);
        free(bad);
    }
    free(tabs);

    /* an older journal (v1, no checksums) is refused, naming the file */
    char *v1 = strdup(j);
    memcpy(v1, "# eeh journal v1", 16);
    eeh_status s;
    eeh_error err;
    eeh_study_result r;
    resume_on(&st, dir, v1, &s, &r, &err);
    ck_assert_int_eq(s, EEH_E_INPUT);
    ck_assert_msg(strstr(err.msg, "journal-optimize.tsv:1:") && strstr(err.msg, "v1"), "%s", err.msg);
    eeh_study_result_destroy(&r);
    free(v1);
    free(l5), free(l6), free(j);
    eeh_study_result_destroy(&full);
}
END_TEST

START_TEST(bad_records_reported_on_stderr)
{
    /* without --quiet: one line, the count and the first bad line number */
    eeh_study st;
    char dir[512], jp[600], errp[600];
    eeh_study_result full;
    full_run(&st, dir, sizeof dir, "report", &full);
    path_in(jp, sizeof jp, dir, "journal-optimize.tsv");
    char *j = slurp(jp, NULL);
    char *b1 = with_line(j, 4, "garbage");
    char *b2 = with_line(b1, 7, "3\tok\t0.1");
    spit(jp, b2, strlen(b2));
    path_in(errp, sizeof errp, dir, "stderr.txt");
    fflush(stderr);
    int saved = dup(2);
    int fd = open(errp, O_WRONLY | O_CREAT | O_TRUNC, 0666);
    dup2(fd, 2);
    close(fd);
    eeh_study_options o = {0};
    o.out_dir = dir;
    o.resume = 1;
    eeh_study_result r;
    eeh_error err = {0};
    eeh_status s = eeh_study_optimize(&st, &o, &r, &err);
    fflush(stderr);
    dup2(saved, 2);
    close(saved);
    ck_assert_msg(s == EEH_OK, "%s", err.msg);
    ck_assert_int_eq(r.counts.journal_bad, 2);
    char *e = slurp(errp, NULL);
    ck_assert_msg(strstr(e, "journal-optimize.tsv:4: ") && strstr(e, "2 bad journal record(s) skipped"), "%s", e);
    ck_assert_int_eq((int)count_char(e, strlen(e), '\n'), 1);
    free(e), free(b1), free(b2), free(j);
    eeh_study_result_destroy(&r);
    eeh_study_result_destroy(&full);
}
END_TEST

START_TEST(write_error_stops_the_study)
{
    /* ulimit -f in a child: the CLI (which ignores SIGXFSZ) fails with
     * exit 1 and one line naming the journal and strerror(EFBIG); the journal
     * ends with a whole record (the partial one is removed again); no report
     * is written; --resume takes every record and finishes the study. */
    eeh_study st;
    char prob[512], dir[512], jp[600], errp[600], rep[600];
    tmp_file(prob, sizeof prob, "fsize.ini", text);
    load_text(&st, "fsize.ini", text);
    tmp_dir(dir, sizeof dir, "fsize");
    char cmd[1200];
    snprintf(cmd, sizeof cmd, "rm -rf '%s' && mkdir -p '%s'", dir, dir);
    ck_assert_int_eq(system(cmd), 0);
    path_in(jp, sizeof jp, dir, "journal-optimize.tsv");
    path_in(errp, sizeof errp, EEH_TEST_TMP, "fsize.stderr");
    path_in(rep, sizeof rep, dir, "report.json");
    pid_t pid = fork();
    ck_assert_int_ge(pid, 0);
    if (pid == 0) {
        struct rlimit rl = {6000, 6000}; /* the header and a few records */
        setrlimit(RLIMIT_FSIZE, &rl);
        int fd = open(errp, O_WRONLY | O_CREAT | O_TRUNC, 0666);
        dup2(fd, 2);
        execl(EEH_BIN, EEH_BIN, "optimize", prob, "--out", dir, "--quiet", (char *)NULL);
        _exit(99);
    }
    int ws;
    ck_assert_int_eq(waitpid(pid, &ws, 0), pid);
    ck_assert_msg(WIFEXITED(ws) && WEXITSTATUS(ws) == 1, "status %d", ws);
    char *e = slurp(errp, NULL);
    char want[800];
    snprintf(want, sizeof want, "eeh: %s: cannot write journal: %s", jp, strerror(EFBIG));
    ck_assert_msg(!strncmp(e, want, strlen(want)), "got: %s\nwant: %s", e, want);
    ck_assert_int_eq((int)count_char(e, strlen(e), '\n'), 1);
    free(e);
    ck_assert_int_ne(access(rep, F_OK), 0);
    size_t len;
    char *j = slurp(jp, &len);
    ck_assert(len > 0 && len <= 6000 && j[len - 1] == '\n');
    long records = (long)count_char(j, len, '\n') - 2;
    ck_assert_int_gt(records, 0);
    free(j);

    eeh_study_options o = {0};
    o.quiet = 1;
    o.out_dir = dir;
    o.resume = 1;
    eeh_study_result r, full;
    eeh_error err = {0};
    ck_assert_msg(eeh_study_optimize(&st, &o, &r, &err) == EEH_OK, "%s", err.msg);
    ck_assert_int_eq(r.counts.journal_bad, 0);
    ck_assert_int_eq(r.counts.resumed, records);
    o.out_dir = NULL;
    o.resume = 0;
    ck_assert_int_eq(eeh_study_optimize(&st, &o, &full, &err), EEH_OK);
    ck_assert_int_eq(r.counts.resumed + r.counts.simulated, full.counts.simulated);
    ck_assert(r.best.f == full.best.f);
    eeh_study_result_destroy(&r);
    eeh_study_result_destroy(&full);
}
END_TEST

START_TEST(full_disk_names_the_journal)
{
    /* the journal on a full disk (/dev/full): the study does not start */
    if (access("/dev/full", W_OK)) return;
    eeh_study st;
    load_text(&st, "full.ini", text);
    char dir[512], jp[600];
    tmp_dir(dir, sizeof dir, "devfull");
    char cmd[1200];
    snprintf(cmd, sizeof cmd, "rm -rf '%s' && mkdir -p '%s'", dir, dir);
    ck_assert_int_eq(system(cmd), 0);
    path_in(jp, sizeof jp, dir, "journal-optimize.tsv");
    ck_assert_int_eq(symlink("/dev/full", jp), 0);
    eeh_study_options o = {0};
    o.quiet = 1;
    o.out_dir = dir;
    eeh_study_result r;
    eeh_error err = {0};
    ck_assert_int_eq(eeh_study_optimize(&st, &o, &r, &err), EEH_E_IO);
    char want[800];
    snprintf(want, sizeof want, "%s: cannot write journal: %s", jp, strerror(ENOSPC));
    ck_assert_msg(!strcmp(err.msg, want), "%s", err.msg);
    eeh_study_result_destroy(&r);
}
END_TEST

START_TEST(second_study_on_the_same_out_is_refused)
{
    /* the lock held (as a running study holds it): a second study is
     * refused before it touches the journal; the CLI exits 1 with one line */
    eeh_study st;
    char dir[512], jp[600], lp[600], prob[512];
    eeh_study_result full;
    full_run(&st, dir, sizeof dir, "lock", &full);
    tmp_file(prob, sizeof prob, "journal.ini", text);
    path_in(jp, sizeof jp, dir, "journal-optimize.tsv");
    path_in(lp, sizeof lp, dir, ".eeh-lock");
    ck_assert_int_ne(access(lp, F_OK), 0); /* removed at the end of a study */
    size_t n0;
    char *j0 = slurp(jp, &n0);
    int fd = open(lp, O_RDWR | O_CREAT, 0666);
    ck_assert_int_ge(fd, 0);
    ck_assert_int_eq(flock(fd, LOCK_EX | LOCK_NB), 0);
    ck_assert_int_eq(write(fd, "4242\n", 5), 5);

    eeh_study_options o = {0};
    o.quiet = 1;
    o.out_dir = dir;
    eeh_study_result r;
    eeh_error err = {0};
    ck_assert_int_eq(eeh_study_optimize(&st, &o, &r, &err), EEH_E_IO);
    ck_assert_msg(strstr(err.msg, "output folder in use by another eeh study (pid 4242"), "%s", err.msg);
    eeh_study_result_destroy(&r);
    size_t n1;
    char *j1 = slurp(jp, &n1);
    ck_assert(n0 == n1 && !memcmp(j0, j1, n0)); /* untouched */
    free(j1);

    char cmd[2000];
    snprintf(cmd, sizeof cmd, "'%s' optimize '%s' --out '%s' --quiet 2>'%s/lock.stderr'", EEH_BIN, prob, dir, dir);
    int rc = system(cmd);
    ck_assert_int_eq(WEXITSTATUS(rc), 1);
    char ep[600];
    path_in(ep, sizeof ep, dir, "lock.stderr");
    char *e = slurp(ep, NULL);
    ck_assert_msg(!strncmp(e, "eeh: ", 5) && strstr(e, "in use by another eeh study") && count_char(e, strlen(e), '\n') == 1,
                  "%s", e);
    free(e);

    /* released (the holder ended, or was killed): the next study runs */
    close(fd);
    ck_assert_int_eq(eeh_study_optimize(&st, &o, &r, &err), EEH_OK);
    ck_assert(r.best.f == full.best.f);
    eeh_study_result_destroy(&r);
    free(j0);
    eeh_study_result_destroy(&full);
}
END_TEST

START_TEST(calibrate_takes_the_lock_too)
{
    /* `eeh calibrate` on a folder a running study holds: refused alike */
    char prob[512], dir[512], lp[600];
    tmp_file(prob, sizeof prob, "cal_lock.ini",
             "[run]\nkind = analytic\n[variable analytic.x]\nlower = 0\nupper = 1\n"
             "[target t]\nfigure = analytic_f\nvalue = 1\n");
    tmp_dir(dir, sizeof dir, "cal_lock");
    char cmd[1200];
    snprintf(cmd, sizeof cmd, "rm -rf '%s' && mkdir -p '%s'", dir, dir);
    ck_assert_int_eq(system(cmd), 0);
    path_in(lp, sizeof lp, dir, ".eeh-lock");
    int fd = open(lp, O_RDWR | O_CREAT, 0666);
    ck_assert_int_eq(flock(fd, LOCK_EX | LOCK_NB), 0);
    eeh_calibration *c;
    eeh_error err = {0};
    ck_assert_msg(eeh_calibration_create(&c, prob, &err) == EEH_OK, "%s", err.msg);
    eeh_study_options o = {0};
    o.quiet = 1;
    o.out_dir = dir;
    eeh_calibration_result r;
    ck_assert_int_eq(eeh_study_calibrate(c, &o, &r, &err), EEH_E_IO);
    ck_assert_msg(strstr(err.msg, "output folder in use by another eeh study"), "%s", err.msg);
    char jp[600];
    path_in(jp, sizeof jp, dir, "journal-calibrate.tsv");
    ck_assert_int_ne(access(jp, F_OK), 0);
    close(fd);
    ck_assert_msg(eeh_study_calibrate(c, &o, &r, &err) == EEH_OK, "%s", err.msg);
    eeh_calibration_result_destroy(&r);
    eeh_calibration_destroy(c);
}
END_TEST

START_TEST(bad_csv_is_an_input_error_up_front)
{
    /* a non-numeric CSV row: the study fails before its first evaluation
     * with the reader's FILE:LINE error, exit 2, and writes nothing (not
     * even its output folder) */
    char csv[512], prob[512], dir[512];
    tmp_file(csv, sizeof csv, "bad_profile.csv", "s,z\n0,0\n1,abc\n2,0\n");
    tmp_file(prob, sizeof prob, "badcsv.ini",
             "[irregularity]\nkind = csv\nfile = bad_profile.csv\n"
             "[eeh]\ncoupling = one_way\n[lever]\nratio = 10\nEI = 1.29e4\n"
             "[variable lever.EI]\nlower = 1.2e4\nupper = 1.31e4\n"
             "[objective]\nmaximize = paf\n"
             "[study]\nalgorithm = GN_DIRECT_L\nmaxeval = 5\nlocal = none\nslice_points = 0\n");
    tmp_dir(dir, sizeof dir, "badcsv_out");
    char cmd[2000];
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", dir);
    ck_assert_int_eq(system(cmd), 0);
    eeh_study st;
    eeh_error err = {0};
    ck_assert_int_eq(eeh_study_load(&st, prob, &err), EEH_OK);
    eeh_study_options o = {0};
    o.quiet = 1;
    o.out_dir = dir;
    eeh_study_result r;
    ck_assert_int_eq(eeh_study_optimize(&st, &o, &r, &err), EEH_E_INPUT);
    ck_assert_msg(!strncmp(err.msg, "bad_profile.csv:3: ", 19) || strstr(err.msg, "bad_profile.csv:3: "), "%s", err.msg);
    ck_assert_int_eq(r.counts.simulated, 0);
    eeh_study_result_destroy(&r);
    ck_assert_msg(access(dir, F_OK) != 0, "%s was left behind", dir); /* not even the folder */

    snprintf(cmd, sizeof cmd, "cd '%s' && '%s' optimize badcsv.ini --out '%s' --quiet 2>opt.stderr; echo $? >opt.rc",
             EEH_TEST_TMP, EEH_BIN, dir);
    ck_assert_int_eq(system(cmd), 0);
    char p[600];
    path_in(p, sizeof p, EEH_TEST_TMP, "opt.rc");
    char *rc = slurp(p, NULL);
    ck_assert_str_eq(rc, "2\n");
    path_in(p, sizeof p, EEH_TEST_TMP, "opt.stderr");
    char *e = slurp(p, NULL);
    ck_assert_msg(!strncmp(e, "eeh: ", 5) && strstr(e, "bad_profile.csv:3: ") && count_char(e, strlen(e), '\n') == 1, "%s", e);
    free(rc), free(e);
    ck_assert_msg(access(dir, F_OK) != 0, "%s was left behind", dir);
}
END_TEST

START_TEST(bad_csv_in_a_scenario_is_caught_up_front)
{
    /* the same for a scenario's own irregularity file: the error names the
     * problem line of the scenario and the CSV's line */
    char csv[512], text2[2048], prob[512];
    tmp_file(csv, sizeof csv, "bad_scen.csv", "s,z\n0,0\n1,0\n2,x\n");
    snprintf(text2, sizeof text2,
             "[eeh]\ncoupling = one_way\n[lever]\nratio = 10\nEI = 1.29e4\n"
             "[variable lever.EI]\nlower = 1.2e4\nupper = 1.31e4\n"
             "[objective]\nmaximize = paf\naggregate = mean\n"
             "[scenario rough]\nset = irregularity.kind=csv, irregularity.file=%s\n"
             "[scenario plain]\nset = irregularity.seed=2\n"
             "[study]\nalgorithm = GN_DIRECT_L\nmaxeval = 5\nlocal = none\nslice_points = 0\n",
             csv);
    tmp_file(prob, sizeof prob, "badscen.ini", text2);
    eeh_study st;
    eeh_error err = {0};
    ck_assert_msg(eeh_study_load(&st, prob, &err) == EEH_OK, "%s", err.msg);
    eeh_study_options o = {0};
    o.quiet = 1;
    eeh_study_result r;
    ck_assert_int_eq(eeh_study_optimize(&st, &o, &r, &err), EEH_E_INPUT);
    ck_assert_msg(strstr(err.msg, "badscen.ini:13: [scenario rough]: ") && strstr(err.msg, "bad_scen.csv:4: "), "%s", err.msg);
    ck_assert_int_eq(r.counts.simulated, 0);
    eeh_study_result_destroy(&r);
}
END_TEST

static eeh_status always_fails(void *user, const eeh_params *p, eeh_summary *s, eeh_error *err)
{
    (void)user, (void)p;
    eeh_summary_clear(s);
    return eeh_fail(err, EEH_E_DIVERGED, "test divergence everywhere");
}

START_TEST(no_success_writes_no_report)
{
    /* every evaluation fails: an error with the first failure's reason, no
     * report of NaNs (optimize and scan alike) */
    eeh_study st;
    load_text(&st, "nosuccess.ini",
              "[run]\nkind = analytic\n[variable analytic.x]\nlower = -3\nupper = 3\n"
              "[objective]\nminimize = analytic_f\n[scan]\npoints = 4\n"
              "[study]\nalgorithm = GN_DIRECT_L\nlocal = none\nmaxeval = 10\nslice_points = 0\n");
    char dir[512], p[600];
    tmp_dir(dir, sizeof dir, "nosuccess");
    char cmd[1200];
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", dir);
    ck_assert_int_eq(system(cmd), 0);
    eeh_study_options o = {0};
    o.quiet = 1;
    o.out_dir = dir;
    o.eval = always_fails;
    eeh_study_result r;
    eeh_error err = {0};
    ck_assert_int_eq(eeh_study_optimize(&st, &o, &r, &err), EEH_E_SOLVER);
    ck_assert_msg(strstr(err.msg, "no successful evaluation") && strstr(err.msg, "test divergence everywhere") &&
                      strstr(err.msg, "no report written"),
                  "%s", err.msg);
    eeh_study_result_destroy(&r);
    path_in(p, sizeof p, dir, "report.json");
    ck_assert_int_ne(access(p, F_OK), 0);
    path_in(p, sizeof p, dir, "report.md");
    ck_assert_int_ne(access(p, F_OK), 0);
    ck_assert_int_eq(eeh_study_scan(&st, &o, &r, &err), EEH_E_SOLVER);
    ck_assert_msg(strstr(err.msg, "4 failed"), "%s", err.msg);
    eeh_study_result_destroy(&r);
    path_in(p, sizeof p, dir, "scan.json");
    ck_assert_int_ne(access(p, F_OK), 0);
}
END_TEST


/* A v3 journal as eeh before v3 (format v2) wrote it: "v2" in line 1, the
 * summary's wall_time column in its place (value w), each checksum anew. */
static char *as_v2(const char *v3, const char *w)
{
    size_t nf;
    const eeh_summary_info *t = eeh_summary_table(&nf);
    size_t before = 0; /* summary figures before wall_time */
    while (before < nf && strcmp(t[before].name, "wall_time")) before++;
    ck_assert_uint_lt(before, nf);
    size_t cap = strlen(v3) * 2 + 4096, n = 0;
    char *out = malloc(cap);
    const char *p = v3;
    int nvar = 0;
    for (int k = 1; *p; k++) {
        const char *nl = strchr(p, '\n');
        size_t len = (size_t)(nl - p);
        if (k == 1) {
            ck_assert(!strncmp(p, "# eeh journal v3 ", 17));
            memcpy(out + n, p, len + 1);
            out[n + 15] = '2';
            n += len + 1;
            p = nl + 1;
            continue;
        }
        if (k == 2) /* the design variables: the x: columns */
            for (const char *c = strstr(p, "\tx:"); c && c < nl; c = strstr(c + 1, "\tx:")) nvar++;
        /* up to the tab before the wall_time column: seq, status, x..., the figures before it */
        size_t col = 2 + (size_t)nvar + before, c = 0, i = 0;
        for (; i < len && c < col; i++) c += p[i] == '\t';
        size_t start = n;
        const char *ins = k == 2 ? "wall_time\t" : w;
        memcpy(out + n, p, i), n += i;
        memcpy(out + n, ins, strlen(ins)), n += strlen(ins);
        if (k > 2) out[n++] = '\t';
        const char *last = k == 2 ? nl : p + len - 17; /* a record: the checksum is remade */
        memcpy(out + n, p + i, (size_t)(last - (p + i))), n += (size_t)(last - (p + i));
        if (k > 2) n += (size_t)snprintf(out + n, cap - n, "\t%016llx", (unsigned long long)eeh_fnv1a64(out + start, n - start, 0));
        out[n++] = '\n';
        p = nl + 1;
    }
    out[n] = '\0';
    return out;
}

static size_t nth_line(const char *text, int k) /* offset of line k (1-based) */
{
    const char *p = text;
    for (int i = 1; i < k; i++) p = strchr(p, '\n') + 1;
    return (size_t)(p - text);
}

START_TEST(v2_journal_resumed_and_continued)
{
    /* A journal of format v2 (eeh before v3: the summary's wall_time column
     * too), cut after 41 of the 1681 records of a scan: resumed (41 designs
     * from it, none bad) and continued in v2 (the file is then the whole v2
     * journal, byte for byte: the analytic run's wall_time is 0); a second
     * resume takes all 1681. A fresh run writes v3: no wall_time column. */
    const char *text = "[run]\nkind = analytic\n"
                       "[variable analytic.x]\nlower = -3\nupper = 3\n"
                       "[variable analytic.y]\nlower = -3\nupper = 3\n"
                       "[objective]\nminimize = analytic_f\n[scan]\npoints = 41\n";
    eeh_study st;
    load_text(&st, "v2.ini", text);
    char d3[512], d2[512], jp[600], cmd[2000];
    tmp_dir(d3, sizeof d3, "v3");
    tmp_dir(d2, sizeof d2, "v2");
    snprintf(cmd, sizeof cmd, "rm -rf '%s' '%s' && mkdir -p '%s'", d3, d2, d2);
    ck_assert_int_eq(system(cmd), 0);
    eeh_error err = {0};
    eeh_study_options o = {0};
    o.quiet = 1;
    o.out_dir = d3;
    eeh_study_result r;
    ck_assert_msg(eeh_study_scan(&st, &o, &r, &err) == EEH_OK, "%s", err.msg);
    eeh_study_result_destroy(&r);
    path_in(jp, sizeof jp, d3, "journal-scan.tsv");
    size_t n3;
    char *j3 = slurp(jp, &n3);
    ck_assert(!strncmp(j3, "# eeh journal v3 command=scan problem=v2 hash=", 46));
    const char *h3 = strchr(j3, '\n') + 1;
    ck_assert(!strstr(h3, "wall_time") || strstr(h3, "wall_time") > strchr(h3, '\n'));
    ck_assert_int_eq((long)count_char(j3, n3, '\n'), 2 + 1681);
    char *v2 = as_v2(j3, "0");
    size_t header = nth_line(v2, 3), cut = nth_line(v2, 3 + 41);

    /* cut inside a v2 header: started afresh, as for v3 */
    for (size_t k = 0; k < header; k += 37) {
        study_engine *e;
        eeh_study_options oe = {0};
        oe.quiet = 1;
        ck_assert_int_eq(study_engine_create(&e, &st, &oe, "scan", NULL, 0, &err), EEH_OK);
        study_journal_scan js;
        ck_assert_msg(study_journal_parse(e, "j", v2, k, &js, &err) == EEH_OK, "cut at %zu: %s", k, err.msg);
        ck_assert_int_eq(js.cut, k > 0);
        ck_assert_int_eq(study_counts(e).resumed, 0);
        study_engine_destroy(e);
    }

    path_in(jp, sizeof jp, d2, "journal-scan.tsv");
    spit(jp, v2, cut);
    o.out_dir = d2;
    o.resume = 1;
    ck_assert_msg(eeh_study_scan(&st, &o, &r, &err) == EEH_OK, "%s", err.msg);
    ck_assert_int_eq(r.counts.resumed, 41);
    ck_assert_int_eq(r.counts.journal_bad, 0);
    ck_assert_int_eq(r.counts.simulated, 1681 - 41);
    eeh_study_result_destroy(&r);
    size_t n2;
    char *j2 = slurp(jp, &n2);
    ck_assert_msg(n2 == strlen(v2) && !memcmp(j2, v2, n2), "the continued v2 journal is not the whole v2 journal");
    ck_assert_msg(eeh_study_scan(&st, &o, &r, &err) == EEH_OK, "%s", err.msg);
    ck_assert_int_eq(r.counts.resumed, 1681);
    ck_assert_int_eq(r.counts.journal_bad, 0);
    ck_assert_int_eq(r.counts.simulated, 0);
    eeh_study_result_destroy(&r);
    free(j3), free(v2), free(j2);
}
END_TEST

int main(void)
{
    Suite *s = suite_create("study_journal");
    TCase *tc = tcase_create("core");
    tcase_add_test(tc, cut_at_every_byte);
    tcase_add_test(tc, v2_journal_resumed_and_continued);
    tcase_add_test(tc, bad_records_are_skipped);
    tcase_add_test(tc, bad_records_reported_on_stderr);
    tcase_add_test(tc, write_error_stops_the_study);
    tcase_add_test(tc, full_disk_names_the_journal);
    tcase_add_test(tc, second_study_on_the_same_out_is_refused);
    tcase_add_test(tc, calibrate_takes_the_lock_too);
    tcase_add_test(tc, bad_csv_is_an_input_error_up_front);
    tcase_add_test(tc, bad_csv_in_a_scenario_is_caught_up_front);
    tcase_add_test(tc, no_success_writes_no_report);
    suite_add_tcase(s, tc);
    SRunner *sr = srunner_create(s);
    srunner_run_all(sr, CK_NORMAL);
    int failed = srunner_ntests_failed(sr);
    srunner_free(sr);
    return failed ? 1 : 0;
}
