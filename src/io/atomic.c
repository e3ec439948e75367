/* atomic.c: output files are written under a temporary name and renamed
 * into place only when complete (see eeh/io.h for the contract).
 *
 * The temporary-and-rename is for regular files and new paths only. What
 * an output path names decides how it is written (out_kind):
 *   - a symlink is followed (to its final target, up to 40 links): the
 *     target is the file replaced atomically, the link stays a link;
 *   - a FIFO or a character device (/dev/null, a terminal) is never
 *     replaced: the output goes to a temporary file in $TMPDIR (or /tmp)
 *     and is copied into it once every file of the group is complete;
 *   - /dev/stdout, /dev/stderr, /dev/fd/N and /proc/self/fd/N are the
 *     process's descriptor N, written the same way (so a redirection of
 *     stdout to a regular file is appended to, not replaced);
 *   - a block device or a socket is refused. */
#include <errno.h>
#include <fcntl.h>
#include <pthread.h>
#include <signal.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "eeh/io.h"
#include "util/util.h"

struct eeh_commit_item {
    char *target; /* final path, as given */
    char *dest;   /* the file renamed over: target with its symlinks resolved; NULL = target */
    char *tmp;    /* temporary path in dest's directory ($TMPDIR for direct outputs) */
    int direct;   /* 1: dest is a FIFO or character device, or fd >= 0: copied into, never replaced */
    int fd;       /* direct output to this descriptor of the process (/dev/stdout: 1), else -1 */
    FILE *fp;     /* open stream, or NULL for reserved files */
    /* while renaming (eeh_commit_finish) */
    char *backup; /* the file target replaces, kept until the group is through; NULL = none */
    int moved;    /* 1: backup is the old file moved away (not a hard link) */
    int renamed;  /* 1: tmp is now target */
};

static char *dup_str(const char *s)
{
    size_t n = strlen(s) + 1;
    char *d = malloc(n);
    if (d) memcpy(d, s, n);
    return d;
}

_Static_assert(sizeof(sigset_t) <= sizeof(((eeh_commit *)0)->saved_mask), "eeh_commit.saved_mask holds a sigset_t");

void eeh_commit_begin(eeh_commit *g)
{
    memset(g, 0, sizeof *g);
    sigset_t block;
    sigemptyset(&block);
    sigaddset(&block, SIGINT);
    sigaddset(&block, SIGTERM);
    sigaddset(&block, SIGHUP);
    sigset_t saved;
    pthread_sigmask(SIG_BLOCK, &block, &saved);
    memcpy(&g->saved_mask, &saved, sizeof saved);
}

/* Forget everything the group holds and restore the signal mask (a pending
 * Ctrl-C is delivered here, once no temporary file is left). */
static void release(eeh_commit *g)
{
    for (size_t i = 0; i < g->n_items; i++) {
        free(g->items[i].target);
        free(g->items[i].dest);
        free(g->items[i].tmp);
    }
    for (size_t i = 0; i < g->n_dirs; i++) free(g->dirs[i]);
    free(g->items);
    free(g->dirs);
    sigset_t saved;
    memcpy(&saved, &g->saved_mask, sizeof saved);
    memset(g, 0, sizeof *g);
    pthread_sigmask(SIG_SETMASK, &saved, NULL);
}

eeh_commit_mark eeh_commit_save(const eeh_commit *g)
{
    eeh_commit_mark m = {g->n_items, g->n_dirs, g->failed};
    return m;
}

void eeh_commit_rollback(eeh_commit *g, eeh_commit_mark mark)
{
    while (g->n_items > mark.n_items) {
        eeh_commit_item *it = &g->items[--g->n_items];
        if (it->fp) fclose(it->fp);
        unlink(it->tmp);
        free(it->target);
        free(it->dest);
        free(it->tmp);
    }
    while (g->n_dirs > mark.n_dirs) {
        char *d = g->dirs[--g->n_dirs];
        rmdir(d);
        free(d);
    }
    g->failed = mark.failed;
}

void eeh_commit_abort(eeh_commit *g)
{
    eeh_commit_mark none = {0, 0, 0};
    eeh_commit_rollback(g, none);
    release(g);
}

