/* test_search.c: the optimisers of the studies (src/study/core/search.c) on
 * problems whose answers are known in closed form: the algorithm table
 * (names, kinds, the lists the messages give), the result codes' names,
 * one phase (an unconstrained and a constrained quadratic, a stop from the
 * objective), a start (global phase then polish), start points, and the
 * 1-D Brent search of the calibration's argmax / max targets. */
#include "study_test.h"
#include "study/core/internal.h"
#include "study/core/search.h"

/* A study of n linear variables on [0, 1] (u = x), the defaults of
 * docs/study-format.md ([study] section): xtol_rel 1e-6, ftol_rel 1e-10,
 * local_step 0.01, seed 1. */
static eeh_study *unit_study(size_t n, double xtol_rel)
{
    eeh_study *st = calloc(1, sizeof *st);
    ck_assert_ptr_nonnull(st);
    st->n_var = n;
    for (size_t i = 0; i < n; i++) {
        snprintf(st->var[i].key, sizeof st->var[i].key, "x%zu", i);
        st->var[i].lower = 0, st->var[i].upper = 1, st->var[i].initial = 0.5;
    }
    st->xtol_rel = xtol_rel, st->ftol_rel = 1e-10, st->local_step = 0.01, st->seed = 1;
    st->maxeval = 200, st->local_maxeval = 200, st->starts = 1;
    st->algorithm = study_alg_default(0), st->local = study_alg_default(1);
    return st;
}

static int alg(const char *name, int local)
{
    int id = -2;
    char why[512];
    ck_assert_msg(study_alg_parse(name, local, &id, why, sizeof why) == 0, "%s: %s", name, why);
    return id;
}

START_TEST(table)
{
    /* the defaults of docs/study-format.md */
    ck_assert_str_eq(study_alg_name(study_alg_default(0)), "GN_DIRECT_L");
    ck_assert_str_eq(study_alg_name(study_alg_default(1)), "LN_BOBYQA");
    ck_assert_str_eq(study_alg_name(-1), "none");
    ck_assert_str_eq(study_alg_name(9999), "?");
    /* the lists the messages give: the text spec.c held before the table
     * (and docs/study-format.md's [study] algorithm / local rows) */
    char buf[512];
    study_alg_list(buf, sizeof buf, 0, 0, 1, ", ", " or ");
    ck_assert_str_eq(buf, "GN_DIRECT_L, GN_DIRECT, GN_DIRECT_L_RAND, GN_ORIG_DIRECT, GN_ORIG_DIRECT_L, GN_CRS2_LM, "
                          "GN_MLSL_LDS, GN_MLSL, GN_ISRES, GN_ESCH or none");
    study_alg_list(buf, sizeof buf, 1, 0, 1, ", ", " or ");
    ck_assert_str_eq(buf, "LN_BOBYQA, LN_COBYLA, LN_SBPLX, LN_NELDERMEAD, LN_PRAXIS, LN_NEWUOA_BOUND or none");
    /* NLopt's algorithms with inequality constraints among them (NLopt
     * manual, "Nonlinear constraints"): COBYLA, ISRES, ORIG_DIRECT(_L) */
    study_alg_list(buf, sizeof buf, 0, 1, 1, " | ", " | ");
    ck_assert_str_eq(buf, "GN_ORIG_DIRECT | GN_ORIG_DIRECT_L | GN_ISRES | none");
    study_alg_list(buf, sizeof buf, 1, 1, 1, " | ", " | ");
    ck_assert_str_eq(buf, "LN_COBYLA | none");
    /* a short buffer is cut, never overrun */
    char small[8];
    study_alg_list(small, sizeof small, 0, 0, 1, ", ", " or ");
    ck_assert_str_eq(small, "GN_DIRE");
    /* every listed name comes back as itself, only in its own kind */
    const char *g[] = {"GN_DIRECT_L", "GN_DIRECT", "GN_DIRECT_L_RAND", "GN_ORIG_DIRECT", "GN_ORIG_DIRECT_L",
                       "GN_CRS2_LM", "GN_MLSL_LDS", "GN_MLSL", "GN_ISRES", "GN_ESCH", "GN_DIRECT_NOSCAL"};
    const char *l[] = {"LN_BOBYQA", "LN_COBYLA", "LN_SBPLX", "LN_NELDERMEAD", "LN_PRAXIS", "LN_NEWUOA_BOUND",
                       "LN_NEWUOA"};
    char why[512];
    int id;
    for (size_t i = 0; i < sizeof g / sizeof *g; i++) {
        ck_assert_str_eq(study_alg_name(alg(g[i], 0)), g[i]);
        ck_assert_int_ne(study_alg_parse(g[i], 1, &id, why, sizeof why), 0);
        ck_assert_msg(strstr(why, "not a local derivative-free algorithm; allowed LN_BOBYQA"), "%s", why);
    }
    for (size_t i = 0; i < sizeof l / sizeof *l; i++) {
        ck_assert_str_eq(study_alg_name(alg(l[i], 1)), l[i]);
        ck_assert_int_ne(study_alg_parse(l[i], 0, &id, why, sizeof why), 0);
        ck_assert_msg(strstr(why, "not a global derivative-free algorithm; allowed GN_DIRECT_L"), "%s", why);
    }
    ck_assert_int_eq(alg("none", 0), -1);
    ck_assert_int_ne(study_alg_parse("GN_FOO", 0, &id, why, sizeof why), 0);
    ck_assert_msg(!strncmp(why, "unknown algorithm; allowed GN_DIRECT_L", 38), "%s", why);
    ck_assert_int_ne(study_alg_parse("LD_MMA", 1, &id, why, sizeof why), 0); /* gradient-based: NLopt's, not ours */
    ck_assert_msg(!strncmp(why, "not a local derivative-free", 27), "%s", why);
    ck_assert_int_ne(study_alg_parse("GD_STOGO", 0, &id, why, sizeof why), 0); /* Debian's NLopt has no C++ parts */
    ck_assert_msg(!strncmp(why, "not compiled into this NLopt build", 34), "%s", why);
    /* the properties the drivers ask */
    ck_assert(study_alg_constrained(alg("LN_COBYLA", 1)) && study_alg_constrained(alg("GN_ISRES", 0)));
    ck_assert(!study_alg_constrained(alg("LN_BOBYQA", 1)) && !study_alg_constrained(alg("GN_DIRECT_L", 0)));
    ck_assert(study_alg_needs_local(alg("GN_MLSL", 0)) && study_alg_needs_local(alg("GN_MLSL_LDS", 0)));
    ck_assert(!study_alg_needs_local(alg("GN_CRS2_LM", 0)) && !study_alg_needs_local(-1));
    ck_assert(study_alg_tolerant(alg("GN_DIRECT_L", 0)) && study_alg_tolerant(alg("LN_SBPLX", 1)));
    ck_assert(!study_alg_tolerant(alg("LN_BOBYQA", 1)) && !study_alg_tolerant(alg("LN_COBYLA", 1)));
}
END_TEST

