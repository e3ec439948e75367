/* test_calibrate_journal.c: `eeh calibrate` on the study engine (issue 20
 * items 2, 3, 10, 16, 17, 18; issue 21's "calibrate on the engine").
 *
 * - the journal is the engine's v3 (checksummed records, columns t:TARGET),
 *   --resume replays it bit for bit; a record edited to the targets' values
 *   (before: `cost = 0`, exit 0) is refused naming its line and the fit is
 *   the uninterrupted one; a v1 journal of the eeh before is refused;
 * - a journal write error (RLIMIT_FSIZE) stops the study with one line and
 *   no report (before: the search ran to the end, exit 0), and --resume
 *   finishes it with the uninterrupted fit;
 * - the fit is the best design evaluated (before: a design the
 *   sensitivity's differences found could be better than the reported fit);
 *   a weight-0 target shows its miss, "report only", no "-0.0000";
 * - nothing successful / maxtime spent: one `eeh:` line with the reason,
 *   no report (before: "eeh calibrate: no successful evaluation; report in
 *   o/" and a report; maxtime: exit 130 and a 0-design report);
 * - [traffic] is used by a target on energy_per_day (before: ignored; the
 *   figure was NAN);
 * - `eeh check` of a calibration works from another directory (before:
 *   "cannot open problem file").
 * The problems are the analytic run kind (shifted Rastrigin f, q = (x -
 * s)^2; src/sim/evaluate.c): cheap, deterministic. */
#include <errno.h>
#include <fcntl.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include "study_test.h"

static const char *text2 = "[run]\nkind = analytic\n"
                           "[variable analytic.x]\nlower = 0\nupper = 1\n"
                           "[variable analytic.y]\nlower = -1\nupper = 0\n"
                           "[target a]\nfigure = analytic_f\nvalue = 0.5\n"
                           "[target b]\nfigure = analytic_q\nvalue = 0.2\n"
                           "[target r]\nfigure = analytic_f\nvalue = 100\nweight = 0\n"
                           "[study]\nalgorithm = GN_DIRECT_L\nmaxeval = 40\nlocal = LN_BOBYQA\nlocal_maxeval = 30\n";

static eeh_calibration *cal_load(const char *name, const char *text, char *path, size_t n)
{
    tmp_file(path, n, name, text);
    eeh_error err = {0};
    eeh_calibration *c = NULL;
    ck_assert_msg(eeh_calibration_create(&c, path, &err) == EEH_OK, "%s", err.msg);
    return c;
}

static void fresh(const char *dir)
{
    char cmd[800];
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", dir);
    ck_assert_int_eq(system(cmd), 0);
}

static size_t lines_of(const char *s)
{
    size_t n = 0;
    for (; *s; s++) n += *s == '\n';
    return n;
}

/* Run the CLI: argv after `eeh`, stdout and stderr into files; returns the exit status. */
static int run_cli(const char *out, const char *errf, const char *cwd, const char *const *args, rlim_t fsize)
{
    pid_t pid = fork();
    ck_assert_int_ge(pid, 0);
    if (pid == 0) {
        if (fsize) {
            struct rlimit rl = {fsize, fsize};
            setrlimit(RLIMIT_FSIZE, &rl);
        }
        int fo = open(out, O_WRONLY | O_CREAT | O_TRUNC, 0666), fe = open(errf, O_WRONLY | O_CREAT | O_TRUNC, 0666);
        if (fo < 0 || fe < 0) _exit(97);
        dup2(fo, 1), dup2(fe, 2);
        if (cwd && chdir(cwd)) _exit(96);
        const char *argv[16] = {EEH_BIN};
        int k = 1;
        for (; args[k - 1] && k < 15; k++) argv[k] = args[k - 1];
        argv[k] = NULL;
        execv(EEH_BIN, (char *const *)argv);
        _exit(99);
    }
    int ws;
    ck_assert_int_eq(waitpid(pid, &ws, 0), pid);
    ck_assert_msg(WIFEXITED(ws), "status %d", ws);
    return WEXITSTATUS(ws);
}

