/*
 * tmpl_expr.c — the template's expressions, evaluated by recursive descent
 * as they are parsed (ternary > or > and > not > comparison > sum > product >
 * unary > primary), the queries and the sweep aggregates; see
 * tmpl.h.
 */
#include "report/tmpl_impl.h"
#include "core/errors.h"

#include <ctype.h>
#include <float.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* Shown texts and key lists are bounded buffers, cut (never overrun) at
   their size: the truncation gcc warns of is the intended behaviour. */
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wformat-truncation"
#endif

/* ---- expressions -------------------------------------------------------------- */

int tmpl_parse_expr(ev *e, val *out);
int tmpl_parse_or(ev *e, val *out);

int tmpl_expect_op(ev *e, const char *op)
{
    if (!tmpl_is_op(peek(e), op))
        return tmpl_fail(e, RFBI_EFORMAT, peek(e)->off, "expected '%s'", op);
    e->pos++;
    return RFBI_OK;
}

int tmpl_need_num(ev *e, const val *v, size_t off)
{
    if (v->str)
        return tmpl_fail(e, RFBI_EINVAL, off, "a text value where a number is needed");
    return RFBI_OK;
}

/* A query: FUNCTION WORD... KEY=VALUE|@set ... */
void tmpl_pt_drop_keys(rquery_point *pt, const char *keys);

static int parse_call(ev *e, const rquery_function *f, size_t off, val *out)
{
    const size_t first = e->pos;
    char words[2][TMPL_NAME_MAX];
    const char *w[3] = {NULL, NULL, NULL};
    for (unsigned i = 0; i < f->words; i++) {
        const tok *k = peek(e);
        if (k->t != T_ID && k->t != T_NUM)
            return tmpl_fail(e, RFBI_EINVAL, k->off, "'%s' needs %u word%s before its keys", f->name,
                        f->words, f->words == 1 ? "" : "s");
        tmpl_tok_text(k, words[i], sizeof words[i]);
        w[i] = words[i];
        e->pos++;
    }
    char callkeys[TMPL_KEYS_MAX] = "", own[TMPL_KEYS_MAX] = "";
    while (peek(e)->t == T_KV || peek(e)->t == T_SET) {
        if (!f->keys)
            return tmpl_fail(e, RFBI_EINVAL, peek(e)->off, "'%s' takes no keys", f->name);
        int st = tmpl_add_keys(e, peek(e), callkeys, sizeof callkeys);
        if (st == RFBI_OK && peek(e)->t == T_KV)
            st = tmpl_add_keys(e, peek(e), own, sizeof own); /* the query's own, not a set's */
        if (st != RFBI_OK)
            return st;
        e->pos++;
    }
    char keys[2 * TMPL_KEYS_MAX];
    snprintf(keys, sizeof keys, "%s%s%s", e->ctx, e->ctx[0] && callkeys[0] ? " " : "", callkeys);
    rquery_point pt = e->pt; /* the call's own keys win over the context's */
    tmpl_pt_drop_keys(&pt, callkeys);
    char msg[1024];
    /* THE RULE FOR KEYS: the query's own keys once each, and each one it reads */
    int st = rquery_check_keys(f->name, keys, &pt, own, msg, sizeof msg);
    if (st != RFBI_OK) {
    } else if (e->dry) {
        /* tmpl_check: the keys parsed and checked whole, nothing computed */
        if (f->keys)
            st = rquery_check_config(keys, &pt, msg, sizeof msg);
        if (st == RFBI_OK && f->text) {
            out->str = 1;
            out->text[0] = out->shown[0] = '\0';
        } else if (st == RFBI_OK) {
            tmpl_set_num(out, 1.0, NULL);
        }
    } else if (f->text) {
        const char *s = NULL;
        st = rquery_text(e->q, f->name, w, keys, &pt, &s, msg, sizeof msg);
        if (st == RFBI_OK) {
            out->str = 1;
            snprintf(out->text, sizeof out->text, "%s", s);
            snprintf(out->shown, sizeof out->shown, "%s", s);
        }
    } else {
        double x = NAN;
        st = rquery_number(e->q, f->name, w, keys, &pt, &x, msg, sizeof msg);
        if (st == RFBI_OK && !isfinite(x)) {
            snprintf(msg, sizeof msg, "the value is not finite (%g)", x);
            st = RFBI_EINVAL;
        }
        if (st == RFBI_OK)
            tmpl_set_num(out, x, NULL);
    }
    if (st != RFBI_OK) {
        /* a fault of one key points at that key, when the call wrote it */
        const char *kq = strstr(msg, "key '");
        if (kq) {
            const size_t kl = strcspn(kq + 5, "'");
            for (size_t t = first; t < e->pos; t++)
                if (e->toks[t].t == T_KV && e->toks[t].n > kl && e->toks[t].s[kl] == '=' &&
                    !strncmp(e->toks[t].s, kq + 5, kl))
                    off = e->toks[t].off;
        }
        return tmpl_fail(e, st, off, "%s: %s", f->name, msg[0] ? msg : rfbi_strerror(st));
    }
    if (f->keys)
        return tmpl_note_command(e, f->name, callkeys);
    return RFBI_OK;
}