/* mkdir -p, recording each directory created in g (if g != NULL). */
static eeh_status mkdir_p(eeh_commit *g, const char *dir, eeh_error *err)
{
    size_t len = strlen(dir);
    if (len == 0) return EEH_OK;
    if (len >= EEH_IO_PATH_MAX) return eeh_fail(err, EEH_E_IO, "%.60s...: path too long", dir);
    char buf[EEH_IO_PATH_MAX];
    memcpy(buf, dir, len + 1);
    for (size_t i = 1; i <= len; i++) {
        if (buf[i] != '/' && buf[i] != '\0') continue;
        if (buf[i - 1] == '/') continue;
        char saved = buf[i];
        buf[i] = '\0';
        if (mkdir(buf, 0777) == 0) {
            if (g) {
                if (g->n_dirs == g->cap_dirs) {
                    size_t cap = g->cap_dirs ? 2 * g->cap_dirs : 4;
                    char **d = realloc(g->dirs, cap * sizeof *d);
                    if (!d) return eeh_fail(err, EEH_E_NOMEM, "out of memory");
                    g->dirs = d;
                    g->cap_dirs = cap;
                }
                if (!(g->dirs[g->n_dirs] = dup_str(buf))) return eeh_fail(err, EEH_E_NOMEM, "out of memory");
                g->n_dirs++;
            }
        } else if (errno != EEXIST) {
            return eeh_fail(err, EEH_E_IO, "cannot create directory '%s': %s", buf, strerror(errno));
        } else {
            struct stat st;
            if (stat(buf, &st) != 0 || !S_ISDIR(st.st_mode))
                return eeh_fail(err, EEH_E_IO, "cannot create directory '%s': a file of that name exists", buf);
        }
        buf[i] = saved;
    }
    return EEH_OK;
}

eeh_status eeh_mkdir_p(const char *dir, eeh_error *err) { return mkdir_p(NULL, dir, err); }

/* "/dev/stdout" -> 1, "/dev/fd/N" or "/proc/self/fd/N" -> N; else -1. */
static int fd_path(const char *p)
{
    if (!strcmp(p, "/dev/stdin")) return 0;
    if (!strcmp(p, "/dev/stdout")) return 1;
    if (!strcmp(p, "/dev/stderr")) return 2;
    const char *d = !strncmp(p, "/dev/fd/", 8) ? p + 8 : !strncmp(p, "/proc/self/fd/", 14) ? p + 14 : NULL;
    if (!d || *d < '0' || *d > '9') return -1;
    long n = 0;
    for (; *d >= '0' && *d <= '9' && n < 1000000; d++) n = 10 * n + (*d - '0');
    return *d == '\0' ? (int)n : -1;
}

enum { OUT_FILE, OUT_DIRECT, OUT_FD };

/* What path names (see the top of this file): OUT_FILE with the file to
 * replace in dest (symlinks resolved; may not exist yet), OUT_DIRECT for a
 * FIFO or character device, OUT_FD with *fd; or an error (block device,
 * socket, a loop of links). */
static eeh_status out_kind(const char *path, char *dest, int *kind, int *fd, eeh_error *err)
{
    char cur[EEH_IO_PATH_MAX];
    snprintf(cur, sizeof cur, "%s", path);
    for (int hops = 0;; hops++) {
        if ((*fd = fd_path(cur)) >= 0) return *kind = OUT_FD, EEH_OK;
        struct stat st;
        if (lstat(cur, &st) != 0) break; /* a new file (or a dangling link's target) */
        if (!S_ISLNK(st.st_mode)) {
            if (S_ISFIFO(st.st_mode) || S_ISCHR(st.st_mode)) return *kind = OUT_DIRECT, snprintf(dest, EEH_IO_PATH_MAX, "%s", cur), EEH_OK;
            if (S_ISBLK(st.st_mode) || S_ISSOCK(st.st_mode))
                return eeh_fail(err, EEH_E_IO, "cannot write '%s': it is a %s%s%s; give a regular file, a FIFO or a character device",
                                path, S_ISBLK(st.st_mode) ? "block device" : "socket", strcmp(cur, path) ? " (via symlink to " : "",
                                strcmp(cur, path) ? cur : "");
            break;
        }
        if (hops == 40) return eeh_fail(err, EEH_E_IO, "cannot write '%s': too many levels of symbolic links", path);
        char link[EEH_IO_PATH_MAX];
        ssize_t n = readlink(cur, link, sizeof link - 1);
        if (n < 0) return eeh_fail(err, EEH_E_IO, "cannot write '%s': cannot read the symlink '%s': %s", path, cur, strerror(errno));
        link[n] = '\0';
        if (link[0] == '/') {
            memcpy(cur, link, (size_t)n + 1);
        } else {
            /* relative to the link's own directory */
            char *slash = strrchr(cur, '/');
            size_t dl = slash ? (size_t)(slash - cur) + 1 : 0;
            if (dl + (size_t)n + 1 > sizeof cur) return eeh_fail(err, EEH_E_IO, "%.60s...: path too long", path);
            memmove(cur + dl, link, (size_t)n + 1);
        }
    }
    *kind = OUT_FILE;
    snprintf(dest, EEH_IO_PATH_MAX, "%s", cur);
    return EEH_OK;
}