START_TEST(journal_is_v3_and_resume_replays_it)
{
    char prob[512], dir[512];
    eeh_calibration *c = cal_load("cj_v3.ini", text2, prob, sizeof prob);
    tmp_dir(dir, sizeof dir, "cj_v3");
    fresh(dir);
    eeh_study_options o = {0};
    o.quiet = 1, o.out_dir = dir;
    eeh_calibration_result *r = malloc(2 * sizeof *r);
    eeh_error err = {0};
    ck_assert_msg(eeh_study_calibrate(c, &o, &r[0], &err) == EEH_OK, "%s", err.msg);
    char *j = dir_text(dir, "journal-calibrate.tsv");
    char want[200];
    snprintf(want, sizeof want, "# eeh journal v3 command=calibrate problem=cj_v3 hash=%016llx\n",
             (unsigned long long)eeh_calibration_study(c)->problem_hash);
    ck_assert_msg(!strncmp(j, want, strlen(want)), "%.200s", j);
    const char *l2 = strchr(j, '\n') + 1;
    const char *h2 = "seq\tstatus\tx:analytic.x\tx:analytic.y\tt:a\tt:b\tt:r\treason\tfnv1a64\n";
    ck_assert_msg(!strncmp(l2, h2, strlen(h2)), "%.200s", l2);
    ck_assert_uint_eq(lines_of(j), 2 + (size_t)r[0].counts.simulated);
    free(j);
    /* --resume: every design from the journal, the same fit bit for bit */
    o.resume = 1;
    ck_assert_msg(eeh_study_calibrate(c, &o, &r[1], &err) == EEH_OK, "%s", err.msg);
    ck_assert_int_eq(r[1].counts.simulated, 0);
    ck_assert_int_eq(r[1].counts.resumed, r[0].counts.simulated);
    ck_assert_int_eq(r[1].counts.journal_bad, 0);
    ck_assert(r[0].best.cost == r[1].best.cost && r[0].best.x[0] == r[1].best.x[0] && r[0].best.x[1] == r[1].best.x[1]);
    eeh_calibration_result_destroy(&r[0]), eeh_calibration_result_destroy(&r[1]);
    free(r);
    eeh_calibration_destroy(c);
}
END_TEST

START_TEST(edited_record_is_refused_naming_its_line)
{
    /* record 3 (line 5) edited to the targets' values, checksum kept: before,
     * the v1 journal gave `cost = 0` and exit 0 */
    char prob[512], dir[512], full[512], jp[4200], outp[4200], errp[4200];
    eeh_calibration *c = cal_load("cj_edit.ini", text2, prob, sizeof prob);
    tmp_dir(dir, sizeof dir, "cj_edit");
    tmp_dir(full, sizeof full, "cj_edit_full");
    fresh(dir), fresh(full);
    const char *a1[] = {"calibrate", prob, "--out", full, "--quiet", NULL};
    ck_assert_int_eq(run_cli(tmp_path("cj_edit.out"), tmp_path("cj_edit.err"), NULL, a1, 0), 0);
    char *j = dir_text(full, "journal-calibrate.tsv");
    /* line 5: seq 3; its fitted values become 0.5, 0.2, 100 */
    char *p = j;
    for (int k = 0; k < 4; k++) p = strchr(p, '\n') + 1;
    char *end = strchr(p, '\n'), *col = p;
    for (int k = 0; k < 4; k++) col = strchr(col, '\t') + 1; /* seq status x y */
    char *rest = col;
    for (int k = 0; k < 3; k++) rest = strchr(rest, '\t') + 1; /* past a b r */
    snprintf(jp, sizeof jp, "%s/journal-calibrate.tsv", dir);
    ck_assert_int_eq(eeh_mkdir_p(dir, NULL), EEH_OK);
    FILE *f = fopen(jp, "wb");
    fwrite(j, 1, (size_t)(col - j), f);
    fputs("0.5\t0.20000000000000001\t100\t", f);
    fwrite(rest, 1, strlen(rest), f);
    fclose(f);
    (void)end;
    free(j);
    snprintf(outp, sizeof outp, "%s", tmp_path("cj_edit2.out"));
    snprintf(errp, sizeof errp, "%s", tmp_path("cj_edit2.err"));
    const char *a2[] = {"calibrate", prob, "--out", dir, "--resume", NULL};
    ck_assert_int_eq(run_cli(outp, errp, NULL, a2, 0), 0);
    char *e = read_text(errp);
    char want[4400];
    snprintf(want, sizeof want, "eeh: %s:5: checksum mismatch; 1 bad journal record(s) skipped", jp);
    ck_assert_msg(strstr(e, want), "got: %s\nwant: %s", e, want);
    free(e);
    char *o = read_text(outp);
    ck_assert_msg(!strstr(o, "cost = 0\n") && !strstr(o, "cost = 0;"), "%s", o);
    free(o);
    /* the fit is the uninterrupted one */
    json_t *x = load_json(full, "calibration.json"), *y = load_json(dir, "calibration.json");
    ck_assert(json_number_value(json_object_get(x, "cost")) == json_number_value(json_object_get(y, "cost")));
    ck_assert(json_equal(json_object_get(x, "parameters"), json_object_get(y, "parameters")));
    ck_assert_int_eq(json_integer_value(json_object_get(json_object_get(y, "evaluations"), "resumed")),
                     json_integer_value(json_object_get(json_object_get(x, "evaluations"), "designs")) - 1);
    json_decref(x), json_decref(y);
    eeh_calibration_destroy(c);
}
END_TEST