/* pt without the fields that keys ("KEY=VALUE ..." text) set: keys that
   come later win. */
void tmpl_pt_drop_keys(rquery_point *pt, const char *keys)
{
    size_t m = 0;
    for (size_t i = 0; i < pt->n; i++) {
        const char *name = problem_param_name(pt->param[i]);
        const size_t l = strlen(name);
        int set = 0;
        for (const char *k = keys; (k = strstr(k, name)) != NULL; k += l)
            if ((k == keys || k[-1] == ' ') && k[l] == '=')
                set = 1;
        if (!set) {
            pt->param[m] = pt->param[i];
            pt->value[m++] = pt->value[i];
        }
    }
    pt->n = m;
}

/* Set field param of pt to x (a swept range's point). */
int tmpl_pt_set(ev *e, rquery_point *pt, problem_param param, double x, size_t off)
{
    for (size_t i = 0; i < pt->n; i++)
        if (pt->param[i] == param) {
            pt->value[i] = x;
            return RFBI_OK;
        }
    if (pt->n == RQUERY_POINT_MAX)
        return tmpl_fail(e, RFBI_EINVAL, off, "more than %d ranges nested", RQUERY_POINT_MAX);
    pt->param[pt->n] = param;
    pt->value[pt->n++] = x;
    return RFBI_OK;
}

/* The points of a sweep: KEY=a:b:step, a range of a real field of the
   problem (core/sweep.h: exact decimal points), typed into xs[] (*param its
   field, *typed 1); or KEY=v1,v2,..., a list of the template's own values,
   text.  vals[] holds what each point shows (at most 31 characters). */
int tmpl_sweep_points(ev *e, const tok *k, char *key, size_t keysize, char (*vals)[32],
                        double *xs, size_t cap, size_t *n, int *typed, problem_param *param)
{
    char t[TMPL_KEYS_MAX];
    tmpl_tok_text(k, t, sizeof t);
    char *eq = strchr(t, '=');
    *eq = '\0';
    snprintf(key, keysize, "%s", t);
    const char *r = eq + 1;
    *n = 0;
    *typed = 0;
    if (strchr(r, ':')) {
        double a, b, s;
        char tail;
        if (sscanf(r, "%lf:%lf:%lf%c", &a, &b, &s, &tail) != 3 || !(s > 0.0) || !(b >= a))
            return tmpl_fail(e, RFBI_EFORMAT, k->off, "range '%s' is not start:stop:step", r);
        if (problem_param_find(key, param) != RFBI_OK)
            return tmpl_fail(e, RFBI_EINVAL, k->off,
                        "a range sweeps a real field of the problem (Ts, Tb, xi_b, mu, ...); "
                        "list the values of '%s' instead", key);
        sweep_axis ax;
        if (sweep_axis_init(*param, a, b, s, cap, &ax) != RFBI_OK)
            return tmpl_fail(e, RFBI_EINVAL, k->off, "range '%s' has more than %zu points", r, cap);
        for (size_t i = 0; i < ax.count; i++) {
            xs[i] = sweep_axis_value(&ax, i);
            snprintf(vals[(*n)++], 32, "%.15g", xs[i]); /* shown, never parsed */
        }
        *typed = 1;
        return RFBI_OK;
    }
    char copy[TMPL_KEYS_MAX];
    snprintf(copy, sizeof copy, "%s", r);
    for (char *p = strtok(copy, ","); p; p = strtok(NULL, ",")) {
        if (*n == cap || strlen(p) > 31)
            return tmpl_fail(e, RFBI_EINVAL, k->off, "list '%s' too long", r);
        snprintf(vals[(*n)++], 32, "%s", p);
    }
    if (*n == 0)
        return tmpl_fail(e, RFBI_EFORMAT, k->off, "empty sweep '%s'", r);
    return RFBI_OK;
}

