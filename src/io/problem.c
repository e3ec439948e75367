/* problem.c: problem files (INI, read with libinih) and `--set key=value`.
 *
 * libinih does not pass line numbers to the handler, so the text is fed to
 * ini_parse_stream through our own line reader, which counts lines and
 * also does what libinih would otherwise do silently wrong for us:
 *   - a line longer than libinih's buffer would be split into pieces; we
 *     refuse it with a clear message instead;
 *   - an indented line would be taken as the continuation of the previous
 *     value (multi-line values); we strip leading blanks, so indentation
 *     is only cosmetic;
 *   - section names longer than libinih's 50-byte buffer would be cut;
 *   - NUL bytes would hide the rest of a line;
 *   - a line is ended by LF, CRLF or a lone CR (old Mac files): libinih
 *     alone would see a CR-only file as one line and drop every key;
 *   - text after a section header's ']' ("[vehicle] speed = 10") would
 *     be ignored by libinih; we refuse it with file:line (a comment after
 *     ']' is fine). A key is never dropped: it is set, or the read fails.
 * Inline comments start with ';' or '#' after a blank and are removed here,
 * except on the lines of a list (list_key below: `vary`, `weights`, `set`
 * of study sections, eeh.positions), where ';' is part of the value (the
 * separator of `vary` and `weights` lists) and only '#' after a blank
 * starts a comment: libinih's rule would otherwise cut "vary = a: 1 2 ; b: 3 4" at
 * " ;" and silently drop the second list (docs/problem-format.md).
 *
 * Every value goes through the registry (eeh_params_set), which checks it
 * and writes the message; this file adds the source ("FILE:LINE: "). The
 * problem is parsed into a copy and committed only on success, so a failed
 * read leaves the caller's problem unchanged. */
#include <errno.h>
#include <ini.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "eeh/problem.h"

/* libinih's section buffer (MAX_SECTION in ini.c) holds 49 characters. */
#define INIH_MAX_SECTION 49
/* Largest problem file we read (a problem file is a few kB). */
#define MAX_FILE_BYTES (1u << 20)

static const char *const study_words[] = {"study", "variable", "objective", "constraint", "scan",
                                          "pareto", "check", "scenario", "scenarios", "traffic",
                                          "target", "calibrate", NULL};

typedef struct reader {
    /* input */
    const char *source; /* file name for messages */
    const char *text;
    size_t len, pos;
    const char *dir;    /* directory of the file, for relative paths; "" = none */
    size_t dir_len;
    /* state */
    int line;           /* line most recently handed to libinih (1-based) */
    int section_line;   /* line of the latest [section] header */
    int in_study;       /* 1: the latest [section] header is a study section */
    char section[INIH_MAX_SECTION + 2]; /* its name, normalised ("" before the first) */
    eeh_problem *pb;    /* the working copy */
    size_t extra_start; /* first study entry added by this read */
    int *key_line;      /* per registry entry: line where this read set it, 0 = not */
    int entries;        /* key = value lines handled so far */
    /* first error */
    int failed;
    eeh_error *err;
} reader;

static int is_blank(char c) { return c == ' ' || c == '\t'; }
static int is_study_section(const char *section);
static void normalise_section(const char *in, char *out, size_t n);

/* 1 if the line s (n characters, "key = value") sets a list: `vary`,
 * `weights` or `set` of a study section (the separator of `vary` and
 * `weights` is ';'; in `set` a ';' is refused by the value's own parser
 * rather than read as a comment), or a list key of the registry
 * (EEH_PT_LIST: eeh.positions) in a model section. */