START_TEST(old_journal_is_refused_on_resume)
{
    char prob[512], dir[512], jp[4200];
    eeh_calibration *c = cal_load("cj_v1.ini", text2, prob, sizeof prob);
    tmp_dir(dir, sizeof dir, "cj_v1");
    fresh(dir);
    ck_assert_int_eq(eeh_mkdir_p(dir, NULL), EEH_OK);
    snprintf(jp, sizeof jp, "%s/journal-calibrate.tsv", dir);
    char v1[400];
    snprintf(v1, sizeof v1,
             "# eeh journal v1 command=calibrate problem=cj_v1 hash=%016llx\n"
             "seq\tstatus\tx:analytic.x\tx:analytic.y\tt:a\tt:b\tt:r\treason\n1\tok\t0.5\t-0.5\t0.5\t0.2\t100\t\n",
             (unsigned long long)eeh_calibration_study(c)->problem_hash);
    write_text(jp, v1);
    eeh_study_options o = {0};
    o.quiet = 1, o.out_dir = dir, o.resume = 1;
    eeh_calibration_result *r = malloc(sizeof *r);
    eeh_error err = {0};
    ck_assert_int_eq(eeh_study_calibrate(c, &o, r, &err), EEH_E_INPUT);
    ck_assert_msg(strstr(err.msg, "journal-calibrate.tsv:1: journal of an older eeh (v1, without per-record checksums) "
                                  "cannot be resumed"),
                  "%s", err.msg);
    char *j = read_text(jp);
    ck_assert_str_eq(j, v1); /* left as it was */
    free(j);
    free(r);
    eeh_calibration_destroy(c);
}
END_TEST

START_TEST(write_error_stops_the_study)
{
    /* ulimit -f: one line naming the journal and strerror(EFBIG), exit 1,
     * no report, the journal a sequence of whole records; --resume
     * finishes with the uninterrupted fit */
    char prob[512], dir[512], full[512], jp[4200], errp[4200];
    eeh_calibration *c = cal_load("cj_fsize.ini", text2, prob, sizeof prob);
    tmp_dir(dir, sizeof dir, "cj_fsize");
    tmp_dir(full, sizeof full, "cj_fsize_full");
    fresh(dir), fresh(full);
    snprintf(jp, sizeof jp, "%s/journal-calibrate.tsv", dir);
    snprintf(errp, sizeof errp, "%s", tmp_path("cj_fsize.err"));
    const char *a[] = {"calibrate", prob, "--out", dir, "--quiet", NULL};
    ck_assert_int_eq(run_cli(tmp_path("cj_fsize.out"), errp, NULL, a, 3000), 1);
    char *e = read_text(errp), want[4400];
    snprintf(want, sizeof want, "eeh: %s: cannot write journal: %s; study stopped", jp, strerror(EFBIG));
    ck_assert_msg(!strncmp(e, want, strlen(want)) && lines_of(e) == 1, "got: %s\nwant: %s", e, want);
    free(e);
    char rep[4200];
    snprintf(rep, sizeof rep, "%s/calibration.json", dir);
    ck_assert_int_ne(access(rep, F_OK), 0);
    char *j = read_text(jp);
    size_t len = strlen(j);
    ck_assert(len > 0 && len <= 3000 && j[len - 1] == '\n');
    long records = (long)lines_of(j) - 2;
    ck_assert_int_gt(records, 0);
    free(j);
    eeh_study_options o = {0};
    o.quiet = 1, o.out_dir = dir, o.resume = 1;
    eeh_calibration_result *r = malloc(2 * sizeof *r);
    eeh_error err = {0};
    ck_assert_msg(eeh_study_calibrate(c, &o, &r[0], &err) == EEH_OK, "%s", err.msg);
    ck_assert_int_eq(r[0].counts.journal_bad, 0);
    ck_assert_int_eq(r[0].counts.resumed, records);
    o.out_dir = full, o.resume = 0;
    ck_assert_msg(eeh_study_calibrate(c, &o, &r[1], &err) == EEH_OK, "%s", err.msg);
    ck_assert(r[0].best.cost == r[1].best.cost && r[0].best.x[0] == r[1].best.x[0]);
    char *j1 = dir_text(dir, "journal-calibrate.tsv"), *j2 = dir_text(full, "journal-calibrate.tsv");
    ck_assert_str_eq(j1, j2);
    free(j1), free(j2);
    eeh_calibration_result_destroy(&r[0]), eeh_calibration_result_destroy(&r[1]);
    free(r);
    eeh_calibration_destroy(c);
}
END_TEST