/* AGG KEY=RANGE ( EXPR ) */
static int parse_aggregate(ev *e, const char *agg, size_t off, val *out)
{
    const tok *k = peek(e);
    if (k->t != T_KV)
        return tmpl_fail(e, RFBI_EFORMAT, k->off, "'%s' needs KEY=RANGE and then ( expression )", agg);
    e->pos++;
    char key[TMPL_NAME_MAX];
    char(*vals)[32] = malloc(TMPL_SWEEP_MAX * sizeof *vals);
    double *xs = malloc(TMPL_SWEEP_MAX * sizeof *xs);
    if (!vals || !xs) {
        free(vals);
        free(xs);
        return RFBI_ENOMEM;
    }
    size_t n = 0;
    int typed = 0;
    problem_param param = PROBLEM_TS;
    int st = tmpl_sweep_points(e, k, key, sizeof key, vals, xs, TMPL_SWEEP_MAX, &n, &typed, &param);
    const double outer = e->nest_points > 0.0 ? e->nest_points : 1.0;
    if (st == RFBI_OK && outer * (double)n > TMPL_POINTS_MAX)
        st = tmpl_fail(e, RFBI_EINVAL, k->off,
                       "nested sweeps of %.0f points in all exceed the template's limit of %.0f "
                       "(the points of nested sweeps multiply)",
                       outer * (double)n, TMPL_POINTS_MAX);
    if (st == RFBI_OK)
        st = tmpl_expect_op(e, "(");
    const size_t start = e->pos;
    char savectx[TMPL_KEYS_MAX], saveshow[TMPL_KEYS_MAX];
    const rquery_point savept = e->pt;
    memcpy(savectx, e->ctx, sizeof savectx);
    memcpy(saveshow, e->ctxshow, sizeof saveshow);
    char rng[TMPL_KEYS_MAX];
    tmpl_tok_text(k, rng, sizeof rng);
    snprintf(e->ctxshow, sizeof e->ctxshow, "%s%s%s", saveshow, saveshow[0] ? " " : "", rng);
    double acc = 0.0, best = NAN, arg = NAN, prev = NAN;
    int all = 1, any = 0, inc = 1, dec = 1;
    size_t cnt = 0, ups = 0;
    const int amin = !strcmp(agg, "min") || !strcmp(agg, "argmin");
    const double save_nest = e->nest_points;
    e->nest_points = outer * (double)n;
    if (e->dry && n > 1)
        n = 1; /* tmpl_check: one point shows what every point would say */
    for (size_t i = 0; i < n && st == RFBI_OK; i++) {
        if (++e->points > TMPL_POINTS_MAX) {
            st = tmpl_fail(e, RFBI_EINVAL, k->off,
                           "the template's sweeps evaluate more than %.0f points in all (its "
                           "limit)", TMPL_POINTS_MAX);
            break;
        }
        e->pt = savept;
        if (typed) {
            st = tmpl_pt_set(e, &e->pt, param, xs[i], k->off);
        } else {
            snprintf(e->ctx, sizeof e->ctx, "%s%s%s=%s", savectx, savectx[0] ? " " : "", key,
                     vals[i]);
            tmpl_pt_drop_keys(&e->pt, e->ctx + strlen(savectx));
        }
        e->pos = start;
        val v;
        if (st == RFBI_OK)
            st = tmpl_parse_expr(e, &v);
        if (st == RFBI_OK)
            st = tmpl_need_num(e, &v, off);
        if (st != RFBI_OK)
            break;
        acc += v.v;
        cnt += v.v != 0.0;
        all = all && v.v != 0.0;
        any = any || v.v != 0.0;
        if (i > 0) {
            inc = inc && v.v > prev;
            dec = dec && v.v < prev;
            ups += v.v > prev;
        }
        prev = v.v;
        if (i == 0 || (amin ? v.v < best : v.v > best)) {
            best = v.v;
            arg = typed ? xs[i] : strtod(vals[i], NULL);
        }
    }
    e->nest_points = save_nest;
    memcpy(e->ctx, savectx, sizeof savectx);
    memcpy(e->ctxshow, saveshow, sizeof saveshow);
    e->pt = savept;
    free(vals);
    free(xs);
    if (st == RFBI_OK)
        st = tmpl_expect_op(e, ")");
    if (st != RFBI_OK)
        return st;
    double r = 0.0;
    if (!strcmp(agg, "min") || !strcmp(agg, "max"))
        r = best;
    else if (!strcmp(agg, "argmin") || !strcmp(agg, "argmax"))
        r = arg;
    else if (!strcmp(agg, "mean"))
        r = acc / (double)n;
    else if (!strcmp(agg, "count"))
        r = (double)cnt;
    else if (!strcmp(agg, "all"))
        r = all;
    else if (!strcmp(agg, "any"))
        r = any;
    else if (!strcmp(agg, "increasing"))
        r = inc;
    else if (!strcmp(agg, "upfrac"))
        r = n > 1 ? (double)ups / (double)(n - 1) : 0.0;
    else
        r = dec;
    tmpl_set_num(out, r, NULL);
    return RFBI_OK;
}