static int list_key(const char *s, size_t n, int in_study, const char *section)
{
    static const char *const keys[] = {"vary", "weights", "set", NULL};
    size_t k = 0;
    while (k < n && s[k] != '=' && s[k] != ':') k++;
    if (k == n) return 0;
    while (k > 0 && is_blank(s[k - 1])) k--;
    if (in_study) {
        for (int i = 0; keys[i]; i++)
            if (strlen(keys[i]) == k && memcmp(s, keys[i], k) == 0) return 1;
        return 0;
    }
    char full[128];
    if (!section[0] || (size_t)snprintf(full, sizeof full, "%s.%.*s", section, (int)k, s) >= sizeof full) return 0;
    const eeh_param_info *in = eeh_param_find(full);
    return in && in->type == EEH_PT_LIST;
}

/* The fgets-style reader: one line per call, cleaned up (see above). */
static char *read_line(char *str, int num, void *stream)
{
    reader *r = stream;
    if (r->failed || r->pos >= r->len || num < 4) return NULL;
    const char *s = r->text + r->pos;
    size_t avail = r->len - r->pos;
    size_t n = 0;
    while (n < avail && s[n] != '\n' && s[n] != '\r') n++;
    /* the line end: LF, CRLF or CR */
    size_t end = n;
    if (end < avail) end += (s[end] == '\r' && end + 1 < avail && s[end + 1] == '\n') ? 2 : 1;
    r->pos += end;
    r->line++;
    if (memchr(s, '\0', n)) {
        r->failed = 1;
        eeh_fail(r->err, EEH_E_INPUT, "%s:%d: line contains a NUL byte (not a text file?)", r->source, r->line);
        return NULL;
    }
    if (r->line == 1 && n >= 3 && memcmp(s, "\xEF\xBB\xBF", 3) == 0) s += 3, n -= 3; /* UTF-8 BOM */
    while (n > 0 && is_blank(*s)) s++, n--;
    while (n > 0 && is_blank(s[n - 1])) n--;
    if (n > 0 && (*s == ';' || *s == '#')) n = 0; /* whole-line comment */
    int semicolon_comments = !(n > 0 && *s != '[' && list_key(s, n, r->in_study, r->section));
    for (size_t i = 1; i < n; i++)                /* inline comment */
        if (((s[i] == ';' && semicolon_comments) || s[i] == '#') && is_blank(s[i - 1])) {
            n = i;
            while (n > 0 && is_blank(s[n - 1])) n--;
            break;
        }
    /* On a list line libinih would still cut the value at a ';' after
     * white space (its own inline-comment rule): drop the white space
     * before each ';' there (insignificant in every list syntax). */
    char list_line[INI_MAX_LINE];
    if (!semicolon_comments && n < sizeof list_line) {
        size_t k = 0;
        for (size_t i = 0; i < n; i++) {
            if (s[i] == ';')
                while (k > 0 && (list_line[k - 1] == ' ' || list_line[k - 1] == '\t' || list_line[k - 1] == '\v' ||
                                 list_line[k - 1] == '\f'))
                    k--;
            list_line[k++] = s[i];
        }
        s = list_line, n = k;
    }
    /* libinih needs room for the newline and the terminator. */
    size_t max = (size_t)num - 2;
    if (n > max) {
        r->failed = 1;
        eeh_fail(r->err, EEH_E_INPUT, "%s:%d: line too long (%zu characters without comments; at most %zu)",
                 r->source, r->line, n, max);
        return NULL;
    }
    if (n > 0 && *s == '[') {
        r->section_line = r->line;
        const char *close = memchr(s, ']', n);
        char name[INIH_MAX_SECTION + 2], norm[INIH_MAX_SECTION + 2];
        size_t w = close ? (size_t)(close - s - 1) : 0;
        if (w < sizeof name) {
            memcpy(name, s + 1, w);
            name[w] = '\0';
            normalise_section(name, norm, sizeof norm);
            r->in_study = is_study_section(norm);
            memcpy(r->section, norm, sizeof r->section);
        }
        if (close && (size_t)(close - s - 1) > INIH_MAX_SECTION) {
            r->failed = 1;
            eeh_fail(r->err, EEH_E_INPUT, "%s:%d: section name too long (at most %d characters)", r->source, r->line,
                     INIH_MAX_SECTION);
            return NULL;
        }
        if (close) {
            /* Only blanks or a comment may follow ']'. */
            const char *after = close + 1, *stop = s + n;
            while (after < stop && is_blank(*after)) after++;
            if (after < stop && *after != ';' && *after != '#') {
                r->failed = 1;
                eeh_fail(r->err, EEH_E_INPUT,
                         "%s:%d: text after ']' of [%.*s]: '%.*s'; put each 'key = value' on a line of its own",
                         r->source, r->line, (int)(close - s - 1), s + 1, (int)(stop - after > 60 ? 60 : stop - after),
                         after);
                return NULL;
            }
            n = (size_t)(close + 1 - s);
        }
    }
    memcpy(str, s, n);
    str[n] = '\n';
    str[n + 1] = '\0';
    return str;
}