/* Create the temporary file for path (and its parent directories). */
static eeh_status add_item(eeh_commit *g, const char *path, FILE **fp, eeh_error *err)
{
    if (g->failed) return eeh_fail(err, EEH_E_IO, "%s: an earlier file of this output group failed", path);
    size_t len = strlen(path);
    const char *slash = strrchr(path, '/');
    const char *base = slash ? slash + 1 : path;
    if (len == 0 || *base == '\0') {
        g->failed = 1;
        return eeh_fail(err, EEH_E_IO, "'%s': not a file name", path);
    }
    if (len + 16 >= EEH_IO_PATH_MAX) {
        g->failed = 1;
        return eeh_fail(err, EEH_E_IO, "%.60s...: path too long", path);
    }
    struct stat tst;
    if (stat(path, &tst) == 0 && S_ISDIR(tst.st_mode)) {
        /* found now rather than at the rename, after the work is done */
        g->failed = 1;
        return eeh_fail(err, EEH_E_IO, "cannot write '%s': it is a directory (give a file name)", path);
    }
    if (slash && slash != path) {
        char dir[EEH_IO_PATH_MAX];
        memcpy(dir, path, (size_t)(slash - path));
        dir[slash - path] = '\0';
        eeh_status st = mkdir_p(g, dir, err);
        if (st) {
            g->failed = 1;
            return st;
        }
    }
    char dest[EEH_IO_PATH_MAX];
    int kind = OUT_FILE, out_fd = -1;
    eeh_status ks = out_kind(path, dest, &kind, &out_fd, err);
    if (ks) {
        g->failed = 1;
        return ks;
    }
    if (kind == OUT_FD && (out_fd == 0 || fcntl(out_fd, F_GETFL) < 0 || (fcntl(out_fd, F_GETFL) & O_ACCMODE) == O_RDONLY)) {
        g->failed = 1;
        return eeh_fail(err, EEH_E_IO, "cannot write '%s': descriptor %d is %s", path, out_fd,
                        out_fd == 0 ? "standard input" : fcntl(out_fd, F_GETFL) < 0 ? "not open" : "open for reading only");
    }
    if (g->n_items == g->cap_items) {
        size_t cap = g->cap_items ? 2 * g->cap_items : 4;
        eeh_commit_item *it = realloc(g->items, cap * sizeof *it);
        if (!it) {
            g->failed = 1;
            return eeh_fail(err, EEH_E_NOMEM, "out of memory");
        }
        g->items = it;
        g->cap_items = cap;
    }
    /* DIR/.NAME.tmp.XXXXXX: hidden, in the target's directory so that the
     * rename stays within one file system. */
    char tmp[EEH_IO_PATH_MAX];
    if (kind == OUT_FILE) {
        const char *ds = strrchr(dest, '/');
        const char *db = ds ? ds + 1 : dest;
        if ((size_t)snprintf(tmp, sizeof tmp, "%.*s.%s.tmp.XXXXXX", (int)(db - dest), dest, db) >= sizeof tmp) {
            g->failed = 1;
            return eeh_fail(err, EEH_E_IO, "%.60s...: path too long", dest);
        }
    } else {
        /* never a file beside a device node: the temporary directory */
        const char *td = getenv("TMPDIR");
        if (!td || td[0] != '/' || strlen(td) > 256 || strpbrk(td, "'\"\\")) td = "/tmp"; /* quotes: gnuplot's names */
        snprintf(tmp, sizeof tmp, "%s/eeh-output.tmp.XXXXXX", td);
    }
    int fd = mkstemp(tmp);
    if (fd < 0) {
        g->failed = 1;
        return eeh_fail(err, EEH_E_IO, "cannot create a temporary file for '%s': %s", path, strerror(errno));
    }
    /* mkstemp makes the file 0600; outputs are ordinary files. (The umask
     * cannot be read without changing it, which is not thread-safe.) */
    fchmod(fd, 0644);
    eeh_commit_item *it = &g->items[g->n_items];
    it->fp = NULL;
    it->backup = NULL;
    it->moved = it->renamed = 0;
    it->direct = kind != OUT_FILE;
    it->fd = kind == OUT_FD ? out_fd : -1;
    it->target = dup_str(path);
    it->dest = dup_str(kind == OUT_FD ? path : dest);
    it->tmp = dup_str(tmp);
    if (fp) it->fp = fdopen(fd, "w");
    else close(fd);
    if (!it->target || !it->dest || !it->tmp || (fp && !it->fp)) {
        if (fp && !it->fp) close(fd);
        if (it->fp) fclose(it->fp);
        unlink(tmp);
        free(it->target);
        free(it->dest);
        free(it->tmp);
        g->failed = 1;
        return eeh_fail(err, EEH_E_NOMEM, "cannot open a temporary file for '%s'", path);
    }
    g->n_items++;
    if (fp) *fp = it->fp;
    return EEH_OK;
}