START_TEST(fit_is_the_best_design_evaluated)
{
    /* a short polish (6 evaluations) leaves the search's best far from the
     * optimum; the sensitivity's central differences then find better
     * designs: the fit is the best of every design evaluated (before: the
     * search's best was reported, the better differences' design was not) */
    char prob[512];
#define CJ_BEST "[run]\nkind = analytic\n[variable analytic.x]\nlower = 0\nupper = 1\n" \
                "[variable analytic.y]\nlower = -1\nupper = 0\n" \
                "[target a]\nfigure = analytic_f\nvalue = 0.5\n[target b]\nfigure = analytic_q\nvalue = 0.2\n" \
                "[study]\nalgorithm = none\nlocal = LN_BOBYQA\nlocal_maxeval = 6\n[calibrate]\nsensitivity = "
    const char *yes = CJ_BEST "yes\n", *no = CJ_BEST "no\n";
    eeh_calibration *cy = cal_load("cj_best_y.ini", yes, prob, sizeof prob);
    eeh_calibration *cn = cal_load("cj_best_n.ini", no, prob, sizeof prob);
    eeh_study_options o = {0};
    o.quiet = 1;
    eeh_calibration_result *r = malloc(2 * sizeof *r);
    eeh_error err = {0};
    ck_assert_msg(eeh_study_calibrate(cy, &o, &r[0], &err) == EEH_OK, "%s", err.msg);
    ck_assert_msg(eeh_study_calibrate(cn, &o, &r[1], &err) == EEH_OK, "%s", err.msg);
    /* the search alone ends at the same design either way; its differences
     * found a better one (the case of the issue: 0.00886 reported, 0.00831 found) */
    ck_assert_msg(r[0].best.cost < 0.5 * r[1].best.cost, "with sensitivity %g, without %g", r[0].best.cost, r[1].best.cost);
    double lo = INFINITY;
    long at = 0;
    for (size_t i = 0; i < r[0].n_all; i++)
        if (r[0].all[i].ok && r[0].all[i].feasible && r[0].all[i].cost < lo) lo = r[0].all[i].cost, at = r[0].all[i].seq;
    ck_assert_msg(r[0].best.cost == lo && r[0].best.seq == at, "fit %g (evaluation %ld), best evaluated %g (evaluation %ld)",
                  r[0].best.cost, r[0].best.seq, lo, at);
    ck_assert(r[0].has_sensitivity);
    eeh_calibration_result_destroy(&r[0]), eeh_calibration_result_destroy(&r[1]);
    free(r);
    eeh_calibration_destroy(cy), eeh_calibration_destroy(cn);
}
END_TEST