/* body(e, out) with the nesting counted: a template is input, and a deep
   enough nest of any recursive form (parentheses, minus signs, nots, abs,
   sqrt, a call's arguments) would overflow the stack.  parse_not,
   parse_unary and parse_primary each pass through here, so no nest goes
   deeper than TMPL_DEPTH_MAX frames (three a parenthesis, one an abs). */
static int nested(ev *e, int (*body)(ev *, val *), val *out)
{
    if (++e->depth > TMPL_DEPTH_MAX) {
        e->depth--;
        return tmpl_fail(e, RFBI_EFORMAT, peek(e)->off, "the expression nests more than %d deep",
                         TMPL_DEPTH_MAX / 3);
    }
    const int st = body(e, out);
    e->depth--;
    return st;
}

static int parse_primary(ev *e, val *out);

/* A primary, uncounted: parse_primary counts it. */
static int primary_body(ev *e, val *out)
{
    const tok *k = peek(e);
    const size_t off = k->off;
    if (k->t == T_NUM) {
        char t[64];
        tmpl_tok_text(k, t, sizeof t);
        tmpl_set_num(out, k->num, t);
        e->pos++;
        return RFBI_OK;
    }
    if (k->t == T_STR) {
        out->str = 1;
        snprintf(out->text, sizeof out->text, "%.*s", (int)k->n, k->s);
        snprintf(out->shown, sizeof out->shown, "%s", out->text);
        e->pos++;
        return RFBI_OK;
    }
    if (tmpl_is_op(k, "(")) {
        e->pos++;
        val v;
        int st = tmpl_parse_expr(e, &v); /* a ternary may nest in parentheses */
        if (st == RFBI_OK)
            st = tmpl_expect_op(e, ")");
        if (st != RFBI_OK)
            return st;
        *out = v;
        snprintf(out->shown, sizeof out->shown, "(%s)", v.shown);
        return RFBI_OK;
    }
    if (k->t != T_ID)
        return tmpl_fail(e, RFBI_EFORMAT, off, k->t == T_END ? "expected a value" : "unexpected '%.*s'",
                    (int)k->n, k->s);
    char name[TMPL_NAME_MAX];
    tmpl_tok_text(k, name, sizeof name);
    e->pos++;
    if (!strcmp(name, "abs") || !strcmp(name, "sqrt")) {
        val v;
        int st = parse_primary(e, &v);
        if (st == RFBI_OK)
            st = tmpl_need_num(e, &v, off);
        if (st != RFBI_OK)
            return st;
        const double r = name[0] == 'a' ? fabs(v.v) : sqrt(v.v);
        if (!isfinite(r) && !e->dry)
            return tmpl_fail(e, RFBI_EINVAL, off, isnan(r) ? "sqrt of a negative number"
                                                            : "%s of an overflow (infinite)",
                             name);
        char shown[TMPL_SHOWN_MAX];
        snprintf(shown, sizeof shown, "%s %s", name, v.shown);
        tmpl_set_num(out, r, shown);
        return RFBI_OK;
    }
    if (tmpl_in_list(tmpl_aggregates, name))
        return parse_aggregate(e, name, off, out);
    if (!strcmp(name, "maxof") || !strcmp(name, "minof")) {
        /* maxof(a, b, ...) */
        int st = tmpl_expect_op(e, "(");
        int first = 1;
        double best = NAN;
        char shown[TMPL_SHOWN_MAX];
        snprintf(shown, sizeof shown, "%s(", name);
        while (st == RFBI_OK) {
            val v;
            st = tmpl_parse_or(e, &v);
            if (st == RFBI_OK)
                st = tmpl_need_num(e, &v, off);
            if (st != RFBI_OK)
                break;
            if (first || (name[1] == 'a' ? v.v > best : v.v < best))
                best = v.v;
            snprintf(shown + strlen(shown), sizeof shown - strlen(shown), "%s%s",
                     first ? "" : ", ", v.shown);
            first = 0;
            if (!tmpl_is_op(peek(e), ","))
                break;
            e->pos++;
        }
        if (st == RFBI_OK)
            st = tmpl_expect_op(e, ")");
        if (st != RFBI_OK)
            return st;
        snprintf(shown + strlen(shown), sizeof shown - strlen(shown), ")");
        tmpl_set_num(out, best, shown);
        return RFBI_OK;
    }
    const rquery_function *f = rquery_find(name);
    if (f)
        return parse_call(e, f, off, out);
    const var *v = tmpl_find_var(e, name);
    if (v) {
        *out = v->v;
        return RFBI_OK;
    }
    return tmpl_fail(e, RFBI_EINVAL, off, "unknown function or name '%s'", name);
}

