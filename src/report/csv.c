/* csv.c: a trace as CSV ("name [unit]" header, %.9g values). */
#include <errno.h>
#include <string.h>

#include "eeh/report.h"

eeh_status eeh_trace_write_csv(FILE *fp, const eeh_trace *tr, eeh_error *err)
{
    int bad = 0;
    errno = 0;
    for (size_t c = 0; c < tr->n_channels; c++)
        bad |= fprintf(fp, "%s%s [%s]", c ? "," : "", tr->names[c] ? tr->names[c] : "?",
                       tr->units[c] ? tr->units[c] : "?") < 0;
    bad |= fputc('\n', fp) == EOF;
    for (size_t i = 0; i < tr->n_samples && !bad; i++) {
        for (size_t c = 0; c < tr->n_channels; c++)
            bad |= fprintf(fp, c ? ",%.9g" : "%.9g", tr->data[i * tr->n_channels + c]) < 0;
        bad |= fputc('\n', fp) == EOF;
    }
    return bad ? eeh_fail(err, EEH_E_IO, "cannot write CSV: %s", strerror(errno ? errno : EIO)) : EEH_OK;
}