START_TEST(weight_zero_target_shows_its_miss)
{
    char prob[512], dir[512], outp[4200];
    tmp_file(prob, sizeof prob, "cj_w0.ini", text2);
    tmp_dir(dir, sizeof dir, "cj_w0");
    fresh(dir);
    snprintf(outp, sizeof outp, "%s", tmp_path("cj_w0.out"));
    const char *a[] = {"calibrate", prob, "--out", dir, NULL};
    ck_assert_int_eq(run_cli(outp, tmp_path("cj_w0.err"), NULL, a, 0), 0);
    char *o = read_text(outp);
    ck_assert_msg(!strstr(o, "-0.0000") && !strstr(o, "+0.0000"), "%s", o);
    const char *row = strstr(o, "\n  r ");
    ck_assert_msg(row, "%s", o);
    /* the miss: fitted / 100 - 1 in %, then "report only" */
    json_t *j = load_json(dir, "calibration.json");
    double fitted = json_number_value(json_object_get(json_array_get(json_object_get(j, "targets"), 2), "fitted"));
    char want[64];
    snprintf(want, sizeof want, "%+.1f %%", 100 * (fitted / 100 - 1));
    const char *eol = strchr(row + 1, '\n');
    ck_assert_msg(strstr(row, want) && strstr(row, want) < eol && strstr(row, "report only") < eol, "%.*s (want %s)",
                  (int)(eol - row), row, want);
    json_decref(j);
    char *md = dir_text(dir, "calibration.md");
    ck_assert_msg(strstr(md, "| report only |") || strstr(md, "report only"), "%s", md);
    free(md), free(o);
}
END_TEST

START_TEST(nothing_successful_is_one_error_line)
{
    /* a target on paf with the analytic run kind: no design succeeds */
    char prob[512], dir[512], errp[4200];
    const char *t = "[run]\nkind = analytic\n[variable analytic.x]\nlower = 0\nupper = 1\n"
                    "[target t]\nfigure = paf\nvalue = 1\n[study]\nalgorithm = none\nlocal_maxeval = 5\n";
    tmp_file(prob, sizeof prob, "cj_none.ini", t);
    tmp_dir(dir, sizeof dir, "cj_none");
    fresh(dir);
    snprintf(errp, sizeof errp, "%s", tmp_path("cj_none.err"));
    const char *a[] = {"calibrate", prob, "--out", dir, "--quiet", NULL};
    ck_assert_int_eq(run_cli(tmp_path("cj_none.out"), errp, NULL, a, 0), 1);
    char *e = read_text(errp);
    ck_assert_msg(!strncmp(e, "eeh: ", 5) && lines_of(e) == 1 &&
                      strstr(e, "no successful evaluation (5 failed; the first, evaluation 1: target t: ") &&
                      strstr(e, "figure paf is not finite); no report written"),
                  "%s", e);
    free(e);
    char p[700];
    snprintf(p, sizeof p, "%s/calibration.json", dir);
    ck_assert_int_ne(access(p, F_OK), 0);
    snprintf(p, sizeof p, "%s/calibration.md", dir);
    ck_assert_int_ne(access(p, F_OK), 0);
    /* maxtime spent before the first design: the same rule (before: exit
     * 130 "interrupted" and a 0-design report) */
    const char *t2 = "[run]\nkind = analytic\n[variable analytic.x]\nlower = 0\nupper = 1\n"
                     "[target t]\nfigure = analytic_f\nvalue = 1\n[study]\nmaxtime = 1e-9\n";
    tmp_file(prob, sizeof prob, "cj_maxtime.ini", t2);
    fresh(dir);
    ck_assert_int_eq(run_cli(tmp_path("cj_none.out"), errp, NULL, a, 0), 1);
    e = read_text(errp);
    ck_assert_msg(!strncmp(e, "eeh: ", 5) && lines_of(e) == 1 &&
                      strstr(e, "no successful evaluation (no design evaluated: [study] maxtime = 1e-09 s was spent "
                                "before the first); no report written"),
                  "%s", e);
    free(e);
    snprintf(p, sizeof p, "%s/calibration.json", dir);
    ck_assert_int_ne(access(p, F_OK), 0);
}
END_TEST

/* trains_per_day x energy, with an evaluator that gives energy = x J */
static eeh_status energy_eval(void *user, const eeh_params *p, eeh_summary *s, eeh_error *err)
{
    (void)user, (void)err;
    eeh_summary_clear(s);
    s->energy = p->analytic_x;
    s->contact_lost = 0, s->companion_contact_lost = 0; /* contact kept (eeh_summary_valid) */
    return EEH_OK;
}