START_TEST(codes)
{
    /* NLopt's numbers and names (nlopt.h), which report.json has carried */
    ck_assert_str_eq(search_code_name(SEARCH_SUCCESS), "SUCCESS");
    ck_assert_int_eq(SEARCH_SUCCESS, 1);
    ck_assert_str_eq(search_code_name(4), "XTOL_REACHED");
    ck_assert_str_eq(search_code_name(SEARCH_MAXEVAL_REACHED), "MAXEVAL_REACHED");
    ck_assert_str_eq(search_code_name(-5), "FORCED_STOP");
    ck_assert_int_eq(SEARCH_FORCED_STOP, -5);
    ck_assert_str_eq(search_code_name(SEARCH_NONE), "NONE");
    ck_assert_ptr_null(search_code_name(99));
    ck_assert_str_eq(eeh_study_status_name(99), "UNKNOWN");
    ck_assert_str_eq(eeh_study_status_name(SEARCH_MAXTIME_REACHED), "MAXTIME_REACHED");
}
END_TEST

/* f(u) = sum (u_i - c_i)^2 (minimum 0 at c), counting its evaluations;
 * stop_at > 0: search_ctl_stop at that evaluation. g: u_0 - 0.5 <= 0. */
typedef struct quad {
    const double *c;
    unsigned n;
    int evals, stop_at;
    int begins[2], betweens;
    int skip_polish;
} quad;

static double quad_f(search_ctl *ctl, const double *u, void *user)
{
    quad *q = user;
    if (++q->evals == q->stop_at) search_ctl_stop(ctl);
    double f = 0;
    for (unsigned i = 0; i < q->n; i++) f += (u[i] - q->c[i]) * (u[i] - q->c[i]);
    return f;
}

static void quad_g(search_ctl *ctl, double *res, const double *u, void *user)
{
    (void)ctl, (void)user;
    res[0] = u[0] - 0.5;
}

