/* test_atomic_special.c: output paths that are not regular files (issue 20,
 * item 1). The temporary-and-rename is for regular files and new paths: a
 * symlink is followed and its target replaced (the link stays), a FIFO or a
 * character device is written into and never replaced, /dev/stdout is the
 * process's descriptor 1, a block device or a socket is refused. Before the
 * fix each of these paths was renamed over: /dev/null became a regular
 * file, a FIFO's reader got nothing, a symlink became a file. */
#define _GNU_SOURCE
#include <check.h>
#include <fcntl.h>
#include <pthread.h>
#include <string.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/un.h>
#include <unistd.h>

#include "eeh/io.h"
#include "io/io_testutil.h"
#include "testutil.h"

static eeh_status write_text_fn(FILE *fp, void *ctx, eeh_error *err)
{
    (void)err;
    fputs((const char *)ctx, fp);
    return EEH_OK;
}

static int is_link(const char *p)
{
    struct stat st;
    return lstat(p, &st) == 0 && S_ISLNK(st.st_mode);
}

/* No "eeh-output.tmp.*" left in the temporary directory for this test. */
static int leftovers(const char *tmpdir)
{
    DIR *d = opendir(tmpdir);
    if (!d) return 0;
    int n = 0;
    struct dirent *e;
    while ((e = readdir(d)))
        if (!strncmp(e->d_name, "eeh-output.tmp.", 15)) n++;
    closedir(d);
    return n;
}

START_TEST(symlinks_followed)
{
    const char *dir = tmp_path("links");
    remove_tree(dir);
    eeh_mkdir_p(dir, NULL);
    char real[4200], link1[4200], link2[4200], sub[4200], rel[4200], dangling[4200], target[4200];
    snprintf(real, sizeof real, "%s/real.json", dir);
    snprintf(link1, sizeof link1, "%s/link.json", dir);
    snprintf(link2, sizeof link2, "%s/link2.json", dir);
    write_text(real, "old\n");
    ck_assert_int_eq(symlink("real.json", link1), 0);  /* relative to the link's directory */
    ck_assert_int_eq(symlink(link1, link2), 0);        /* a chain: link2 -> link -> real */
    eeh_error err = {0};
    ck_assert_msg(eeh_write_atomic(link2, write_text_fn, "new\n", &err) == EEH_OK, "%s", err.msg);
    ck_assert(is_link(link1) && is_link(link2));
    char *s = read_text(real);
    ck_assert_str_eq(s, "new\n");
    free(s);
    ck_assert_int_eq(dir_entries(dir), 3); /* no temporary file beside them */
    /* a relative link into another directory */
    snprintf(sub, sizeof sub, "%s/sub", dir);
    eeh_mkdir_p(sub, NULL);
    snprintf(rel, sizeof rel, "%s/sub/up.json", dir);
    ck_assert_int_eq(symlink("../real.json", rel), 0);
    ck_assert(eeh_write_atomic(rel, write_text_fn, "via sub\n", &err) == EEH_OK);
    s = read_text(real);
    ck_assert_str_eq(s, "via sub\n");
    free(s);
    ck_assert(is_link(rel));
    /* a dangling link: its target is created */
    snprintf(dangling, sizeof dangling, "%s/dangling.json", dir);
    snprintf(target, sizeof target, "%s/created.json", dir);
    ck_assert_int_eq(symlink("created.json", dangling), 0);
    ck_assert(eeh_write_atomic(dangling, write_text_fn, "made\n", &err) == EEH_OK);
    ck_assert(is_link(dangling));
    s = read_text(target);
    ck_assert_str_eq(s, "made\n");
    free(s);
    /* a loop of links: refused */
    char l1[4200], l2[4200];
    snprintf(l1, sizeof l1, "%s/loop1", dir);
    snprintf(l2, sizeof l2, "%s/loop2", dir);
    ck_assert_int_eq(symlink("loop2", l1), 0);
    ck_assert_int_eq(symlink("loop1", l2), 0);
    ck_assert_int_eq(eeh_write_atomic(l1, write_text_fn, "x\n", &err), EEH_E_IO);
    ck_assert_msg(strstr(err.msg, "too many levels of symbolic links"), "%s", err.msg);
    ck_assert(is_link(l1) && is_link(l2));
    remove_tree(dir);
}
END_TEST

typedef struct reader {
    char path[4200];
    char got[256];
} reader;

static void *read_fifo(void *arg)
{
    reader *r = arg;
    int fd = open(r->path, O_RDONLY);
    size_t n = 0;
    ssize_t k;
    while (fd >= 0 && n + 1 < sizeof r->got && (k = read(fd, r->got + n, sizeof r->got - 1 - n)) > 0) n += (size_t)k;
    r->got[n] = '\0';
    if (fd >= 0) close(fd);
    return NULL;
}

START_TEST(fifo_written_into)
{
    const char *dir = tmp_path("fifo");
    remove_tree(dir);
    eeh_mkdir_p(dir, NULL);
    setenv("TMPDIR", dir, 1);
    reader r;
    snprintf(r.path, sizeof r.path, "%s/pipe", dir);
    ck_assert_int_eq(mkfifo(r.path, 0600), 0);
    /* no reader: refused at once (a blocking open would hang with the signals held) */
    eeh_error err = {0};
    ck_assert_int_eq(eeh_write_atomic(r.path, write_text_fn, "nobody\n", &err), EEH_E_IO);
    ck_assert_msg(strstr(err.msg, "no process has open for reading"), "%s", err.msg);
    /* a reader gets the whole output; the FIFO stays a FIFO */
    pthread_t th;
    ck_assert_int_eq(pthread_create(&th, NULL, read_fifo, &r), 0);
    int ok = 0;
    for (int tries = 0; tries < 500 && !ok; tries++) { /* until the reader has opened it */
        ok = eeh_write_atomic(r.path, write_text_fn, "through the pipe\n", &err) == EEH_OK;
        if (!ok) usleep(10000);
    }
    pthread_join(th, NULL);
    ck_assert_msg(ok, "%s", err.msg);
    ck_assert_str_eq(r.got, "through the pipe\n");
    struct stat st;
    ck_assert(stat(r.path, &st) == 0 && S_ISFIFO(st.st_mode));
    ck_assert_int_eq(leftovers(dir), 0);
    unsetenv("TMPDIR");
    remove_tree(dir);
}
END_TEST