/* primary_body, counted (nested): issue #27's 463 nested abs overflowed the stack */
static int parse_primary(ev *e, val *out) { return nested(e, primary_body, out); }

static int parse_unary(ev *e, val *out);

static int unary_body(ev *e, val *out)
{
    if (tmpl_is_op(peek(e), "-")) {
        const size_t off = peek(e)->off;
        e->pos++;
        val v;
        int st = parse_unary(e, &v);
        if (st == RFBI_OK)
            st = tmpl_need_num(e, &v, off);
        if (st != RFBI_OK)
            return st;
        char shown[TMPL_SHOWN_MAX];
        snprintf(shown, sizeof shown, "\xe2\x88\x92%s", v.shown);
        tmpl_set_num(out, -v.v, shown);
        return RFBI_OK;
    }
    return parse_primary(e, out);
}

/* unary_body, counted (nested) */
static int parse_unary(ev *e, val *out) { return nested(e, unary_body, out); }

static int binary(ev *e, val *l, const val *r, const char *op, size_t off)
{
    int st = tmpl_need_num(e, l, off);
    if (st == RFBI_OK)
        st = tmpl_need_num(e, r, off);
    if (st != RFBI_OK)
        return st;
    double x;
    const char *sym = op;
    if (!strcmp(op, "+"))
        x = l->v + r->v;
    else if (!strcmp(op, "-"))
        x = l->v - r->v, sym = "\xe2\x88\x92";
    else if (!strcmp(op, "*"))
        x = l->v * r->v, sym = "\xc3\x97";
    else if (!strcmp(op, "/")) {
        if (r->v == 0.0)
            return tmpl_fail(e, RFBI_EINVAL, off, "division by zero");
        x = l->v / r->v;
    } else if (!strcmp(op, "<"))
        x = l->v < r->v;
    else if (!strcmp(op, ">"))
        x = l->v > r->v;
    else if (!strcmp(op, "<="))
        x = l->v <= r->v, sym = "\xe2\x89\xa4";
    else if (!strcmp(op, ">="))
        x = l->v >= r->v, sym = "\xe2\x89\xa5";
    else if (!strcmp(op, "=="))
        x = l->v == r->v, sym = "=";
    else if (!strcmp(op, "!="))
        x = l->v != r->v, sym = "\xe2\x89\xa0";
    else if (!strcmp(op, "and"))
        x = l->v != 0.0 && r->v != 0.0;
    else
        x = l->v != 0.0 || r->v != 0.0;
    char shown[TMPL_SHOWN_MAX];
    snprintf(shown, sizeof shown, "%.240s %s %.240s", l->shown, sym, r->shown);
    tmpl_set_num(l, x, shown);
    return RFBI_OK;
}