eeh_status eeh_commit_open(eeh_commit *g, const char *path, FILE **fp, eeh_error *err)
{
    *fp = NULL;
    return add_item(g, path, fp, err);
}

eeh_status eeh_commit_reserve(eeh_commit *g, const char *path, char *tmp, size_t n, eeh_error *err)
{
    eeh_status st = add_item(g, path, NULL, err);
    if (st == EEH_OK && (st = eeh_commit_tmpname(g, path, tmp, n, err)) != EEH_OK) g->failed = 1;
    return st;
}

eeh_status eeh_commit_tmpname(const eeh_commit *g, const char *path, char *tmp, size_t n, eeh_error *err)
{
    for (size_t i = g->n_items; i-- > 0;)
        if (strcmp(g->items[i].target, path) == 0) {
            if (strlen(g->items[i].tmp) >= n) return eeh_fail(err, EEH_E_IO, "%s: temporary name too long", path);
            memcpy(tmp, g->items[i].tmp, strlen(g->items[i].tmp) + 1);
            return EEH_OK;
        }
    return eeh_fail(err, EEH_E_IO, "%s: not in this output group", path);
}

eeh_status eeh_commit_blame(const eeh_commit *g, const FILE *fp, eeh_error *err)
{
    if (!err) return EEH_E_IO;
    for (size_t i = 0; fp && i < g->n_items; i++)
        if (g->items[i].fp == fp && !strstr(err->msg, g->items[i].target)) {
            eeh_error_prefix(err, "'%s': ", g->items[i].target);
            break;
        }
    return err->status;
}

/* Copy a direct item's temporary file into its FIFO, device or descriptor
 * (opened for writing only: never created, truncated or replaced). 0 or -1
 * with errno. */
static int copy_direct(const eeh_commit_item *it)
{
    int in = open(it->tmp, O_RDONLY | O_CLOEXEC);
    if (in < 0) return -1;
    int out = it->fd;
    if (out == 1) fflush(stdout); /* what eeh printed before comes first */
    if (out == 2) fflush(stderr);
    if (out < 0) {
        /* O_NONBLOCK: a FIFO nobody reads fails (ENXIO) instead of
         * blocking with the signals held (eeh_commit_begin) */
        out = open(it->dest, O_WRONLY | O_NOCTTY | O_CLOEXEC | O_NONBLOCK);
        if (out >= 0) fcntl(out, F_SETFL, fcntl(out, F_GETFL) & ~O_NONBLOCK);
    }
    if (out < 0) {
        int e = errno;
        close(in);
        errno = e;
        return -1;
    }
    char buf[65536];
    int rc = 0;
    for (;;) {
        ssize_t n = read(in, buf, sizeof buf);
        if (n < 0 && errno == EINTR) continue;
        if (n <= 0) {
            rc = n < 0 ? -1 : 0;
            break;
        }
        for (ssize_t off = 0; off < n;) {
            ssize_t w = write(out, buf + off, (size_t)(n - off));
            if (w < 0 && errno == EINTR) continue;
            if (w <= 0) {
                if (w == 0) errno = EIO;
                rc = -1;
                break;
            }
            off += w;
        }
        if (rc) break;
    }
    int e = errno;
    close(in);
    if (it->fd < 0 && close(out) != 0 && rc == 0) rc = -1, e = errno;
    errno = e;
    return rc;
}