START_TEST(devices_never_replaced)
{
    const char *dir = tmp_path("dev");
    remove_tree(dir);
    eeh_mkdir_p(dir, NULL);
    setenv("TMPDIR", dir, 1);
    struct stat before, after;
    ck_assert(stat("/dev/null", &before) == 0 && S_ISCHR(before.st_mode));
    eeh_error err = {0};
    ck_assert_msg(eeh_write_atomic("/dev/null", write_text_fn, "gone\n", &err) == EEH_OK, "%s", err.msg);
    ck_assert(stat("/dev/null", &after) == 0 && S_ISCHR(after.st_mode) && after.st_rdev == before.st_rdev);
    /* /dev/full: the write fails (ENOSPC), the device stays, and the other
     * file of the group keeps its old content */
    if (stat("/dev/full", &before) == 0 && S_ISCHR(before.st_mode)) {
        char keep[4200];
        snprintf(keep, sizeof keep, "%s/keep.json", dir);
        write_text(keep, "old\n");
        eeh_commit g;
        FILE *a, *b;
        eeh_commit_begin(&g);
        ck_assert(eeh_commit_open(&g, keep, &a, &err) == EEH_OK);
        fputs("new\n", a);
        ck_assert(eeh_commit_open(&g, "/dev/full", &b, &err) == EEH_OK);
        fputs("summary\n", b);
        ck_assert_int_eq(eeh_commit_finish(&g, &err), EEH_E_IO);
        ck_assert_msg(strstr(err.msg, "cannot write '/dev/full': No space left on device"), "%s", err.msg);
        ck_assert(stat("/dev/full", &after) == 0 && S_ISCHR(after.st_mode) && after.st_rdev == before.st_rdev);
        char *s = read_text(keep);
        ck_assert_str_eq(s, "old\n");
        free(s);
    }
    /* a socket: refused, left alone */
    char sock[4200];
    snprintf(sock, sizeof sock, "%s/s", dir);
    int fd = socket(AF_UNIX, SOCK_STREAM, 0);
    struct sockaddr_un sa = {.sun_family = AF_UNIX};
    if (fd >= 0 && strlen(sock) < sizeof sa.sun_path) {
        memcpy(sa.sun_path, sock, strlen(sock) + 1);
        ck_assert_int_eq(bind(fd, (struct sockaddr *)&sa, sizeof sa), 0);
        ck_assert_int_eq(eeh_write_atomic(sock, write_text_fn, "x\n", &err), EEH_E_IO);
        ck_assert_msg(strstr(err.msg, "it is a socket; give a regular file, a FIFO or a character device"), "%s", err.msg);
        ck_assert(stat(sock, &after) == 0 && S_ISSOCK(after.st_mode));
        close(fd);
    }
    ck_assert_int_eq(leftovers(dir), 0);
    unsetenv("TMPDIR");
    remove_tree(dir);
}
END_TEST

START_TEST(stdout_is_descriptor_one)
{
    /* stdout redirected to a regular file (as `eeh ... --json /dev/stdout > f`):
     * the output is written to descriptor 1, after what was printed, and the
     * file is not replaced (same inode) */
    const char *dir = tmp_path("stdout");
    remove_tree(dir);
    eeh_mkdir_p(dir, NULL);
    char out[4200];
    snprintf(out, sizeof out, "%s/captured.txt", dir);
    fflush(stdout);
    int saved = dup(1);
    int fd = open(out, O_WRONLY | O_CREAT | O_TRUNC, 0644);
    ck_assert(fd >= 0 && saved >= 0);
    dup2(fd, 1);
    close(fd);
    struct stat before, after;
    ck_assert(stat(out, &before) == 0);
    printf("table first\n");
    eeh_error err = {0};
    eeh_status st1 = eeh_write_atomic("/dev/stdout", write_text_fn, "{\"json\": 1}\n", &err);
    eeh_status st2 = eeh_write_atomic("/dev/fd/1", write_text_fn, "again\n", &err);
    fflush(stdout);
    dup2(saved, 1);
    close(saved);
    ck_assert_msg(st1 == EEH_OK && st2 == EEH_OK, "%s", err.msg);
    ck_assert(stat(out, &after) == 0 && after.st_ino == before.st_ino);
    char *s = read_text(out);
    ck_assert_str_eq(s, "table first\n{\"json\": 1}\nagain\n");
    free(s);
    /* a descriptor that is not open */
    ck_assert_int_eq(eeh_write_atomic("/dev/fd/987", write_text_fn, "x\n", &err), EEH_E_IO);
    ck_assert_msg(strstr(err.msg, "descriptor 987 is not open"), "%s", err.msg);
    remove_tree(dir);
}
END_TEST

int main(void)
{
    Suite *s = suite_create("atomic_special");
    TCase *tc = tcase_create("core");
    tcase_add_test(tc, symlinks_followed);
    tcase_add_test(tc, fifo_written_into);
    tcase_add_test(tc, devices_never_replaced);
    tcase_add_test(tc, stdout_is_descriptor_one);
    suite_add_tcase(s, tc);
    return eeht_run_suite(s);
}
