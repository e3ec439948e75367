/* textline.h: one line of a text input file, read strictly (internal;
 * src/io/textline.c). The line reader of every CSV input: the irregularity
 * profile (irregularity.file) and a calibration target's measured trace
 * (trace = CSV), so both refuse the same things with FILE:LINE. */
#ifndef EEH_IO_TEXTLINE_H
#define EEH_IO_TEXTLINE_H

#include <stddef.h>
#include <stdio.h>

#include "eeh/status.h"

/* Read line `lineno` (1-based, for messages) of f into buf (at least
 * max_line + 1 bytes): the line end (LF, CRLF or CR) is removed. Returns 1
 * for a line, 0 at the end of the file, -1 on an error, one line in err
 * "PATH:LINE: WHAT: ..." (WHAT names the input, e.g. "key
 * 'irregularity.file'"): a NUL byte (not a text file), a line longer than
 * max_line characters, more than max_bytes bytes in the file (*bytes counts
 * every byte read so far; `limit` names whose limit, e.g. "a profile"), a
 * read error. The caller holds f's lock (flockfile): getc_unlocked. */
int eeh_text_line(FILE *f, const char *path, size_t lineno, const char *what, char *buf, size_t max_line,
                  size_t *bytes, size_t max_bytes, const char *limit, eeh_error *err);

#endif