static int parse_prod(ev *e, val *out)
{
    int st = parse_unary(e, out);
    while (st == RFBI_OK && (tmpl_is_op(peek(e), "*") || tmpl_is_op(peek(e), "/"))) {
        const char *op = tmpl_is_op(peek(e), "*") ? "*" : "/";
        const size_t off = peek(e)->off;
        e->pos++;
        val r;
        st = parse_unary(e, &r);
        if (st == RFBI_OK)
            st = binary(e, out, &r, op, off);
    }
    return st;
}

static int parse_sum(ev *e, val *out)
{
    int st = parse_prod(e, out);
    while (st == RFBI_OK && (tmpl_is_op(peek(e), "+") || tmpl_is_op(peek(e), "-"))) {
        const char *op = tmpl_is_op(peek(e), "+") ? "+" : "-";
        const size_t off = peek(e)->off;
        e->pos++;
        val r;
        st = parse_prod(e, &r);
        if (st == RFBI_OK)
            st = binary(e, out, &r, op, off);
    }
    return st;
}

static int parse_cmp(ev *e, val *out)
{
    int st = parse_sum(e, out);
    static const char *const ops[] = {"<=", ">=", "==", "!=", "<", ">", NULL};
    for (size_t i = 0; st == RFBI_OK && ops[i]; i++)
        if (tmpl_is_op(peek(e), ops[i])) {
            const size_t off = peek(e)->off;
            e->pos++;
            val r;
            st = parse_sum(e, &r);
            if (st == RFBI_OK)
                st = binary(e, out, &r, ops[i], off);
            break;
        }
    return st;
}

static int parse_not(ev *e, val *out);

static int not_body(ev *e, val *out)
{
    if (tmpl_is_word(peek(e), "not")) {
        const size_t off = peek(e)->off;
        e->pos++;
        val v;
        int st = parse_not(e, &v);
        if (st == RFBI_OK)
            st = tmpl_need_num(e, &v, off);
        if (st != RFBI_OK)
            return st;
        char shown[TMPL_SHOWN_MAX];
        snprintf(shown, sizeof shown, "not %s", v.shown);
        tmpl_set_num(out, v.v == 0.0, shown);
        return RFBI_OK;
    }
    return parse_cmp(e, out);
}

/* not_body, counted (nested) */
static int parse_not(ev *e, val *out) { return nested(e, not_body, out); }

static int parse_and(ev *e, val *out)
{
    int st = parse_not(e, out);
    while (st == RFBI_OK && tmpl_is_word(peek(e), "and")) {
        const size_t off = peek(e)->off;
        e->pos++;
        val r;
        st = parse_not(e, &r);
        if (st == RFBI_OK)
            st = binary(e, out, &r, "and", off);
    }
    return st;
}

int tmpl_parse_or(ev *e, val *out)
{
    int st = parse_and(e, out);
    while (st == RFBI_OK && tmpl_is_word(peek(e), "or")) {
        const size_t off = peek(e)->off;
        e->pos++;
        val r;
        st = parse_and(e, &r);
        if (st == RFBI_OK)
            st = binary(e, out, &r, "or", off);
    }
    return st;
}

/* COND ? "a" : "b", or an or-expression. */
int tmpl_parse_expr(ev *e, val *out)
{
    int st = tmpl_parse_or(e, out);
    if (st != RFBI_OK || !tmpl_is_op(peek(e), "?"))
        return st;
    const size_t off = peek(e)->off;
    e->pos++;
    if ((st = tmpl_need_num(e, out, off)) != RFBI_OK)
        return st;
    val a, b;
    st = parse_primary(e, &a);
    if (st == RFBI_OK)
        st = tmpl_expect_op(e, ":");
    if (st == RFBI_OK)
        st = parse_primary(e, &b);
    if (st != RFBI_OK)
        return st;
    *out = out->v != 0.0 ? a : b;
    return RFBI_OK;
}


