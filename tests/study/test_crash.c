/* test_crash.c: `eeh optimize` killed by SIGKILL 20 times, each time
 * followed by `--resume`, ends with the same optimum and the same set of
 * journal records as an uninterrupted run, and no design journaled twice
 * (issue #7, "Keep them out").
 *
 * The study is the analytic one (run.kind = analytic, eight starts on two
 * threads, ~6300 evaluations, ~0.4 s uninterrupted) run through the real
 * binary. The kill moments are seeded (eeh_rng, seed 7): kill k comes once
 * the journal has grown past byte header + (k + u_k) / 21 of the full
 * journal's records, u_k uniform in [0, 1), so the 20 kills are spread over
 * the whole study whatever the machine's load; the parent polls the
 * journal's size every 50 us and sends SIGKILL (it lands a few records
 * later: the exact byte is the scheduler's, which is the point). The
 * records are compared without their seq (and so checksum) columns: with
 * two threads, the order in which the two starts' designs are numbered is
 * the scheduler's too; the set of designs and their values is not.
 * Also: a second study on the same --out while the first runs is refused.
 *
 * And a robust optimize (issue 20, "keep them out"): five scenarios, the
 * nominal comparison (its own study and journal in OUT/nominal/) and the
 * slices, killed 20 times at seeded points of both journals' combined
 * growth, each time resumed: the final report.json equals the
 * uninterrupted one except the facts of the run (times, and how the
 * evaluations split into simulated / resumed / cache hits:
 * study_report_facts), and history.csv and the nominal study's report
 * likewise.
 *
 * And `eeh calibrate` the same way (issue 20 item 2: calibrate on the engine's
 * journal): an analytic calibration (three targets, two starts of CRS2 +
 * SBPLX, ~1400 designs, ~0.8 s), 20 seeded kills (seed 8) and --resume:
 * calibrate evaluates one design at a time (its targets are the batch), so
 * the resumed journal is the uninterrupted one byte for byte, and the fit
 * (parameters, cost) bit for bit. */
#include <signal.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include "eeh/irregularity.h"
#include "study_test.h"

static const char *text = "[run]\nkind = analytic\n"
                          "[variable analytic.x]\nlower = -3\nupper = 3\n"
                          "[variable analytic.y]\nlower = -3\nupper = 3\n"
                          "[objective]\nminimize = analytic_f\n"
                          "[study]\nalgorithm = GN_CRS2_LM\nlocal = LN_SBPLX\nmaxeval = 4000\nlocal_maxeval = 1000\n"
                          "starts = 8\nthreads = 2\nseed = 11\nslice_points = 0\n";

static const char *robust = "[run]\nkind = analytic\n"
                            "[variable analytic.x]\nlower = -2\nupper = 12\n"
                            "[variable analytic.y]\nlower = -3\nupper = 3\n"
                            "[objective]\nminimize = analytic_q\naggregate = mean\n"
                            "[scenarios]\nvary = analytic.s: 0 1 3 6 10\nnominal = yes\n"
                            "[study]\nalgorithm = GN_CRS2_LM\nlocal = LN_SBPLX\nmaxeval = 400\nlocal_maxeval = 200\n"
                            "starts = 6\nthreads = 2\nseed = 3\nslice_points = 5\n";

static const char *cal_text = "[run]\nkind = analytic\n"
                              "[variable analytic.x]\nlower = -3\nupper = 3\n"
                              "[variable analytic.y]\nlower = -3\nupper = 3\n"
                              "[target a]\nfigure = analytic_f\nvalue = 3\n"
                              "[target b]\nfigure = analytic_q\nvalue = 0.5\n"
                              "[target c]\nfigure = analytic_f\nset = analytic.s=0.5\nvalue = 4\n"
                              "[study]\nalgorithm = GN_CRS2_LM\nlocal = LN_SBPLX\nmaxeval = 3000\nlocal_maxeval = 1000\n"
                              "starts = 2\nthreads = 2\nseed = 11\n";

static pid_t start_cmd(const char *command, const char *prob, const char *dir, int resume)
{
    pid_t pid = fork();
    ck_assert_int_ge(pid, 0);
    if (pid == 0) {
        if (!freopen("/dev/null", "w", stdout)) _exit(98);
        if (resume) execl(EEH_BIN, EEH_BIN, command, prob, "--out", dir, "--quiet", "--resume", (char *)NULL);
        else execl(EEH_BIN, EEH_BIN, command, prob, "--out", dir, "--quiet", (char *)NULL);
        _exit(99);
    }
    return pid;
}

static pid_t start(const char *prob, const char *dir, int resume) { return start_cmd("optimize", prob, dir, resume); }