static int fail_here(reader *r, const char *fmt, const char *a, const char *b)
{
    r->failed = 1;
    eeh_fail(r->err, EEH_E_INPUT, fmt, r->source, r->line, a, b);
    return 0;
}

/* Section name with surrounding blanks removed and inner runs of blanks
 * collapsed: "[ variable   lever.EI ]" -> "variable lever.EI". */
static void normalise_section(const char *in, char *out, size_t n)
{
    size_t k = 0;
    int pending = 0;
    for (; *in && k + 1 < n; in++) {
        if (is_blank(*in)) {
            pending = k > 0;
            continue;
        }
        if (pending && k + 2 < n) out[k++] = ' ';
        pending = 0;
        out[k++] = *in;
    }
    out[k] = '\0';
}

static int is_study_section(const char *section)
{
    size_t w = strcspn(section, " ");
    for (int i = 0; study_words[i]; i++)
        if (strlen(study_words[i]) == w && strncmp(section, study_words[i], w) == 0) return 1;
    return 0;
}

static int is_model_section(const char *section)
{
    size_t n, len = strlen(section);
    const eeh_param_info *t = eeh_param_table(&n);
    for (size_t i = 0; i < n; i++)
        if (strncmp(t[i].key, section, len) == 0 && t[i].key[len] == '.') return 1;
    return 0;
}

/* "vehicle, rail, track, ..." in registry order, each once. */
static void model_sections(char *buf, size_t size)
{
    size_t n, off = 0;
    const eeh_param_info *t = eeh_param_table(&n);
    buf[0] = '\0';
    for (size_t i = 0; i < n && off < size; i++) {
        size_t w = strcspn(t[i].key, ".");
        int seen = 0;
        for (size_t j = 0; j < i && !seen; j++) seen = strncmp(t[j].key, t[i].key, w + 1) == 0;
        if (!seen) off += (size_t)snprintf(buf + off, size - off, "%s%.*s", off ? ", " : "", (int)w, t[i].key);
    }
}

static int add_study_entry(reader *r, const char *section, const char *name, const char *value)
{
    eeh_problem *pb = r->pb;
    if (strlen(name) >= sizeof pb->extra[0].key)
        return fail_here(r, "%s:%d: key '%s' in [%s] too long", name, section);
    if (strlen(value) >= sizeof pb->extra[0].value)
        return fail_here(r, "%s:%d: value of key '%s' in [%s] too long", name, section);
    for (size_t i = r->extra_start; i < pb->n_extra; i++)
        if (strcmp(pb->extra[i].section, section) == 0 && strcmp(pb->extra[i].key, name) == 0) {
            r->failed = 1;
            eeh_fail(r->err, EEH_E_INPUT, "%s:%d: key '%s' in [%s] given twice (first at line %d)", r->source,
                     r->line, name, section, pb->extra[i].line);
            return 0;
        }
    if (pb->n_extra == pb->cap_extra) {
        size_t cap = pb->cap_extra ? 2 * pb->cap_extra : 16;
        eeh_problem_entry *e = realloc(pb->extra, cap * sizeof *e);
        if (!e) {
            r->failed = 1;
            eeh_fail(r->err, EEH_E_NOMEM, "%s:%d: out of memory", r->source, r->line);
            return 0;
        }
        pb->extra = e;
        pb->cap_extra = cap;
    }
    eeh_problem_entry *e = &pb->extra[pb->n_extra++];
    memset(e, 0, sizeof *e);
    snprintf(e->section, sizeof e->section, "%s", section);
    snprintf(e->key, sizeof e->key, "%s", name);
    snprintf(e->value, sizeof e->value, "%s", value);
    e->line = r->line;
    return 1;
}

