/* fuzz_companion.c: libFuzzer target for eeh_companions_import, which
 * reads the companion runs an MPI rank receives from rank 0 (an
 * eeh_companions_export of a summary, or of a drive: summary and trace).
 *
 * Build: CC=clang cmake -S . -B build-fuzz -DEEH_FUZZ=ON && cmake --build build-fuzz --target fuzz_companion
 * Run:   build-fuzz/fuzz/fuzz_companion -max_total_time=30 fuzz/corpus-companion
 *
 * Structure-aware: the bytes imported are a real export (computed once: a
 * 5 ms drive of the default problem, and a summary) with the input XORed
 * onto them, cut short by the input's first two bytes; so the all-zero
 * input imports the export itself. Properties besides memory safety: the
 * status is EEH_OK, EEH_E_INPUT or EEH_E_NOMEM, an error is one line; an
 * import that succeeds holds the run, and exporting it again gives the
 * bytes imported exactly (names and units made static keep their text);
 * the unchanged export always imports. */
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "eeh/evaluate.h"
#include "eeh/params.h"

typedef struct base {
    eeh_params p;
    int kind;
    unsigned char *bytes;
    size_t len;
} base;

static void make(base *b, eeh_params *p, int kind)
{
    eeh_error err = {0};
    eeh_companions *c;
    eeh_evaluator *ev;
    eeh_summary s;
    void *buf;
    if (eeh_companions_create(&c, 0, &err) || eeh_evaluator_create_shared(&ev, c, &err) ||
        eeh_companion_run(ev, p, kind, &s, &err) || eeh_companions_export(c, p, kind, &buf, &b->len, &err))
        abort();
    b->bytes = buf, b->p = *p, b->kind = kind;
    eeh_evaluator_destroy(ev);
    eeh_companions_destroy(c);
}

static const base *bases(void)
{
    static base b[2];
    static int ready;
    if (!ready) {
        eeh_params p;
        eeh_error err = {0};
        eeh_params_default(&p);
        if (eeh_params_set(&p, "solver.duration", "0.005", &err)) abort();
        make(&b[0], &p, EEH_COMPANION_DRIVE);
        make(&b[1], &p, EEH_COMPANION_NOEEH);
        ready = 1;
    }
    return b;
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    const base *b = &bases()[size && (data[0] & 0x80) ? 1 : 0];
    size_t cut = size >= 2 ? ((size_t)(data[0] & 0x7f) << 8 | data[1]) % (b->len + 1) : 0;
    size_t len = b->len - cut;
    unsigned char *in = malloc(len ? len : 1);
    if (!in) return 0;
    memcpy(in, b->bytes, len);
    for (size_t i = 2; i < size && i - 2 < len; i++) in[i - 2] ^= data[i];
    eeh_companions *c;
    eeh_error err = {0};
    if (eeh_companions_create(&c, 0, &err)) abort();
    eeh_status st = eeh_companions_import(c, &b->p, b->kind, in, len, &err);
    if (st != EEH_OK && st != EEH_E_INPUT && st != EEH_E_NOMEM) abort();
    if (st != EEH_OK && (!err.msg[0] || strchr(err.msg, '\n'))) abort();
    int unchanged = !memcmp(in, b->bytes, len) && len == b->len;
    if (unchanged && st != EEH_OK) abort();
    if (st == EEH_OK) {
        if (!eeh_companions_find(c, &b->p, b->kind, NULL)) abort();
        void *out;
        size_t n;
        if (eeh_companions_export(c, &b->p, b->kind, &out, &n, &err)) abort();
        if (n != len || memcmp(out, in, n)) abort();
        free(out);
    }
    eeh_companions_destroy(c);
    free(in);
    return 0;
}