START_TEST(phase_quadratic)
{
    eeh_study *st = unit_study(2, 1e-8);
    const double c[2] = {0.3, 0.7};
    quad q = {c, 2, 0, 0, {0, 0}, 0, 0};
    search_fn fn = {2, quad_f, 0, NULL, &q};
    double u[2] = {0.5, 0.5}, step[2] = {0.1, 0.1};
    search_phase ph = {alg("LN_BOBYQA", 1), -1, 200, 0, 0.0, 0.0, step};
    int code = search_phase_run(st, 0, &ph, &fn, u);
    /* BOBYQA is exact on a quadratic up to its xtol (1e-8 here): 1e-6 */
    ck_assert_msg(code > 0, "code %d", code);
    ck_assert_msg(fabs(u[0] - 0.3) < 1e-6 && fabs(u[1] - 0.7) < 1e-6, "u = %.9g %.9g", u[0], u[1]);
    ck_assert_int_le(q.evals, 200);
    /* the budget ends it: MAXEVAL_REACHED after exactly maxeval evaluations */
    q.evals = 0;
    u[0] = u[1] = 0.5;
    ph.maxeval = 4;
    ck_assert_int_eq(search_phase_run(st, 0, &ph, &fn, u), SEARCH_MAXEVAL_REACHED);
    ck_assert_int_eq(q.evals, 4);
    free(st);
}
END_TEST

START_TEST(phase_stop)
{
    /* a stop from the objective ends the phase at that evaluation */
    eeh_study *st = unit_study(2, 1e-8);
    const double c[2] = {0.3, 0.7};
    quad q = {c, 2, 0, 5, {0, 0}, 0, 0};
    search_fn fn = {2, quad_f, 0, NULL, &q};
    double u[2] = {0.5, 0.5};
    search_phase ph = {alg("LN_SBPLX", 1), -1, 200, 0, 0.0, 0.0, NULL};
    ck_assert_int_eq(search_phase_run(st, 0, &ph, &fn, u), SEARCH_FORCED_STOP);
    ck_assert_int_eq(q.evals, 5);
    free(st);
}
END_TEST

START_TEST(phase_constrained)
{
    /* min (u - 0.8)^2 subject to u <= 0.5: the optimum is on the
     * constraint, u = 0.5 (KKT: multiplier 0.6 > 0). COBYLA takes the
     * constraint itself; to 1e-5 (its constraint tolerance is 1e-9, its
     * xtol 1e-8). */
    eeh_study *st = unit_study(1, 1e-8);
    const double c[1] = {0.8};
    quad q = {c, 1, 0, 0, {0, 0}, 0, 0};
    search_fn fn = {1, quad_f, 1, quad_g, &q};
    double u[1] = {0.2}, step[1] = {0.1};
    search_phase ph = {alg("LN_COBYLA", 1), -1, 500, 0, 0.0, 0.0, step};
    int code = search_phase_run(st, 0, &ph, &fn, u);
    ck_assert_msg(code > 0, "code %d", code);
    ck_assert_msg(fabs(u[0] - 0.5) < 1e-5, "u = %.9g", u[0]);
    /* BOBYQA does not take constraints: they are the caller's to fold in,
     * so alone it finds the unconstrained minimum 0.8 */
    u[0] = 0.2;
    ph.alg = alg("LN_BOBYQA", 1);
    search_phase_run(st, 0, &ph, &fn, u);
    ck_assert_msg(fabs(u[0] - 0.8) < 1e-5, "u = %.9g", u[0]);
    free(st);
}
END_TEST

static double quad_elapsed(void *user)
{
    (void)user;
    return 0;
}

static int quad_begin(void *user, const search_phase *ph, int polish)
{
    quad *q = user;
    q->begins[polish]++;
    (void)ph;
    return polish && q->skip_polish;
}

static void quad_between(void *user, double *u)
{
    quad *q = user;
    q->betweens++;
    (void)u;
}

START_TEST(start_two_phases)
{
    eeh_study *st = unit_study(2, 1e-8);
    const double c[2] = {0.3, 0.7};
    quad q = {c, 2, 0, 0, {0, 0}, 0, 0};
    st->maxeval = 60, st->local_maxeval = 100;
    search_start s = {st, st->algorithm, st->local, {2, quad_f, 0, NULL, &q}, quad_elapsed, quad_begin, quad_between};
    double u[2];
    search_start_point(st, 2, 0, u);
    ck_assert(u[0] == 0.5 && u[1] == 0.5); /* start 0: the initial values */
    search_outcome out;
    search_start_run(&s, u, &out);
    /* DIRECT_L spends its whole budget (ftol 0), then the polish converges */
    ck_assert_int_eq(out.code[0], SEARCH_MAXEVAL_REACHED);
    ck_assert_msg(out.code[1] > 0, "polish %d", out.code[1]);
    ck_assert_int_eq(q.begins[0], 1);
    ck_assert_int_eq(q.begins[1], 1);
    ck_assert_int_eq(q.betweens, 1);
    ck_assert_int_le(q.evals, 60 + 100);
    ck_assert_msg(fabs(u[0] - 0.3) < 1e-6 && fabs(u[1] - 0.7) < 1e-6, "u = %.9g %.9g", u[0], u[1]);
    /* a polish the caller skips does not run */
    memset(&q.begins, 0, sizeof q.begins);
    q.betweens = 0, q.skip_polish = 1;
    search_start_run(&s, u, &out);
    ck_assert_int_eq(out.code[1], SEARCH_NONE);
    ck_assert_int_eq(q.begins[1], 1);
    /* no global phase: no between, the polish's first step at least 0.1 */
    s.global = -1, q.skip_polish = 0, q.betweens = 0;
    search_start_run(&s, u, &out);
    ck_assert_int_eq(out.code[0], SEARCH_NONE);
    ck_assert_int_eq(q.betweens, 0);
    ck_assert_double_eq(search_polish_step(st, 0), 0.1);
    ck_assert_double_eq(search_polish_step(st, 1), 0.01);
    st->local_step = 0.9;
    ck_assert_double_eq(search_polish_step(st, 1), 0.5);
    free(st);
}
END_TEST