/* [problem] parameter_set = NAME: the named set (src/params/sets.c) read
 * first, so that the rest of the file overrides it. */
static int problem_entry(reader *r, const char *name, const char *value)
{
    if (strcmp(name, "parameter_set"))
        return fail_here(r, "%s:%d: [problem] %s: unknown key; allowed parameter_set = NAME%s", name, "");
    if (r->entries != 1)
        return fail_here(r, "%s:%d: [problem] parameter_set = %s: must be the first entry of the file%s", value, "");
    size_t len = 0;
    const char *text = eeh_parameter_set_text(value, &len);
    if (!text) {
        char names[256];
        eeh_parameter_set_names(names, sizeof names);
        r->failed = 1;
        eeh_fail(r->err, EEH_E_INPUT, "%s:%d: [problem] parameter_set = %s: unknown set; allowed %s", r->source, r->line,
                 value, names[0] ? names : "(none built in)");
        return 0;
    }
    char source[96];
    snprintf(source, sizeof source, "(parameter set %.40s)", value);
    snprintf(r->pb->parameter_set, sizeof r->pb->parameter_set, "%.*s", (int)sizeof r->pb->parameter_set - 1, value);
    size_t n_extra = r->pb->n_extra;
    if (eeh_problem_parse(r->pb, source, text, len, r->err) != EEH_OK || r->pb->n_extra != n_extra) {
        if (r->pb->n_extra != n_extra) eeh_fail(r->err, EEH_E_INPUT, "%s: a parameter set holds model sections only", source);
        r->failed = 1;
        eeh_error_prefix(r->err, "%s:%d: ", r->source, r->line);
        return 0;
    }
    return 1;
}

static int handler(void *user, const char *raw_section, const char *name, const char *value)
{
    reader *r = user;
    if (r->failed) return 0;
    char section[INIH_MAX_SECTION + 2];
    normalise_section(raw_section, section, sizeof section);
    if (section[0] == '\0')
        return fail_here(r, "%s:%d: key '%s' outside a section%s (put it under its [section]; run `eeh keys`)", name,
                         "");
    r->entries++;
    if (!strcmp(section, "problem")) return problem_entry(r, name, value);
    if (is_study_section(section)) return add_study_entry(r, section, name, value);

    if (!is_model_section(section)) {
        char list[512];
        model_sections(list, sizeof list);
        r->failed = 1;
        eeh_fail(r->err, EEH_E_INPUT,
                 "%s:%d: unknown section [%s] (model sections: %s; study sections: study, variable KEY, objective, "
                 "constraint NAME, scan, pareto, check, scenario NAME, scenarios, traffic, target NAME, calibrate; "
                 "[problem] parameter_set; run `eeh keys`)",
                 r->source, r->section_line ? r->section_line : r->line, section, list);
        return 0;
    }
    char key[128];
    if ((size_t)snprintf(key, sizeof key, "%s.%s", section, name) >= sizeof key)
        return fail_here(r, "%s:%d: key '%s' in [%s] too long", name, section);
    size_t n;
    const eeh_param_info *t = eeh_param_table(&n);
    const eeh_param_info *info = eeh_param_find(key);
    if (info) {
        size_t idx = (size_t)(info - t);
        if (r->key_line[idx]) {
            r->failed = 1;
            eeh_fail(r->err, EEH_E_INPUT, "%s:%d: key '%s' given twice (first at line %d)", r->source, r->line, key,
                     r->key_line[idx]);
            return 0;
        }
        r->key_line[idx] = r->line;
    }
    char path[EEH_PATH_LEN + 1];
    if (info && info->type == EEH_PT_PATH && value[0] != '/' && value[0] != '\0' && r->dir_len > 0) {
        /* Paths in a problem file are relative to the file's directory. */
        if ((size_t)snprintf(path, sizeof path, "%.*s/%s", (int)r->dir_len, r->dir, value) >= EEH_PATH_LEN)
            return fail_here(r, "%s:%d: key '%s': path too long after adding the problem file's directory%s", key,
                             "");
        value = path;
    }
    if (eeh_params_set(&r->pb->params, key, value, r->err) != EEH_OK) {
        r->failed = 1;
        eeh_error_prefix(r->err, "%s:%d: ", r->source, r->line);
        return 0;
    }
    return 1;
}