eeh_status eeh_commit_finish(eeh_commit *g, eeh_error *err)
{
    if (g->failed) {
        eeh_commit_abort(g);
        if (err && err->status == EEH_OK) eeh_fail(err, EEH_E_IO, "output group failed");
        return err ? err->status : EEH_E_IO;
    }
    /* Close everything first: a write error (disk full) shows up here. */
    for (size_t i = 0; i < g->n_items; i++) {
        eeh_commit_item *it = &g->items[i];
        if (!it->fp) continue;
        int bad = fflush(it->fp) != 0 || ferror(it->fp);
        int e = errno;
        if (!bad && g->sync && fsync(fileno(it->fp)) != 0) bad = 1, e = errno;
        if (fclose(it->fp) != 0 && !bad) bad = 1, e = errno;
        it->fp = NULL;
        if (bad) {
            eeh_fail(err, EEH_E_IO, "cannot write '%s': %s", it->target, strerror(e));
            eeh_commit_abort(g);
            return EEH_E_IO;
        }
    }
    /* All or nothing: a file that is replaced is first kept under a backup
     * name (a hard link, so the target itself is replaced atomically); if
     * a later rename fails, every file renamed so far is put back (or
     * removed, if it is new) and the group's directories are removed. */
    int failed_at = -1, e = 0;
    for (size_t i = 0; i < g->n_items && failed_at < 0; i++) {
        eeh_commit_item *it = &g->items[i];
        if (it->direct) continue; /* copied in below, once every rename is through */
        struct stat tst;
        if (lstat(it->dest, &tst) == 0 && !S_ISDIR(tst.st_mode)) {
            size_t n = strlen(it->tmp) + 5;
            it->backup = malloc(n);
            if (!it->backup) {
                e = ENOMEM, failed_at = (int)i;
                break;
            }
            snprintf(it->backup, n, "%s.old", it->tmp);
            if (link(it->dest, it->backup) != 0) {
                /* no hard links here (some file systems): move it aside */
                if (rename(it->dest, it->backup) != 0) {
                    e = errno, failed_at = (int)i;
                    free(it->backup), it->backup = NULL;
                    break;
                }
                it->moved = 1;
            }
        }
        if (rename(it->tmp, it->dest) != 0) {
            e = errno, failed_at = (int)i;
            if (it->moved && rename(it->backup, it->dest) == 0) it->moved = 0;
            break;
        }
        it->renamed = 1;
    }
    int copy_failed = 0;
    for (size_t i = 0; i < g->n_items && failed_at < 0; i++) {
        eeh_commit_item *it = &g->items[i];
        if (!it->direct) continue;
        if (copy_direct(it) != 0) e = errno, failed_at = (int)i, copy_failed = 1 + (errno == ENXIO);
        else unlink(it->tmp);
    }
    if (failed_at >= 0) {
        if (copy_failed == 2)
            eeh_fail(err, EEH_E_IO, "cannot write '%s': a FIFO that no process has open for reading (start the reader "
                     "first); no other file of this output written", g->items[failed_at].target);
        else if (copy_failed)
            eeh_fail(err, EEH_E_IO, "cannot write '%s': %s; no other file of this output written",
                     g->items[failed_at].target, strerror(e));
        else
            eeh_fail(err, EEH_E_IO, "cannot rename into '%s': %s; no file of this output written",
                     g->items[failed_at].target, strerror(e));
        for (size_t j = g->n_items; j-- > 0;) {
            eeh_commit_item *it = &g->items[j];
            if (it->renamed) {
                if (it->backup) rename(it->backup, it->dest);
                else unlink(it->dest);
            } else {
                unlink(it->tmp);
                if (it->backup && it->moved) rename(it->backup, it->dest);
                else if (it->backup) unlink(it->backup);
            }
            free(it->backup), it->backup = NULL;
        }
        while (g->n_dirs > 0) {
            char *d = g->dirs[--g->n_dirs];
            rmdir(d);
            free(d);
        }
        release(g);
        return EEH_E_IO;
    }
    for (size_t i = 0; i < g->n_items; i++) {
        if (g->items[i].backup) unlink(g->items[i].backup);
        free(g->items[i].backup);
        g->items[i].backup = NULL;
    }
    release(g);
    return EEH_OK;
}

eeh_status eeh_write_atomic(const char *path, eeh_write_fn write, void *ctx, eeh_error *err)
{
    eeh_commit g;
    FILE *fp;
    eeh_commit_begin(&g);
    eeh_status st = eeh_commit_open(&g, path, &fp, err);
    if (st == EEH_OK) st = write(fp, ctx, err);
    if (st) {
        eeh_commit_abort(&g);
        return st;
    }
    return eeh_commit_finish(&g, err);
}
