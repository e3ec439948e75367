/* textline.c: one line of a text input file, read strictly (textline.h). */
#include "io/textline.h"

#include <errno.h>
#include <string.h>

int eeh_text_line(FILE *f, const char *path, size_t lineno, const char *what, char *buf, size_t max_line,
                  size_t *bytes, size_t max_bytes, const char *limit, eeh_error *err)
{
    size_t n = 0;
    int c, any = 0;
    while ((c = getc_unlocked(f)) != EOF) { /* the caller holds the lock */
        any = 1;
        if (++*bytes > max_bytes) {
            eeh_fail(err, EEH_E_INPUT, "%s:%zu: %s: larger than %zu bytes (the limit of %s)", path, lineno, what,
                     max_bytes, limit);
            return -1;
        }
        if (c == '\n') break;
        if (c == '\r') {
            int d = getc_unlocked(f);
            if (d == '\n') ++*bytes;
            else if (d != EOF) ungetc(d, f);
            break;
        }
        if (c == '\0') {
            eeh_fail(err, EEH_E_INPUT, "%s:%zu: %s: line contains a NUL byte (not a text file?)", path, lineno, what);
            return -1;
        }
        if (n == max_line) {
            eeh_fail(err, EEH_E_INPUT, "%s:%zu: %s: line longer than %zu characters", path, lineno, what, max_line);
            return -1;
        }
        buf[n++] = (char)c;
    }
    buf[n] = '\0';
    if (c == EOF && ferror(f)) {
        eeh_fail(err, EEH_E_IO, "%s: %s: read error: %s", path, what, strerror(errno ? errno : EIO));
        return -1;
    }
    return any ? 1 : 0;
}