static int finish(pid_t pid)
{
    int ws;
    ck_assert_int_eq(waitpid(pid, &ws, 0), pid);
    return ws;
}

static long fsize(const char *path)
{
    struct stat sb;
    return stat(path, &sb) ? 0 : (long)sb.st_size;
}

/* Twenty seeded kill -9s of `eeh COMMAND PROB --out PART` (resumed after the
 * first), each once size(watched) -- the growth of its journal(s) -- passes
 * a seeded byte between header and total (or, when an earlier kill landed
 * past it, a byte ahead of where it is, so every run is killed somewhere);
 * then a final --resume that must succeed. Returns how many runs SIGKILL
 * ended (a run may rarely end between the target and the signal). */
static int kill_twenty_times(const char *command, const char *prob, const char *part, const char *watched,
                             long (*size)(const char *), unsigned seed, long header, long total)
{
    eeh_rng rng;
    eeh_rng_seed(&rng, seed);
    int kills = 0, ws = 0;
    for (int k = 0; k < 20; k++) {
        long target = header + (long)((double)(total - header) * (k + eeh_rng_uniform(&rng)) / 21.0), now = size(watched);
        if (now >= target) target = now + (total - now) / (2 * (21 - k));
        pid_t pid = start_cmd(command, prob, part, k > 0 || now > 0);
        int exited = 0;
        while (size(watched) < target) {
            if (waitpid(pid, &ws, WNOHANG) == pid) {
                exited = 1;
                break;
            }
            struct timespec ts = {0, 50000};
            nanosleep(&ts, NULL);
        }
        ck_assert_msg(!exited, "%s run %d ended (status %d) before %s reached byte %ld", command, k, ws, watched, target);
        kill(pid, SIGKILL);
        ws = finish(pid);
        if (WIFSIGNALED(ws) && WTERMSIG(ws) == SIGKILL) kills++;
    }
    ws = finish(start_cmd(command, prob, part, 1));
    ck_assert_msg(WIFEXITED(ws) && WEXITSTATUS(ws) == 0, "%s final resume: status %d", command, ws);
    return kills;
}

/* The whole file (io_testutil.h's read_text); fails the test if it cannot be read. */
static char *slurp(const char *path)
{
    char *d = read_text(path);
    ck_assert_msg(d != NULL, "%s", path);
    return d;
}

static int cmp_long(const void *a, const void *b)
{
    long x = *(const long *)a, y = *(const long *)b;
    return (x > y) - (x < y);
}

static int cmp_str(const void *a, const void *b) { return strcmp(*(char *const *)a, *(char *const *)b); }

/* The records of a journal without seq and checksum, sorted; *n of them.
 * Checks that every line is whole and that no seq repeats. */
static char **records(const char *path, size_t *n)
{
    char *j = slurp(path);
    size_t cap = 4096, m = 0;
    char **r = malloc(cap * sizeof *r);
    long *seqs = malloc(cap * sizeof *seqs);
    char *p = strchr(strchr(j, '\n') + 1, '\n') + 1;
    while (*p) {
        char *nl = strchr(p, '\n');
        if (!nl) ck_abort_msg("journal ends inside a record");
        *nl = '\0';
        char *tab = strchr(p, '\t'), *last = strrchr(p, '\t');
        if (!tab || last <= tab) ck_abort_msg("not a record: %s", p);
        *last = '\0';
        if (m == cap) {
            cap *= 2;
            r = realloc(r, cap * sizeof *r);
            seqs = realloc(seqs, cap * sizeof *seqs);
        }
        seqs[m] = strtol(p, NULL, 10);
        r[m++] = strdup(tab + 1);
        p = nl + 1;
    }
    qsort(r, m, sizeof *r, cmp_str);
    /* seq unique (plain comparisons: a Check assertion per pair is slow) */
    qsort(seqs, m, sizeof *seqs, cmp_long);
    for (size_t i = 1; i < m; i++)
        if (seqs[i] == seqs[i - 1]) ck_abort_msg("seq %ld journaled twice", seqs[i]);
    free(seqs);
    free(j);
    *n = m;
    return r;
}

static void optimum(const char *dir, double *x, double *y, double *f)
{
    json_t *j = load_json(dir, "report.json");
    json_t *o = json_object_get(j, "optimum");
    *x = json_number_value(json_object_get(json_object_get(o, "x"), "analytic.x"));
    *y = json_number_value(json_object_get(json_object_get(o, "x"), "analytic.y"));
    *f = json_number_value(json_object_get(json_object_get(o, "objective"), "value"));
    ck_assert(!json_is_true(json_object_get(j, "interrupted")));
    json_decref(j);
}