START_TEST(traffic_is_used_by_a_target)
{
    /* energy_per_day = trains_per_day x energy (docs/study-format.md,
     * [traffic]): with 40 trains a day and energy = x, the target 12 J/day
     * is met at x = 0.3 (closed form) */
    char prob[512];
    const char *t = "[run]\nkind = analytic\n[variable analytic.x]\nlower = 0\nupper = 1\n"
                    "[target e]\nfigure = energy_per_day\nvalue = 12\n[traffic]\ntrains_per_day = 40\n"
                    "[study]\nalgorithm = none\nlocal_maxeval = 60\nxtol_rel = 1e-10\nftol_rel = 1e-14\n";
    eeh_calibration *c = cal_load("cj_traffic.ini", t, prob, sizeof prob);
    eeh_study_options o = {0};
    o.quiet = 1, o.eval = energy_eval;
    eeh_calibration_result *r = malloc(sizeof *r);
    eeh_error err = {0};
    ck_assert_msg(eeh_study_calibrate(c, &o, r, &err) == EEH_OK, "%s", err.msg);
    ck_assert_msg(r->found && fabs(r->best.x[0] - 0.3) < 1e-6, "x = %.9g", r->best.x[0]);
    ck_assert_double_eq_tol(r->best.fitted[0], 40 * r->best.x[0], 1e-12);
    eeh_calibration_result_destroy(r);
    free(r);
    eeh_calibration_destroy(c);
    /* without [traffic]: refused up front, naming the line (before: every design failed at run time) */
    const char *t2 = "[run]\nkind = analytic\n[variable analytic.x]\nlower = 0\nupper = 1\n"
                     "[target e]\nfigure = energy_per_day\nvalue = 12\n";
    tmp_file(prob, sizeof prob, "cj_notraffic.ini", t2);
    c = NULL;
    ck_assert_int_eq(eeh_calibration_create(&c, prob, &err), EEH_E_INPUT);
    ck_assert_msg(strstr(err.msg, "cj_notraffic.ini:7: [target e] figure = 'energy_per_day': energy_per_day needs [traffic]"),
                  "%s", err.msg);
}
END_TEST

START_TEST(check_works_from_another_directory)
{
    char prob[512], dir[512], outp[4200];
    tmp_file(prob, sizeof prob, "cj_check.ini", text2);
    tmp_dir(dir, sizeof dir, "cj_check");
    fresh(dir);
    /* run from the problem's folder with a relative path, check from / */
    const char *a[] = {"calibrate", "cj_check.ini", "--out", "cj_check", "--quiet", NULL};
    ck_assert_int_eq(run_cli(tmp_path("cj_check.out"), tmp_path("cj_check.err"), EEH_TEST_TMP, a, 0), 0);
    char rep[700];
    snprintf(rep, sizeof rep, "%s/calibration.json", dir);
    snprintf(outp, sizeof outp, "%s", tmp_path("cj_check2.out"));
    const char *b[] = {"check", rep, NULL};
    int rc = run_cli(outp, tmp_path("cj_check2.err"), "/", b, 0);
    char *o = read_text(outp), *e = read_text(tmp_path("cj_check2.err"));
    ck_assert_msg(rc == 0 && strstr(o, ": pass\n"), "rc %d\n%s\n%s", rc, o, e);
    free(o), free(e);
    json_t *j = load_json(dir, "calibration.json");
    json_t *pb = json_object_get(j, "problem");
    ck_assert_str_eq(json_string_value(json_object_get(pb, "path")), "cj_check.ini");
    ck_assert_str_eq(json_string_value(json_object_get(pb, "from_report")), "../cj_check.ini");
    ck_assert(json_string_value(json_object_get(pb, "absolute"))[0] == '/');
    json_decref(j);
}
END_TEST

