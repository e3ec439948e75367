/* test_docgen.c: the man page (build/eeh.1) and the bash completion
 * (build/eeh.bash-completion) that the build generates with
 * `eeh help --man` / `eeh help --bash-completion`: both list every command
 * of `eeh --help`, every option its `eeh help CMD` names and every
 * registry key; they are what the binary prints now (not stale); the man
 * page formats without groff warnings; the completion completes commands,
 * options, --set keys and enum values when bash runs it. */
#include <check.h>
#include <ctype.h>
#include <string.h>

#include "cli/cli_testutil.h"
#include "eeh/params.h"
#include "eeh/sim.h"
#include "testutil.h"

/* build dir = the directory of EEH_BIN */
static const char *built(const char *name)
{
    static char buf[4200];
    snprintf(buf, sizeof buf, "%s", EEH_BIN);
    char *slash = strrchr(buf, '/');
    snprintf(slash + 1, sizeof buf - (size_t)(slash + 1 - buf), "%s", name);
    return buf;
}

/* The command names of `eeh --help` ("commands:" then "  NAME  summary"). */
static size_t help_commands(char names[][32], size_t max)
{
    run_result r = run_eeh(tmp_path("docgen_help"), NULL, "--help", NULL);
    ck_assert_int_eq(r.code, 0);
    const char *p = strstr(r.out, "\ncommands:\n");
    ck_assert_ptr_nonnull(p);
    p += strlen("\ncommands:\n");
    size_t n = 0;
    while (strncmp(p, "  ", 2) == 0 && n < max) {
        p += 2;
        size_t l = strcspn(p, " ");
        snprintf(names[n++], 32, "%.*s", (int)l, p);
        p = strchr(p, '\n');
        if (!p) break;
        p++;
    }
    run_free(&r);
    ck_assert_uint_ge(n, 8);
    return n;
}

/* The long options "--name" a command's help text mentions. */
static size_t help_options(const char *cmd, char opts[][40], size_t max)
{
    run_result r = run_eeh(tmp_path("docgen_help"), NULL, "help", cmd, NULL);
    ck_assert_int_eq(r.code, 0);
    size_t n = 0;
    for (const char *p = r.out; (p = strstr(p, "--")) != NULL; p += 2) {
        if (p > r.out && !strchr(" [|(\n", p[-1])) continue;
        if (!isalpha((unsigned char)p[2])) continue;
        size_t l = 2;
        while (isalnum((unsigned char)p[l]) || p[l] == '-') l++;
        char o[40];
        snprintf(o, sizeof o, "%.*s", (int)l, p);
        size_t k = 0;
        while (k < n && strcmp(opts[k], o)) k++;
        if (k == n && n < max) snprintf(opts[n++], 40, "%s", o);
    }
    run_free(&r);
    return n;
}

/* "s" with every '-' as roff's "\-". */
static const char *roff_minus(const char *s)
{
    static char buf[128];
    size_t j = 0;
    for (size_t i = 0; s[i] && j + 3 < sizeof buf; i++) {
        if (s[i] == '-') buf[j++] = '\\';
        buf[j++] = s[i];
    }
    buf[j] = '\0';
    return buf;
}

/* The value of a shell assignment NAME='...' in text (static buffer). */
static const char *shell_var(const char *text, const char *name)
{
    static char buf[16384];
    char pat[64];
    snprintf(pat, sizeof pat, "\n%s='", name);
    const char *p = strstr(text, pat);
    ck_assert_msg(p, "%s not in the completion", name);
    p += strlen(pat);
    size_t l = strcspn(p, "'");
    snprintf(buf, sizeof buf, " %.*s ", (int)l, p);
    return buf;
}

static int has_word(const char *list, const char *w)
{
    char pat[200];
    snprintf(pat, sizeof pat, " %.160s ", w);
    return strstr(list, pat) != NULL;
}

