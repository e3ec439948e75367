/* test_atomic.c: outputs appear complete or not at all. */
#include <check.h>
#include <string.h>

#include "eeh/io.h"
#include "io/io_testutil.h"
#include "testutil.h"

static eeh_status write_hello(FILE *fp, void *ctx, eeh_error *err)
{
    (void)err;
    fputs((const char *)ctx, fp);
    return EEH_OK;
}

/* The injected failure: the writer gives up half-way. */
static eeh_status write_then_fail(FILE *fp, void *ctx, eeh_error *err)
{
    (void)ctx;
    fputs("half a file", fp);
    fflush(fp);
    return eeh_fail(err, EEH_E_SOLVER, "injected failure");
}

START_TEST(single_file)
{
    const char *dir = tmp_path("single");
    remove_tree(dir);
    char path[4200];
    snprintf(path, sizeof path, "%s/a/b/out.txt", dir);
    eeh_error err = {0};
    ck_assert_msg(eeh_write_atomic(path, write_hello, "hello\n", &err) == EEH_OK, "%s", err.msg);
    char *s = read_text(path);
    ck_assert_str_eq(s, "hello\n");
    free(s);
    /* failure: the old content stays, no temporary file is left */
    ck_assert_int_eq(eeh_write_atomic(path, write_then_fail, NULL, &err), EEH_E_SOLVER);
    ck_assert_str_eq(err.msg, "injected failure");
    s = read_text(path);
    ck_assert_str_eq(s, "hello\n");
    free(s);
    char sub[4200];
    snprintf(sub, sizeof sub, "%s/a/b", dir);
    ck_assert_int_eq(dir_entries(sub), 1);
    /* failure on a new file in a new directory: nothing is left at all */
    snprintf(path, sizeof path, "%s/new/deeper/out.txt", dir);
    ck_assert_int_eq(eeh_write_atomic(path, write_then_fail, NULL, &err), EEH_E_SOLVER);
    snprintf(sub, sizeof sub, "%s/new", dir);
    ck_assert_int_eq(dir_entries(sub), -1);
    remove_tree(dir);
}
END_TEST

START_TEST(group_all_or_nothing)
{
    const char *dir = tmp_path("group");
    remove_tree(dir);
    char p1[4200], p2[4200], blocker[4200], p3[4200];
    snprintf(p1, sizeof p1, "%s/out/one.txt", dir);
    snprintf(p2, sizeof p2, "%s/out/two.txt", dir);
    eeh_error err = {0};
    eeh_commit g;
    FILE *fp;
    eeh_commit_begin(&g);
    ck_assert_int_eq(eeh_commit_open(&g, p1, &fp, &err), EEH_OK);
    fputs("1\n", fp);
    ck_assert_int_eq(eeh_commit_open(&g, p2, &fp, &err), EEH_OK);
    fputs("2\n", fp);
    /* before finish nothing is visible under the final names */
    ck_assert(!path_exists(p1) && !path_exists(p2));
    ck_assert_msg(eeh_commit_finish(&g, &err) == EEH_OK, "%s", err.msg);
    ck_assert(path_exists(p1) && path_exists(p2));

    /* injected failure: the third file's directory cannot be created
     * because a plain file is in the way; the first two are not renamed */
    snprintf(blocker, sizeof blocker, "%s/blocker", dir);
    write_text(blocker, "x");
    snprintf(p3, sizeof p3, "%s/blocker/three.txt", dir);
    char q1[4200];
    snprintf(q1, sizeof q1, "%s/fresh/one.txt", dir);
    eeh_commit_begin(&g);
    ck_assert_int_eq(eeh_commit_open(&g, q1, &fp, &err), EEH_OK);
    fputs("1\n", fp);
    ck_assert_int_eq(eeh_commit_open(&g, p1, &fp, &err), EEH_OK);
    fputs("changed\n", fp);
    ck_assert_int_ne(eeh_commit_open(&g, p3, &fp, &err), EEH_OK);
    ck_assert_msg(strstr(err.msg, "blocker"), "%s", err.msg);
    ck_assert_int_ne(eeh_commit_finish(&g, &err), EEH_OK);
    char *s = read_text(p1);
    ck_assert_str_eq(s, "1\n"); /* old content */
    free(s);
    char sub[4200];
    snprintf(sub, sizeof sub, "%s/fresh", dir);
    ck_assert_int_eq(dir_entries(sub), -1); /* created by the group, removed again */
    snprintf(sub, sizeof sub, "%s/out", dir);
    ck_assert_int_eq(dir_entries(sub), 2); /* one.txt, two.txt; no temporaries */

    /* abort removes everything */
    eeh_commit_begin(&g);
    ck_assert_int_eq(eeh_commit_open(&g, q1, &fp, &err), EEH_OK);
    char tmp[4200];
    ck_assert_int_eq(eeh_commit_reserve(&g, p2, tmp, sizeof tmp, &err), EEH_OK);
    ck_assert(path_exists(tmp));
    eeh_commit_abort(&g);
    ck_assert(!path_exists(tmp));
    snprintf(sub, sizeof sub, "%s/fresh", dir);
    ck_assert_int_eq(dir_entries(sub), -1);
    remove_tree(dir);
}
END_TEST