START_TEST(discrete_variable_one_fit_per_value)
{
    /* [variable analytic.s] values = 0 0.25 0.5 with x continuous: q = (x -
     * s)^2 = 0.01 and f(x, y = -0.7) = f(0.35) = 0.0025 + 10 (1 - cos 0.1 pi)
     * (src/sim/evaluate.c) hold together only at s = 0.25, x = 0.35 (x = s
     * + 0.1; s = 0.45 is not a value): one fit per value, the best is the
     * fit (x within 1e-6: BOBYQA's xtol), every value has its report and
     * journal, `eeh check` passes on the whole and on one value's report,
     * --resume replays every value's journal. (Before: `values` was an
     * unknown key.) */
    char t[1500], prob[512], dir[512];
    snprintf(t, sizeof t,
             "[run]\nkind = analytic\n[variable analytic.s]\nvalues = 0 0.25 0.5\n"
             "[variable analytic.x]\nlower = 0\nupper = 1\n"
             "[target f]\nfigure = analytic_f\nset = analytic.y=-0.7\nvalue = %.17g\n"
             "[target q]\nfigure = analytic_q\nvalue = 0.01\n"
             "[study]\nalgorithm = GN_DIRECT_L\nmaxeval = 40\nlocal_maxeval = 60\nxtol_rel = 1e-10\nftol_rel = 1e-14\n",
             0.0025 + 10 * (1 - cos(0.1 * M_PI)));
    eeh_calibration *c = cal_load("cj_disc.ini", t, prob, sizeof prob);
    const eeh_study *st = eeh_calibration_study(c);
    ck_assert_str_eq(st->var[0].key, "analytic.x"); /* the discrete variable after the continuous one */
    ck_assert_str_eq(st->var[1].key, "analytic.s");
    tmp_dir(dir, sizeof dir, "cj_disc");
    fresh(dir);
    eeh_study_options o = {0};
    o.quiet = 1, o.out_dir = dir;
    eeh_calibration_result *r = malloc(2 * sizeof *r);
    eeh_error err = {0};
    ck_assert_msg(eeh_study_calibrate(c, &o, &r[0], &err) == EEH_OK, "%s", err.msg);
    ck_assert_uint_eq(r[0].n_choices, 3);
    ck_assert_int_eq(r[0].choice, 1);
    ck_assert(r[0].best.x[1] == 0.25);
    ck_assert_msg(fabs(r[0].best.x[0] - 0.35) < 1e-6 && r[0].best.cost < 1e-10, "x = %.9g, cost %g", r[0].best.x[0],
                  r[0].best.cost);
    long designs = 0;
    for (size_t q = 0; q < 3; q++) {
        ck_assert(r[0].choices[q].found && r[0].choices[q].x[1] == 0.25 * (double)q);
        if (q != 1) ck_assert(r[0].choices[q].cost > 100 * r[0].best.cost);
        designs += r[0].choices[q].designs;
        char sub[4200];
        snprintf(sub, sizeof sub, "%s/%s/calibration.json", dir, r[0].choices[q].folder);
        json_t *j = json_load_file(sub, 0, NULL);
        ck_assert_msg(j != NULL, "%s", sub);
        ck_assert(json_number_value(json_object_get(json_object_get(j, "choice"), "analytic.s")) == 0.25 * (double)q);
        json_decref(j);
    }
    ck_assert_str_eq(r[0].choices[1].folder, "analytic.s=0.25");
    ck_assert_int_eq(designs, r[0].counts.simulated);
    json_t *j = load_json(dir, "calibration.json");
    ck_assert_int_eq((int)json_array_size(json_object_get(j, "choices")), 3);
    ck_assert(json_is_true(json_object_get(json_array_get(json_object_get(j, "choices"), 1), "fit")));
    json_decref(j);
    char rep[700];
    int pass = 0;
    snprintf(rep, sizeof rep, "%s/calibration.json", dir);
    ck_assert_msg(eeh_study_check(rep, NULL, &pass, &err) == EEH_OK && pass, "%s", err.msg);
    snprintf(rep, sizeof rep, "%s/analytic.s=0.5/calibration.json", dir);
    ck_assert_msg(eeh_study_check(rep, NULL, &pass, &err) == EEH_OK && pass, "%s", err.msg);
    o.resume = 1;
    ck_assert_msg(eeh_study_calibrate(c, &o, &r[1], &err) == EEH_OK, "%s", err.msg);
    ck_assert_int_eq(r[1].counts.simulated, 0);
    ck_assert_int_eq(r[1].counts.resumed, r[0].counts.simulated);
    ck_assert(r[1].best.cost == r[0].best.cost && r[1].best.x[0] == r[0].best.x[0]);
    eeh_calibration_result_destroy(&r[0]), eeh_calibration_result_destroy(&r[1]);
    free(r);
    eeh_calibration_destroy(c);
}
END_TEST

/* f = 3 x + y, q = x - 2 y: residuals linear in the design */
static eeh_status linear_eval(void *user, const eeh_params *p, eeh_summary *s, eeh_error *err)
{
    (void)user, (void)err;
    eeh_summary_clear(s);
    s->analytic_f = 3 * p->analytic_x + p->analytic_y;
    s->analytic_q = p->analytic_x - 2 * p->analytic_y;
    s->contact_lost = 0, s->companion_contact_lost = 0;
    return EEH_OK;
}