START_TEST(start_points)
{
    eeh_study *st = unit_study(3, 1e-6);
    st->var[1].initial = 0.25;
    double a[3], b[3], d[3];
    search_start_point(st, 3, 0, a);
    ck_assert(a[0] == 0.5 && a[1] == 0.25 && a[2] == 0.5);
    search_start_point(st, 3, 1, a);
    search_start_point(st, 3, 1, b);
    search_start_point(st, 3, 2, d);
    for (int i = 0; i < 3; i++) {
        ck_assert(a[i] == b[i]); /* deterministic */
        ck_assert(a[i] >= 0 && a[i] <= 1);
    }
    ck_assert(memcmp(a, d, sizeof a) != 0); /* another start, another point */
    free(st);
}
END_TEST

/* g(x) = 2 - (x - 0.3)^2: the maximum 2 at 0.3 */
typedef struct f1 {
    int calls, fail_at;
    int kind; /* 0 the parabola, 1 sin(pi x) */
} f1;

static eeh_status f1_eval(void *user, double x, double *g)
{
    f1 *c = user;
    if (++c->calls == c->fail_at) return EEH_E_SOLVER;
    *g = c->kind ? sin(M_PI * x) : 2 - (x - 0.3) * (x - 0.3);
    return EEH_OK;
}

START_TEST(brent)
{
    /* Brent's localmin: the result is within 2 tol1 = 2 (1e-10 |x| + tol / 3)
     * of the extremum (Brent 1973, ch. 5); tol = 1e-6 gives < 1e-6 */
    f1 c = {0, 0, 0};
    double xb, gb;
    ck_assert_int_eq(search_brent_max(f1_eval, &c, 0, 1, 0.5, 2 - 0.04, 1e-6, &xb, &gb), EEH_OK);
    ck_assert_msg(fabs(xb - 0.3) < 1e-6, "x %.12g", xb);
    ck_assert_msg(fabs(gb - 2) < 1e-12, "g %.15g", gb);
    /* a parabola is found by parabolic steps: a handful of calls */
    ck_assert_int_le(c.calls, 12);
    /* sin(pi x) on a bracket [0.2, 0.9] from 0.3: the maximum 1 at 0.5 */
    f1 s = {0, 0, 1};
    ck_assert_int_eq(search_brent_max(f1_eval, &s, 0.2, 0.9, 0.3, sin(M_PI * 0.3), 1e-6, &xb, &gb), EEH_OK);
    ck_assert_msg(fabs(xb - 0.5) < 1e-6, "x %.12g", xb);
    ck_assert_msg(fabs(gb - 1) < 1e-11, "g %.15g", gb);
    /* an error of the function ends the search with it */
    f1 e = {0, 3, 0};
    ck_assert_int_eq(search_brent_max(f1_eval, &e, 0, 1, 0.5, 2 - 0.04, 1e-6, &xb, &gb), EEH_E_SOLVER);
    ck_assert_int_eq(e.calls, 3);
}
END_TEST

int main(void)
{
    Suite *s = suite_create("search");
    TCase *tc = tcase_create("core");
    tcase_add_test(tc, table);
    tcase_add_test(tc, codes);
    tcase_add_test(tc, phase_quadratic);
    tcase_add_test(tc, phase_stop);
    tcase_add_test(tc, phase_constrained);
    tcase_add_test(tc, start_two_phases);
    tcase_add_test(tc, start_points);
    tcase_add_test(tc, brent);
    suite_add_tcase(s, tc);
    SRunner *sr = srunner_create(s);
    srunner_run_all(sr, CK_NORMAL);
    int nf = srunner_ntests_failed(sr);
    srunner_free(sr);
    return nf ? 1 : 0;
}