START_TEST(group_rollback_to_mark)
{
    /* An optional part of a group fails (here: its directory cannot be
     * made); rolling back to the mark taken before it drops only that part
     * and the rest of the group is still committed. */
    const char *dir = tmp_path("rollback");
    remove_tree(dir);
    char keep[4200], opt1[4200], opt2[4200], blocker[4200], sub[4200];
    snprintf(keep, sizeof keep, "%s/out/keep.txt", dir);
    snprintf(opt1, sizeof opt1, "%s/out/new/opt1.txt", dir);
    snprintf(blocker, sizeof blocker, "%s/blocker", dir);
    snprintf(opt2, sizeof opt2, "%s/blocker/opt2.txt", dir);
    eeh_mkdir_p(dir, NULL);
    write_text(blocker, "x");
    eeh_error err = {0};
    eeh_commit g;
    FILE *fp;
    eeh_commit_begin(&g);
    ck_assert_int_eq(eeh_commit_open(&g, keep, &fp, &err), EEH_OK);
    fputs("kept\n", fp);
    eeh_commit_mark m = eeh_commit_save(&g);
    ck_assert_int_eq(eeh_commit_open(&g, opt1, &fp, &err), EEH_OK);
    fputs("optional\n", fp);
    ck_assert_int_ne(eeh_commit_open(&g, opt2, &fp, &err), EEH_OK);
    ck_assert_int_eq(g.failed, 1);
    eeh_commit_rollback(&g, m);
    ck_assert_int_eq(g.failed, 0);
    snprintf(sub, sizeof sub, "%s/out/new", dir);
    ck_assert_int_eq(dir_entries(sub), -1); /* created after the mark: removed */
    ck_assert_msg(eeh_commit_finish(&g, &err) == EEH_OK, "%s", err.msg);
    char *s = read_text(keep);
    ck_assert_str_eq(s, "kept\n");
    free(s);
    snprintf(sub, sizeof sub, "%s/out", dir);
    ck_assert_int_eq(dir_entries(sub), 1); /* keep.txt only; no temporaries */
    /* a failure before the mark is not forgiven by the rollback */
    eeh_commit_begin(&g);
    ck_assert_int_ne(eeh_commit_open(&g, opt2, &fp, &err), EEH_OK);
    m = eeh_commit_save(&g);
    eeh_commit_rollback(&g, m);
    ck_assert_int_ne(eeh_commit_finish(&g, &err), EEH_OK);
    remove_tree(dir);
}
END_TEST

/* Item 3 of issue 7: a rename that fails after others succeeded used to
 * keep the files already renamed. Here the last target becomes a directory
 * between open and finish (so only the rename can fail): the replaced file
 * must get its old content back, the new file must go, the group's new
 * directory must go, and no temporary or backup file may stay. */