START_TEST(man_page_lists_every_command_option_and_key)
{
    char *man = read_text(built("eeh.1"));
    ck_assert_msg(man, "no %s", built("eeh.1"));
    ck_assert(strncmp(man, ".\\\"", 3) == 0 && strstr(man, "\n.TH EEH 1 "));
    char cmds[32][32], opts[48][40], pat[200];
    size_t nc = help_commands(cmds, 32);
    for (size_t c = 0; c < nc; c++) {
        snprintf(pat, sizeof pat, "\n.SS %s\n", cmds[c]);
        ck_assert_msg(strstr(man, pat), "man page: no section for command %s", cmds[c]);
        size_t no = help_options(cmds[c], opts, 48);
        for (size_t k = 0; k < no; k++)
            ck_assert_msg(strstr(man, roff_minus(opts[k])), "man page: %s %s missing", cmds[c], opts[k]);
    }
    size_t n;
    const eeh_param_info *t = eeh_param_table(&n);
    for (size_t i = 0; i < n; i++) {
        snprintf(pat, sizeof pat, "\n.B %s\n", t[i].key);
        ck_assert_msg(strstr(man, pat), "man page: key %s missing", t[i].key);
    }
    const eeh_summary_info *f = eeh_summary_table(&n);
    for (size_t i = 0; i < n; i++) {
        snprintf(pat, sizeof pat, "\n.B %s\n", f[i].name);
        ck_assert_msg(strstr(man, pat), "man page: summary figure %s missing", f[i].name);
    }
    free(man);
}
END_TEST

START_TEST(completion_lists_every_command_option_and_key)
{
    char *sh = read_text(built("eeh.bash-completion"));
    ck_assert_msg(sh, "no %s", built("eeh.bash-completion"));
    ck_assert(strstr(sh, "\ncomplete -F _eeh eeh\n"));
    char cmds[32][32], opts[48][40], pat[200];
    size_t nc = help_commands(cmds, 32);
    char commands[4096];
    snprintf(commands, sizeof commands, "%s", shell_var(sh, "_eeh_commands"));
    for (size_t c = 0; c < nc; c++) {
        ck_assert_msg(has_word(commands, cmds[c]), "completion: command %s missing", cmds[c]);
        /* the command's line of _eeh_options: "    CMD) echo '...' ;;" */
        snprintf(pat, sizeof pat, "\n    %s) echo '", cmds[c]);
        const char *line = strstr(sh, pat);
        ck_assert_msg(line, "completion: no options for %s", cmds[c]);
        line += strlen(pat);
        char list[1024];
        snprintf(list, sizeof list, " %.*s ", (int)strcspn(line, "'"), line);
        size_t no = help_options(cmds[c], opts, 48);
        for (size_t k = 0; k < no; k++)
            ck_assert_msg(has_word(list, opts[k]), "completion: %s %s missing", cmds[c], opts[k]);
    }
    const char *keys = shell_var(sh, "_eeh_keys");
    size_t n;
    const eeh_param_info *t = eeh_param_table(&n);
    for (size_t i = 0; i < n; i++) ck_assert_msg(has_word(keys, t[i].key), "completion: key %s missing", t[i].key);
    free(sh);
}
END_TEST

START_TEST(generated_files_are_current)
{
    const char *what[2][2] = {{"--man", "eeh.1"}, {"--bash-completion", "eeh.bash-completion"}};
    for (int k = 0; k < 2; k++) {
        run_result r = run_eeh(tmp_path("docgen_now"), NULL, "help", what[k][0], NULL);
        ck_assert_int_eq(r.code, 0);
        char *file = read_text(built(what[k][1]));
        ck_assert_ptr_nonnull(file);
        ck_assert_msg(strcmp(r.out, file) == 0, "%s differs from `eeh help %s`", what[k][1], what[k][0]);
        free(file);
        run_free(&r);
    }
}
END_TEST