/* Prefix a cross-key check message "key 'K' ..." with the line that set K. */
static void locate_check_error(const reader *r, eeh_error *err)
{
    if (strncmp(err->msg, "key '", 5) == 0) eeh_locate_error(r->source, r->key_line, &r->pb->params, err);
    else eeh_error_prefix(err, "%s: ", r->source);
}

static int is_key_char(char c) { return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' || c == '.'; }

/* Registry index of the key named at msg ("NAME..." up to a non-key
 * character), or -1. */
static long key_at(const char *msg, size_t len)
{
    char key[128];
    if (len == 0 || len >= sizeof key) return -1;
    memcpy(key, msg, len);
    key[len] = '\0';
    size_t n;
    const eeh_param_info *t = eeh_param_table(&n);
    const eeh_param_info *info = eeh_param_find(key);
    return info ? (long)(info - t) : -1;
}

void eeh_locate_error(const char *source, const int *key_line, const eeh_params *p, eeh_error *err)
{
    if (!err || err->status == EEH_OK || strncmp(err->msg, "key '", 5) != 0) return;
    size_t n;
    const eeh_param_info *t = eeh_param_table(&n);
    const char *k = err->msg + 5, *q = strchr(k, '\'');
    long idx = q ? key_at(k, (size_t)(q - k)) : -1;
    if (idx < 0 || !key_line[idx]) {
        /* the key itself is a default: the first other key named that is not */
        idx = -1;
        for (const char *c = err->msg + 5; *c && idx < 0; c++) {
            if (!is_key_char(*c) || is_key_char(c[-1])) continue;
            size_t w = 0;
            while (is_key_char(c[w])) w++;
            while (w > 0 && c[w - 1] == '.') w--; /* a full stop after the key */
            long j = key_at(c, w);
            if (j >= 0 && key_line[j]) idx = j;
        }
    }
    if (idx >= 0 && key_line[idx] > 0 && source && source[0]) {
        eeh_error_prefix(err, "%s:%d: ", source, key_line[idx]);
    } else if (idx >= 0 && key_line[idx] == EEH_KEY_FROM_SET) {
        char v[EEH_PATH_LEN + 8] = "";
        eeh_params_format(p, &t[idx], v, sizeof v);
        eeh_error_prefix(err, "--set %s=%s: ", t[idx].key, v);
    } else if (source && source[0]) {
        eeh_error_prefix(err, "%s: ", source);
    }
}

void eeh_problem_locate(const eeh_problem *pb, eeh_error *err)
{
    eeh_locate_error(pb->path, pb->key_line, &pb->params, err);
}

eeh_status eeh_problem_parse(eeh_problem *pb, const char *source, const char *text, size_t len, eeh_error *err)
{
    size_t n;
    eeh_param_table(&n);
    eeh_error local = {0};
    if (!err) err = &local;
    err->status = EEH_OK;
    err->msg[0] = '\0';

    eeh_problem work = *pb; /* params copied; extra shared, new entries appended */
    reader r = {0};
    r.source = source;
    r.text = text;
    r.len = len;
    r.pb = &work;
    r.extra_start = pb->n_extra;
    r.err = err;
    const char *slash = strrchr(source, '/');
    r.dir = source;
    r.dir_len = slash ? (size_t)(slash - source) + (slash == source) : 0;
    r.key_line = calloc(n, sizeof *r.key_line);
    if (!r.key_line) return eeh_fail(err, EEH_E_NOMEM, "%s: out of memory", source);

    int ret = ini_parse_stream(read_line, &r, handler, &r);
    eeh_status st = EEH_OK;
    if (n > EEH_PROBLEM_MAX_KEYS) {
        free(r.key_line);
        return eeh_fail(err, EEH_E_INPUT, "internal: %zu registry keys, more than EEH_PROBLEM_MAX_KEYS", n);
    }
    if (ret > 0 && (!r.failed || ret < r.line)) {
        /* libinih found a line that is neither [section] nor key = value
         * (and it came before any error of ours). */
        st = eeh_fail(err, EEH_E_INPUT, "%s:%d: expected '[section]' or 'key = value'", source, ret);
    } else if (r.failed) {
        st = err->status ? err->status : EEH_E_INPUT;
    } else if (ret == -2) {
        st = eeh_fail(err, EEH_E_NOMEM, "%s: out of memory", source);
    } else if (ret != 0) {
        st = eeh_fail(err, EEH_E_IO, "%s: cannot be parsed", source);
    } else if ((st = eeh_params_check(&work.params, err)) != EEH_OK) {
        locate_check_error(&r, err);
    }
    /* The entry array may have moved; commit it either way, but drop the
     * entries of a failed read. */
    pb->extra = work.extra;
    pb->cap_extra = work.cap_extra;
    if (st == EEH_OK) {
        pb->params = work.params;
        pb->n_extra = work.n_extra;
        memcpy(pb->parameter_set, work.parameter_set, sizeof pb->parameter_set);
        /* lines refer to this source only: keys of an earlier read lose theirs */
        for (size_t i = 0; i < n; i++)
            if (r.key_line[i] || pb->key_line[i] > 0) pb->key_line[i] = r.key_line[i];
    }
    free(r.key_line);
    return st;
}

eeh_status eeh_problem_read(eeh_problem *pb, const char *name, eeh_error *err)
{
    if (strlen(name) >= sizeof pb->path) return eeh_fail(err, EEH_E_INPUT, "%.60s...: path too long", name);
    char found[EEH_PATH_LEN];
    int known = eeh_problem_find(name, found, sizeof found); /* a name: problems/NAME.ini, the installed ones */
    const char *path = found;
    FILE *fp = fopen(path, "rb");
    if (!fp && !known && errno == ENOENT && eeh_problem_is_name(name))
        return eeh_fail(err, EEH_E_IO, "%s: no such problem file, nor a problem of that name in ./problems or the "
                                       "installed problems (`eeh problems` lists them)", name);
    if (!fp) return eeh_fail(err, EEH_E_IO, "%s: cannot open problem file: %s", path, strerror(errno));
    char *buf = malloc(MAX_FILE_BYTES + 1);
    if (!buf) {
        fclose(fp);
        return eeh_fail(err, EEH_E_NOMEM, "%s: out of memory", path);
    }
    errno = 0;
    size_t len = fread(buf, 1, MAX_FILE_BYTES + 1, fp);
    int bad = ferror(fp), e = errno;
    fclose(fp);
    eeh_status st;
    if (bad) st = eeh_fail(err, EEH_E_IO, "%s: cannot read problem file: %s", path, strerror(e ? e : EIO));
    else if (len > MAX_FILE_BYTES) st = eeh_fail(err, EEH_E_INPUT, "%s: larger than %u bytes; not a problem file", path, MAX_FILE_BYTES);
    else st = eeh_problem_parse(pb, path, buf, len, err);
    free(buf);
    if (st) return st;

    snprintf(pb->path, sizeof pb->path, "%s", path);
    const char *base = strrchr(path, '/');
    base = base ? base + 1 : path;
    const char *dot = strrchr(base, '.');
    size_t w = dot && dot != base ? (size_t)(dot - base) : strlen(base);
    if (w >= sizeof pb->name) w = sizeof pb->name - 1;
    memcpy(pb->name, base, w);
    pb->name[w] = '\0';
    return EEH_OK;
}

const char *eeh_problem_estimate_note(const eeh_problem *pb)
{
    if (pb->params.coupling != EEH_COUPLING_ONE_WAY) return NULL;
    for (size_t i = 0; i < pb->n_extra; i++)
        if (!strcmp(pb->extra[i].section, "study") && !strcmp(pb->extra[i].key, "confirm") &&
            !strcmp(pb->extra[i].value, "two_way"))
            return "one-way estimate: this problem's study answers in two-way coupling ([study] confirm = two_way), "
                   "so its optimum differs; set eeh.coupling = two_way to simulate the model of that answer";
    return NULL;
}

void eeh_problem_create(eeh_problem *pb)
{
    memset(pb, 0, sizeof *pb);
    snprintf(pb->name, sizeof pb->name, "default");
    eeh_params_default(&pb->params);
}

eeh_status eeh_problem_set(eeh_problem *pb, const char *assignment, eeh_error *err)
{
    const char *eq = strchr(assignment, '=');
    const char *k = assignment;
    while (is_blank(*k)) k++;
    size_t kl = eq ? (size_t)(eq - k) : 0;
    while (kl > 0 && is_blank(k[kl - 1])) kl--;
    if (!eq || kl == 0)
        return eeh_fail(err, EEH_E_INPUT, "--set %s: expected key=value, e.g. --set vehicle.speed=80", assignment);
    char key[128];
    if (kl >= sizeof key) return eeh_fail(err, EEH_E_INPUT, "--set %.60s...: key too long", assignment);
    memcpy(key, k, kl);
    key[kl] = '\0';
    const char *v = eq + 1;
    char value[EEH_PATH_LEN + 8];
    while (is_blank(*v)) v++;
    size_t vl = strlen(v);
    while (vl > 0 && is_blank(v[vl - 1])) vl--;
    if (vl >= sizeof value) return eeh_fail(err, EEH_E_INPUT, "--set %s=...: value too long", key);
    memcpy(value, v, vl);
    value[vl] = '\0';
    char section[64];
    snprintf(section, sizeof section, "%.*s", (int)strcspn(key, "."), key);
    if (is_study_section(section))
        return eeh_fail(err, EEH_E_INPUT,
                        "--set %s=%s: study settings ([%s]) are not model keys; edit them in the problem file", key,
                        value, section);
    eeh_params work = pb->params;
    eeh_status st = eeh_params_set(&work, key, value, err);
    if (st) {
        eeh_error_prefix(err, "--set %s=%s: ", key, value);
        return st;
    }
    pb->params = work;
    size_t n;
    const eeh_param_info *t = eeh_param_table(&n);
    const eeh_param_info *info = eeh_param_find(key);
    if (info && (size_t)(info - t) < EEH_PROBLEM_MAX_KEYS) pb->key_line[info - t] = EEH_KEY_FROM_SET;
    return EEH_OK;
}

void eeh_problem_destroy(eeh_problem *pb)
{
    free(pb->extra);
    pb->extra = NULL;
    pb->n_extra = pb->cap_extra = 0;
}