START_TEST(sensitivity_matches_the_closed_form)
{
    /* targets f = 10, q = 5 (relative residuals), x, y in [0, 1]: the
     * Jacobian in u is exact for linear residuals, J = [[3/10, 1/10], [1/5,
     * -2/5]], so the singular values are the square roots of the
     * eigenvalues of J^T J = [[0.13, -0.05], [-0.05, 0.17]]: 0.15 +- sqrt(0.0029)
     * (closed form), and the first right singular vector is the
     * eigenvector (-0.05, lambda1 - 0.13) normalised, largest component
     * positive. Pins the LAPACK dsyev decomposition (before: Jacobi
     * rotations). Tolerance 1e-9 relative (central differences of linear
     * functions: rounding only). */
    char prob[512];
    const char *t = "[run]\nkind = analytic\n[variable analytic.x]\nlower = 0\nupper = 1\n"
                    "[variable analytic.y]\nlower = 0\nupper = 1\n"
                    "[target a]\nfigure = analytic_f\nvalue = 10\n[target b]\nfigure = analytic_q\nvalue = 5\n"
                    "[study]\nalgorithm = none\nlocal_maxeval = 20\n";
    eeh_calibration *c = cal_load("cj_sens.ini", t, prob, sizeof prob);
    eeh_study_options o = {0};
    o.quiet = 1, o.eval = linear_eval;
    eeh_calibration_result *r = malloc(sizeof *r);
    eeh_error err = {0};
    ck_assert_msg(eeh_study_calibrate(c, &o, r, &err) == EEH_OK, "%s", err.msg);
    ck_assert(r->has_sensitivity);
    double j[2][2] = {{0.3, 0.1}, {0.2, -0.4}};
    for (int i = 0; i < 2; i++)
        for (int k = 0; k < 2; k++) ck_assert_msg(fabs(r->jac[i][k] - j[i][k]) < 1e-9, "J[%d][%d] = %.12g", i, k, r->jac[i][k]);
    double l1 = 0.15 + sqrt(0.0029), l2 = 0.15 - sqrt(0.0029);
    ck_assert_msg(fabs(r->sv[0] / sqrt(l1) - 1) < 1e-9 && fabs(r->sv[1] / sqrt(l2) - 1) < 1e-9, "sv %.12g %.12g",
                  r->sv[0], r->sv[1]);
    double v0 = -0.05, v1 = l1 - 0.13, nv = sqrt(v0 * v0 + v1 * v1);
    v0 /= nv, v1 /= nv;
    if (fabs(v0) > fabs(v1) ? v0 < 0 : v1 < 0) v0 = -v0, v1 = -v1;
    ck_assert_msg(fabs(r->vt[0][0] - v0) < 1e-9 && fabs(r->vt[0][1] - v1) < 1e-9, "v1 = (%.12g, %.12g), want (%.12g, %.12g)",
                  r->vt[0][0], r->vt[0][1], v0, v1);
    eeh_calibration_result_destroy(r);
    free(r);
    eeh_calibration_destroy(c);
}
END_TEST

int main(void)
{
    Suite *s = suite_create("calibrate_journal");
    TCase *tc = tcase_create("core");
    tcase_add_test(tc, journal_is_v3_and_resume_replays_it);
    tcase_add_test(tc, edited_record_is_refused_naming_its_line);
    tcase_add_test(tc, old_journal_is_refused_on_resume);
    tcase_add_test(tc, write_error_stops_the_study);
    tcase_add_test(tc, fit_is_the_best_design_evaluated);
    tcase_add_test(tc, weight_zero_target_shows_its_miss);
    tcase_add_test(tc, nothing_successful_is_one_error_line);
    tcase_add_test(tc, traffic_is_used_by_a_target);
    tcase_add_test(tc, check_works_from_another_directory);
    tcase_add_test(tc, discrete_variable_one_fit_per_value);
    tcase_add_test(tc, sensitivity_matches_the_closed_form);
    suite_add_tcase(s, tc);
    SRunner *sr = srunner_create(s);
    srunner_run_all(sr, CK_NORMAL);
    int failed = srunner_ntests_failed(sr);
    srunner_free(sr);
    return failed ? 1 : 0;
}