/* Output of a shell command line (static buffer; "" if it cannot run). */
static const char *shell(const char *cmd, int *status)
{
    static char buf[16384];
    buf[0] = '\0';
    FILE *p = popen(cmd, "r");
    if (!p) return buf;
    size_t n = fread(buf, 1, sizeof buf - 1, p);
    buf[n] = '\0';
    *status = pclose(p);
    return buf;
}

START_TEST(man_page_formats_without_warnings)
{
    if (system("command -v groff >/dev/null 2>&1") != 0) {
        fprintf(stderr, "test_docgen: groff not installed, formatting not checked\n");
        return;
    }
    char cmd[4400];
    snprintf(cmd, sizeof cmd, "groff -man -ww -z '%s' 2>&1", built("eeh.1"));
    int st = -1;
    const char *out = shell(cmd, &st);
    ck_assert_msg(st == 0 && out[0] == '\0', "groff: %s", out);
}
END_TEST

/* What the completion offers for a command line typed up to its end. */
static const char *complete(const char *line)
{
    char cmd[8800];
    snprintf(cmd, sizeof cmd,
             "bash -c 'source \"$0\"; COMP_LINE=$1; COMP_POINT=${#COMP_LINE}; _eeh; printf \"%%s\\n\" "
             "\"${COMPREPLY[@]}\"' '%s' '%s'",
             built("eeh.bash-completion"), line);
    int st = -1;
    const char *out = shell(cmd, &st);
    ck_assert_msg(st == 0, "bash failed for '%s'", line);
    return out;
}

START_TEST(completion_completes)
{
    if (system("command -v bash >/dev/null 2>&1") != 0) return;
    ck_assert_str_eq(complete("eeh sim"), "simulate\n");
    ck_assert_str_eq(complete("eeh help opt"), "optimize\n");
    ck_assert_str_eq(complete("eeh simulate --pl"), "--plot\n");
    /* the aliases too (issue 22): vehicle.speed_kmh is a --set key */
    ck_assert_str_eq(complete("eeh simulate --set vehicle.spe"), "vehicle.speed=\nvehicle.speed_kmh=\n");
    ck_assert_str_eq(complete("eeh simulate --set vehicle.speed_"), "vehicle.speed_kmh=\n");
    /* bash splits words at '=': only the part after it is replaced */
    ck_assert_str_eq(complete("eeh simulate --set=vehicle.speed_k"), "vehicle.speed_kmh=\n");
    /* --format and --style values, for every command that has them (a
     * study's synopsis says "--format F", its option list the values) */
    ck_assert_str_eq(complete("eeh optimize --format "), "png\nsvg\npdf\n");
    ck_assert_str_eq(complete("eeh calibrate --style p"), "paper\n");
    ck_assert_str_eq(complete("eeh simulate --format s"), "svg\n");
    ck_assert_str_eq(complete("eeh modes --set solver.integrator=cv"), "cvode\n");
    ck_assert_str_eq(complete("eeh simulate --set eeh.coupling="), "two_way\none_way\n");
    /* every registry key is offered after --set */
    const char *all = complete("eeh simulate --set ");
    size_t n;
    const eeh_param_info *t = eeh_param_table(&n);
    for (size_t i = 0; i < n; i++) {
        char pat[128];
        snprintf(pat, sizeof pat, "%s=\n", t[i].key);
        ck_assert_msg(strstr(all, pat), "--set does not offer %s", t[i].key);
    }
}
END_TEST

static Suite *suite(void)
{
    Suite *s = suite_create("docgen");
    TCase *tc = tcase_create("docgen");
    tcase_add_test(tc, man_page_lists_every_command_option_and_key);
    tcase_add_test(tc, completion_lists_every_command_option_and_key);
    tcase_add_test(tc, generated_files_are_current);
    tcase_add_test(tc, man_page_formats_without_warnings);
    tcase_add_test(tc, completion_completes);
    suite_add_tcase(s, tc);
    return s;
}

int main(void) { return eeht_run_suite(suite()); }
