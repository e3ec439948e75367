/* sets.c: named parameter sets, selected by `[problem] parameter_set = NAME`
 * as the first entry of a problem file (src/io/problem.c).
 *
 * A set is the text of src/params/sets/NAME.ini (model sections only),
 * embedded into the library at build time by CMakeLists.txt, so a problem
 * file that names a set reads the same values wherever the binary runs. The
 * registry defaults stay the plain default; a set overrides some of them and
 * the problem file may override the set. */
#include <stddef.h>
#include <string.h>

#include "eeh/params.h"
#include "parameter_sets.h"

const char *eeh_parameter_set_text(const char *name, size_t *len)
{
    for (size_t i = 0; eeh_sets[i].name; i++)
        if (!strcmp(eeh_sets[i].name, name)) {
            if (len) *len = eeh_sets[i].len;
            return (const char *)eeh_sets[i].text;
        }
    return NULL;
}

void eeh_parameter_set_names(char *buf, size_t n)
{
    size_t used = 0;
    if (n == 0) return;
    buf[0] = '\0';
    for (size_t i = 0; eeh_sets[i].name && used + 1 < n; i++) {
        size_t k = strlen(eeh_sets[i].name) + (i ? 2 : 0);
        if (used + k + 1 > n) break;
        if (i) strcpy(buf + used, ", "), used += 2;
        strcpy(buf + used, eeh_sets[i].name), used += strlen(eeh_sets[i].name);
    }
}