START_TEST(killed_twenty_times_then_resumed)
{
    char prob[512], full[512], part[512], jfull[600], jpart[600], cmd[1200];
    tmp_file(prob, sizeof prob, "crash.ini", text);
    tmp_dir(full, sizeof full, "crash_full");
    tmp_dir(part, sizeof part, "crash_part");
    snprintf(cmd, sizeof cmd, "rm -rf '%s' '%s'", full, part);
    ck_assert_int_eq(system(cmd), 0);
    snprintf(jfull, sizeof jfull, "%s/journal-optimize.tsv", full);
    snprintf(jpart, sizeof jpart, "%s/journal-optimize.tsv", part);

    int ws = finish(start(prob, full, 0));
    ck_assert_msg(WIFEXITED(ws) && WEXITSTATUS(ws) == 0, "uninterrupted run: status %d", ws);
    long total = fsize(jfull);
    char *jf = slurp(jfull);
    long header = (long)(strchr(strchr(jf, '\n') + 1, '\n') - jf) + 1;
    free(jf);

    ck_assert_int_ge(kill_twenty_times("optimize", prob, part, jpart, fsize, 7, header, total), 15);

    double x1, y1, f1, x2, y2, f2;
    optimum(full, &x1, &y1, &f1);
    optimum(part, &x2, &y2, &f2);
    ck_assert(x1 == x2 && y1 == y2 && f1 == f2); /* bit for bit */

    size_t n1, n2;
    char **r1 = records(jfull, &n1), **r2 = records(jpart, &n2);
    ck_assert_uint_eq(n1, n2);
    for (size_t i = 0; i < n1; i++) {
        if (strcmp(r1[i], r2[i])) ck_abort_msg("record %zu differs:\n%s\n%s", i, r1[i], r2[i]);
        if (i && !strcmp(r2[i - 1], r2[i])) ck_abort_msg("design journaled twice: %s", r2[i]);
    }
    for (size_t i = 0; i < n1; i++) free(r1[i]), free(r2[i]);
    free(r1), free(r2);
    char lock[600];
    snprintf(lock, sizeof lock, "%s/.eeh-lock", part);
    ck_assert_int_ne(access(lock, F_OK), 0); /* the final run removed the stale lock file */
}
END_TEST

START_TEST(calibrate_killed_twenty_times_then_resumed)
{
    char prob[512], full[512], part[512], jfull[600], jpart[600], cmd[1200];
    tmp_file(prob, sizeof prob, "crash_cal.ini", cal_text);
    tmp_dir(full, sizeof full, "crash_cal_full");
    tmp_dir(part, sizeof part, "crash_cal_part");
    snprintf(cmd, sizeof cmd, "rm -rf '%s' '%s'", full, part);
    ck_assert_int_eq(system(cmd), 0);
    snprintf(jfull, sizeof jfull, "%s/journal-calibrate.tsv", full);
    snprintf(jpart, sizeof jpart, "%s/journal-calibrate.tsv", part);
    int ws = finish(start_cmd("calibrate", prob, full, 0));
    ck_assert_msg(WIFEXITED(ws) && WEXITSTATUS(ws) == 0, "uninterrupted run: status %d", ws);
    long total = fsize(jfull);
    char *jf = slurp(jfull);
    long header = (long)(strchr(strchr(jf, '\n') + 1, '\n') - jf) + 1;
    ck_assert_int_ge(kill_twenty_times("calibrate", prob, part, jpart, fsize, 8, header, total), 15);
    char *jp = slurp(jpart);
    ck_assert_msg(!strcmp(jf, jp), "the resumed journal differs from the uninterrupted one");
    free(jf), free(jp);
    json_t *a = load_json(full, "calibration.json"), *b = load_json(part, "calibration.json");
    ck_assert(!json_is_true(json_object_get(b, "interrupted")));
    ck_assert(json_number_value(json_object_get(a, "cost")) == json_number_value(json_object_get(b, "cost")));
    ck_assert(json_equal(json_object_get(a, "parameters"), json_object_get(b, "parameters")));
    ck_assert(json_equal(json_object_get(a, "targets"), json_object_get(b, "targets")));
    ck_assert(json_equal(json_object_get(a, "history"), json_object_get(b, "history")));
    json_decref(a), json_decref(b);
}
END_TEST

