/* markdown.c: Markdown tables for report.md files. */
#include <errno.h>
#include <string.h>

#include "eeh/report.h"
#include "util/util.h"

static int cell(FILE *fp, const char *s)
{
    int bad = fputs("| ", fp) == EOF;
    for (; s && *s; s++) {
        if (*s == '|') bad |= fputc('\\', fp) == EOF;
        bad |= fputc(*s == '\n' ? ' ' : *s, fp) == EOF;
    }
    return bad | (fputc(' ', fp) == EOF);
}

eeh_status eeh_md_table(FILE *fp, size_t ncols, const char *const *header, size_t nrows, const char *const *cells,
                        eeh_error *err)
{
    errno = 0;
    int bad = 0;
    for (size_t c = 0; c < ncols; c++) bad |= cell(fp, header[c]);
    bad |= fputs("|\n", fp) == EOF;
    for (size_t c = 0; c < ncols; c++) bad |= fputs("|---", fp) == EOF;
    bad |= fputs("|\n", fp) == EOF;
    for (size_t r = 0; r < nrows; r++) {
        for (size_t c = 0; c < ncols; c++) bad |= cell(fp, cells[r * ncols + c]);
        bad |= fputs("|\n", fp) == EOF;
    }
    return bad ? eeh_fail(err, EEH_E_IO, "cannot write Markdown table: %s", strerror(errno ? errno : EIO)) : EEH_OK;
}