START_TEST(group_rename_failure_rolls_back)
{
    const char *dir = tmp_path("renamefail");
    remove_tree(dir);
    char old[4200], fresh[4200], newdir[4200], last[4200], sub[4200];
    snprintf(old, sizeof old, "%s/out/old.txt", dir);
    snprintf(newdir, sizeof newdir, "%s/out/made", dir);
    snprintf(fresh, sizeof fresh, "%s/out/made/fresh.txt", dir);
    snprintf(last, sizeof last, "%s/out/last.json", dir);
    snprintf(sub, sizeof sub, "%s/out", dir);
    eeh_mkdir_p(sub, NULL);
    write_text(old, "before\n");
    eeh_error err = {0};
    eeh_commit g;
    FILE *fp;
    eeh_commit_begin(&g);
    ck_assert_int_eq(eeh_commit_open(&g, old, &fp, &err), EEH_OK);
    fputs("after\n", fp);
    ck_assert_int_eq(eeh_commit_open(&g, fresh, &fp, &err), EEH_OK);
    fputs("new\n", fp);
    ck_assert_int_eq(eeh_commit_open(&g, last, &fp, &err), EEH_OK);
    fputs("{}\n", fp);
    ck_assert_int_eq(eeh_mkdir_p(last, &err), EEH_OK); /* now a directory: its rename fails */
    ck_assert_int_eq(eeh_commit_finish(&g, &err), EEH_E_IO);
    ck_assert_msg(strstr(err.msg, "last.json") && strstr(err.msg, "directory"), "%s", err.msg);
    char *s = read_text(old);
    ck_assert_str_eq(s, "before\n");
    free(s);
    ck_assert(!path_exists(fresh));
    ck_assert_int_eq(dir_entries(newdir), -1);
    ck_assert_int_eq(dir_entries(sub), 2); /* old.txt and the directory last.json */
    ck_assert_int_eq(dir_entries(last), 0);
    /* a target that is a directory already fails when it is opened */
    eeh_commit_begin(&g);
    ck_assert_int_eq(eeh_commit_open(&g, old, &fp, &err), EEH_OK);
    ck_assert_int_eq(eeh_commit_open(&g, last, &fp, &err), EEH_E_IO);
    ck_assert_msg(strstr(err.msg, "last.json") && strstr(err.msg, "is a directory"), "%s", err.msg);
    ck_assert_int_ne(eeh_commit_finish(&g, &err), EEH_OK);
    ck_assert_int_eq(dir_entries(sub), 2);
    /* and a successful group replacing a file leaves no backup behind */
    eeh_commit_begin(&g);
    ck_assert_int_eq(eeh_commit_open(&g, old, &fp, &err), EEH_OK);
    fputs("third\n", fp);
    ck_assert_msg(eeh_commit_finish(&g, &err) == EEH_OK, "%s", err.msg);
    s = read_text(old);
    ck_assert_str_eq(s, "third\n");
    free(s);
    ck_assert_int_eq(dir_entries(sub), 2);
    remove_tree(dir);
}
END_TEST

START_TEST(mkdir_p)
{
    const char *dir = tmp_path("mk");
    remove_tree(dir);
    char p[4200];
    snprintf(p, sizeof p, "%s/x//y/z/", dir);
    eeh_error err = {0};
    ck_assert_msg(eeh_mkdir_p(p, &err) == EEH_OK, "%s", err.msg);
    ck_assert_int_eq(eeh_mkdir_p(p, &err), EEH_OK);
    snprintf(p, sizeof p, "%s/x/y/z", dir);
    ck_assert_int_eq(dir_entries(p), 0);
    snprintf(p, sizeof p, "%s/x/file", dir);
    write_text(p, "");
    ck_assert_int_eq(eeh_mkdir_p(p, &err), EEH_E_IO);
    ck_assert_msg(strstr(err.msg, "x/file"), "%s", err.msg);
    remove_tree(dir);
}
END_TEST

int main(void)
{
    Suite *s = suite_create("atomic");
    TCase *tc = tcase_create("core");
    tcase_add_test(tc, single_file);
    tcase_add_test(tc, group_all_or_nothing);
    tcase_add_test(tc, group_rollback_to_mark);
    tcase_add_test(tc, group_rename_failure_rolls_back);
    tcase_add_test(tc, mkdir_p);
    suite_add_tcase(s, tc);
    return eeht_run_suite(s);
}