START_TEST(two_studies_on_one_out)
{
    /* the second `eeh optimize --out SAME`, started while the first runs, is
     * refused (exit 1, one line); the first ends normally with a journal of
     * whole, distinct records, the same as an uninterrupted run's */
    char prob[512], full[512], dir[512], jdir[600], jfull[600], errp[600], cmd[2400];
    tmp_file(prob, sizeof prob, "crash.ini", text);
    tmp_dir(full, sizeof full, "crash_full");
    tmp_dir(dir, sizeof dir, "twice");
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", dir);
    ck_assert_int_eq(system(cmd), 0);
    snprintf(jdir, sizeof jdir, "%s/journal-optimize.tsv", dir);
    snprintf(jfull, sizeof jfull, "%s/journal-optimize.tsv", full);
    if (access(jfull, F_OK)) ck_assert_int_eq(WEXITSTATUS(finish(start(prob, full, 0))), 0);
    pid_t first = start(prob, dir, 0);
    while (fsize(jdir) < 20000) { /* running: past its header and some records */
        int ws;
        ck_assert_msg(waitpid(first, &ws, WNOHANG) == 0, "the first study ended early");
        struct timespec ts = {0, 50000};
        nanosleep(&ts, NULL);
    }
    snprintf(errp, sizeof errp, "%s.stderr", dir);
    snprintf(cmd, sizeof cmd, "'%s' optimize '%s' --out '%s' --quiet >/dev/null 2>'%s'", EEH_BIN, prob, dir, errp);
    int rc = system(cmd);
    int ws = finish(first);
    ck_assert_msg(WIFEXITED(ws) && WEXITSTATUS(ws) == 0, "first: status %d", ws);
    ck_assert_int_eq(WEXITSTATUS(rc), 1);
    char *e = slurp(errp);
    ck_assert_msg(!strncmp(e, "eeh: ", 5) && strstr(e, "output folder in use by another eeh study (pid ") &&
                      strchr(e, '\n') == e + strlen(e) - 1,
                  "%s", e);
    free(e);
    size_t n1, n2;
    char **r1 = records(jfull, &n1), **r2 = records(jdir, &n2);
    ck_assert_uint_eq(n1, n2);
    for (size_t i = 0; i < n1; i++)
        if (strcmp(r1[i], r2[i])) ck_abort_msg("record %zu differs:\n%s\n%s", i, r1[i], r2[i]);
    for (size_t i = 0; i < n1; i++) free(r1[i]), free(r2[i]);
    free(r1), free(r2);
}
END_TEST


/* bytes of DIR's journals: the study's and its nominal study's */
static long journals(const char *dir)
{
    char a[700], b[700];
    snprintf(a, sizeof a, "%s/journal-optimize.tsv", dir);
    snprintf(b, sizeof b, "%s/nominal/journal-optimize.tsv", dir);
    return fsize(a) + fsize(b);
}

START_TEST(robust_killed_twenty_times_then_resumed)
{
    char prob[512], full[512], part[512], cmd[1200];
    tmp_file(prob, sizeof prob, "crash_robust.ini", robust);
    tmp_dir(full, sizeof full, "crash_robust_full");
    tmp_dir(part, sizeof part, "crash_robust_part");
    snprintf(cmd, sizeof cmd, "rm -rf '%s' '%s'", full, part);
    ck_assert_int_eq(system(cmd), 0);
    int ws = finish(start(prob, full, 0));
    ck_assert_msg(WIFEXITED(ws) && WEXITSTATUS(ws) == 0, "uninterrupted run: status %d", ws);
    long total = journals(full);
    int kills = kill_twenty_times("optimize", prob, part, part, journals, 17, 0, total);
    ck_assert_int_ge(kills, 15);
    printf("robust optimize: %d kills, journals %ld bytes\n", kills, total);

    char *want = study_report_facts(full), *got = study_report_facts(part);
    study_same_text("report.json", want, got);
    free(want), free(got);
    want = dir_text(full, "history.csv"), got = dir_text(part, "history.csv");
    study_same_text("history.csv", want, got);
    free(want), free(got);
    char nf[560], np[560];
    snprintf(nf, sizeof nf, "%s/nominal", full);
    snprintf(np, sizeof np, "%s/nominal", part);
    want = study_report_facts(nf), got = study_report_facts(np);
    study_same_text("nominal/report.json", want, got);
    free(want), free(got);
    json_t *j = load_json(part, "report.json");
    ck_assert(json_is_false(json_object_get(j, "interrupted")));
    ck_assert(json_is_object(json_object_get(json_object_get(j, "scenarios"), "nominal"))); /* the comparison ran */
    json_decref(j);
}
END_TEST

int main(void)
{
    Suite *s = suite_create("study_crash");
    TCase *tc = tcase_create("core");
    tcase_add_test(tc, killed_twenty_times_then_resumed);
    tcase_add_test(tc, two_studies_on_one_out);
    tcase_add_test(tc, robust_killed_twenty_times_then_resumed);
    tcase_add_test(tc, calibrate_killed_twenty_times_then_resumed);
    suite_add_tcase(s, tc);
    SRunner *sr = srunner_create(s);
    srunner_run_all(sr, CK_NORMAL);
    int failed = srunner_ntests_failed(sr);
    srunner_free(sr);
    return failed ? 1 : 0;
}
