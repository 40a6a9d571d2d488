/*
 * tmpl.c — the template evaluator; see tmpl.h for the forms.
 *
 * A placeholder is lexed into tokens (numbers, names, KEY=VALUE, @set,
 * "strings", operators, '|', %formats) and evaluated by recursive descent
 * as it is parsed: ternary > or > and > not > comparison > sum > product >
 * unary > primary.  A sweep aggregate re-parses its parenthesised
 * expression once per point with the sweep key added to the context keys,
 * which every query inside receives before its own keys (its own win).
 * Each query also records the rfbi command that reproduces it (the sweep
 * key written as its range, which `rfbi sigma` runs as a sweep) for the
 * provenance appendix.  The only English here is the verdict words and the
 * error messages; every sentence of the report is in the template.
 */
#include "report/tmpl.h"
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

#define TMPL_KEYS_MAX 4096   /* a context or call's key text */
#define TMPL_SHOWN_MAX 512   /* a value's shown text */
#define TMPL_NAME_MAX 64
#define TMPL_SWEEP_MAX 100000
#define TMPL_TABLE_COLS 24

typedef enum { T_END = 0, T_NUM, T_ID, T_KV, T_SET, T_STR, T_OP, T_PIPE, T_FMT } ttype;

typedef struct {
    ttype t;
    const char *s; /* into the template text */
    size_t n;
    double num;
    size_t off;    /* absolute offset in the template */
} tok;

typedef struct {
    int str;
    int disp;  /* a named value's own text: shown prints as is */
    double v;
    char text[TMPL_SHOWN_MAX];  /* a text value */
    char shown[TMPL_SHOWN_MAX]; /* the value as the criterion shows it */
} val;

typedef struct {
    char name[TMPL_NAME_MAX];
    val v;
} var;

typedef struct {
    char name[TMPL_NAME_MAX];
    char *keys;
} keyset;

typedef struct {
    char *cmd;
    char lines[256]; /* "12, 40, 41" */
    size_t last_line;
} command;

typedef struct {
    rquery *q;
    const char *text, *name;
    const figdef_file *figs;
    size_t nfigs;
    const char *figdir;
    var *vars;
    size_t nvars, capvars;
    keyset *sets;
    size_t nsets, capsets;
    command *cmds;
    size_t ncmds, capcmds;
    tok *toks;
    size_t ntok, captok, pos;
    char ctx[TMPL_KEYS_MAX];     /* context keys, as evaluated */
    char ctxshow[TMPL_KEYS_MAX]; /* context keys, as the commands show them */
    size_t line;                 /* of the placeholder being evaluated */
    char *err;
    size_t errlen;
    int failed;
} ev;

/* ---- errors -------------------------------------------------------------- */

static void line_col(const ev *e, size_t off, size_t *line, size_t *col)
{
    *line = 1;
    *col = 1;
    for (size_t i = 0; i < off && e->text[i]; i++) {
        if (e->text[i] == '\n') {
            (*line)++;
            *col = 1;
        } else if (((unsigned char)e->text[i] & 0xC0) != 0x80) {
            (*col)++;
        }
    }
}

/* Record the first fault at offset off; returns st. */
static int fail(ev *e, int st, size_t off, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 4, 5)))
#endif
    ;
static int fail(ev *e, int st, size_t off, const char *fmt, ...)
{
    if (e->failed)
        return st;
    e->failed = 1;
    size_t line, col;
    line_col(e, off, &line, &col);
    int n = snprintf(e->err, e->errlen, "%s:%zu:%zu: ", e->name, line, col);
    if (n >= 0 && (size_t)n < e->errlen) {
        va_list ap;
        va_start(ap, fmt);
        vsnprintf(e->err + n, e->errlen - (size_t)n, fmt, ap);
        va_end(ap);
    }
    return st;
}

/* ---- lexer ----------------------------------------------------------------- */

static int push(ev *e, ttype t, const char *s, size_t n, size_t off)
{
    if (e->ntok == e->captok) {
        const size_t cap = e->captok ? 2 * e->captok : 64;
        tok *nt = realloc(e->toks, cap * sizeof *nt);
        if (!nt)
            return RFBI_ENOMEM;
        e->toks = nt;
        e->captok = cap;
    }
    tok *k = &e->toks[e->ntok++];
    k->t = t;
    k->s = s;
    k->n = n;
    k->num = 0.0;
    k->off = off;
    return RFBI_OK;
}

static int is_id0(int c) { return isalpha(c) || c == '_'; }
static int is_id(int c) { return isalnum(c) || c == '_'; }

/* Tokens of text [a, b) of the template. */
static int lex(ev *e, size_t a, size_t b)
{
    e->ntok = 0;
    e->pos = 0;
    const char *t = e->text;
    size_t i = a;
    int st = RFBI_OK;
    while (st == RFBI_OK) {
        while (i < b && isspace((unsigned char)t[i]))
            i++;
        if (i >= b)
            break;
        const size_t s = i;
        const int c = (unsigned char)t[i];
        if (c == '"') {
            i++;
            while (i < b && t[i] != '"' && t[i] != '\n')
                i++;
            if (i >= b || t[i] != '"')
                return fail(e, RFBI_EFORMAT, s, "unterminated string");
            st = push(e, T_STR, t + s + 1, i - s - 1, s);
            i++;
        } else if (isdigit(c) || (c == '.' && i + 1 < b && isdigit((unsigned char)t[i + 1]))) {
            char *end;
            const double v = strtod(t + i, &end);
            i = (size_t)(end - t);
            if (i > b || (i < b && (is_id((unsigned char)t[i]) || t[i] == '.')))
                return fail(e, RFBI_EFORMAT, s, "malformed number");
            st = push(e, T_NUM, t + s, i - s, s);
            if (st == RFBI_OK)
                e->toks[e->ntok - 1].num = v;
        } else if (c == '@') {
            i++;
            while (i < b && is_id((unsigned char)t[i]))
                i++;
            if (i == s + 1)
                return fail(e, RFBI_EFORMAT, s, "'@' needs a key-set name");
            st = push(e, T_SET, t + s + 1, i - s - 1, s);
        } else if (is_id0(c)) {
            while (i < b && is_id((unsigned char)t[i]))
                i++;
            if (i < b && t[i] == '=' && !(i + 1 < b && t[i + 1] == '=')) {
                i++;
                /* a value ends at a space, ')', '|', or a ',' before a space (an
                   argument list's comma; a value's own commas have none after) */
                while (i < b && !isspace((unsigned char)t[i]) && t[i] != ')' && t[i] != '|' &&
                       !(t[i] == ',' && (i + 1 >= b || isspace((unsigned char)t[i + 1]))))
                    i++;
                st = push(e, T_KV, t + s, i - s, s);
            } else {
                st = push(e, T_ID, t + s, i - s, s);
            }
        } else if (c == '|') {
            st = push(e, T_PIPE, t + s, 1, s);
            i++;
        } else if (c == '%') {
            while (i < b && !isspace((unsigned char)t[i]) && t[i] != '|')
                i++;
            st = push(e, T_FMT, t + s, i - s, s);
        } else if (strchr("<>=!", c) && i + 1 < b && t[i + 1] == '=') {
            st = push(e, T_OP, t + s, 2, s);
            i += 2;
        } else if (strchr("+-*/()<>?:=,", c)) {
            st = push(e, T_OP, t + s, 1, s);
            i++;
        } else {
            return fail(e, RFBI_EFORMAT, s, "unexpected character '%c'", c);
        }
    }
    if (st == RFBI_OK)
        st = push(e, T_END, t + b, 0, b);
    return st;
}

static const tok *peek(const ev *e) { return &e->toks[e->pos]; }
static int is_op(const tok *k, const char *op)
{
    return k->t == T_OP && k->n == strlen(op) && strncmp(k->s, op, k->n) == 0;
}
static int is_word(const tok *k, const char *w)
{
    return k->t == T_ID && k->n == strlen(w) && strncmp(k->s, w, k->n) == 0;
}
static void tok_text(const tok *k, char *buf, size_t size)
{
    snprintf(buf, size, "%.*s", (int)k->n, k->s);
}

/* ---- numbers ------------------------------------------------------------- */

/* Check a printf conversion for one double: %[flags][width][.prec](f|e|E|g|G|d). */
static int fmt_ok(const char *f)
{
    if (*f++ != '%')
        return 0;
    while (*f && strchr("-+ #0", *f))
        f++;
    for (int i = 0; i < 2 && isdigit((unsigned char)*f); i++)
        f++;
    if (*f == '.') {
        f++;
        if (!isdigit((unsigned char)*f))
            return 0;
        for (int i = 0; i < 2 && isdigit((unsigned char)*f); i++)
            f++;
    }
    return *f && strchr("feEgGd", *f) && f[1] == '\0';
}

/* Format v with f (checked by fmt_ok), or the default (integers whole,
   else 4 significant digits); a true minus sign, and no "-0". */
static void fmt_number(double v, const char *f, char *out, size_t size)
{
    char buf[128];
    if (f && f[strlen(f) - 1] == 'd') {
        char ff[32];
        snprintf(ff, sizeof ff, "%.*slld", (int)(strlen(f) - 1), f);
#if defined(__GNUC__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wformat-nonliteral"
#endif
        snprintf(buf, sizeof buf, ff, (long long)llround(v));
    } else if (f) {
        snprintf(buf, sizeof buf, f, v);
#if defined(__GNUC__)
#pragma GCC diagnostic pop
#endif
    } else if (v == floor(v) && fabs(v) < 1e15) {
        snprintf(buf, sizeof buf, "%.0f", v);
    } else {
        snprintf(buf, sizeof buf, "%.4g", v);
    }
    const char *p = buf;
    while (*p == ' ')
        p++;
    int zero = 1;
    for (const char *q = p; *q && *q != 'e' && *q != 'E'; q++)
        if (isdigit((unsigned char)*q) && *q != '0')
            zero = 0;
    size_t o = 0;
    for (const char *q = buf; *q && o + 4 < size; q++) {
        if (*q == '-' && (q == buf || q[-1] == ' ')) {
            if (zero)
                continue;
            memcpy(out + o, "\xe2\x88\x92", 3); /* U+2212 */
            o += 3;
        } else {
            out[o++] = *q;
        }
    }
    out[o] = '\0';
}

static void set_num(val *v, double x, const char *shown)
{
    v->str = 0;
    v->disp = 0;
    v->v = x;
    v->text[0] = '\0';
    if (shown)
        snprintf(v->shown, sizeof v->shown, "%s", shown);
    else
        fmt_number(x, NULL, v->shown, sizeof v->shown);
}

/* ---- names ------------------------------------------------------------------ */

static var *find_var(ev *e, const char *name)
{
    for (size_t i = 0; i < e->nvars; i++)
        if (strcmp(e->vars[i].name, name) == 0)
            return &e->vars[i];
    return NULL;
}

static keyset *find_set(ev *e, const char *name)
{
    for (size_t i = 0; i < e->nsets; i++)
        if (strcmp(e->sets[i].name, name) == 0)
            return &e->sets[i];
    return NULL;
}

static const char *const aggregates[] = {"min",   "max", "argmin",     "argmax",     "mean",
                                         "count", "all", "any",        "increasing", "decreasing",
                                         "upfrac", NULL};
static const char *const reserved[] = {"and", "or", "not", "abs", "sqrt", "maxof", "minof", "let", "keys",
                                       "verdict", "criterion", "table", "figure", "provenance",
                                       NULL};

static int in_list(const char *const *l, const char *s)
{
    for (; *l; l++)
        if (strcmp(*l, s) == 0)
            return 1;
    return 0;
}

/* Append the keys of token k (KEY=VALUE, or @set expanded) to buf. */
static int add_keys(ev *e, const tok *k, char *buf, size_t size)
{
    char t[TMPL_KEYS_MAX];
    const char *src = t;
    if (k->t == T_SET) {
        char nm[TMPL_NAME_MAX];
        tok_text(k, nm, sizeof nm);
        const keyset *s = find_set(e, nm);
        if (!s)
            return fail(e, RFBI_EINVAL, k->off, "unknown key set '@%s'", nm);
        src = s->keys;
    } else {
        tok_text(k, t, sizeof t);
    }
    const size_t len = strlen(buf);
    if (len + strlen(src) + 2 >= size)
        return fail(e, RFBI_EINVAL, k->off, "too many keys");
    snprintf(buf + len, size - len, "%s%s", len ? " " : "", src);
    return RFBI_OK;
}

/* keys with later duplicates winning, each key once, in first-use order. */
static void merge_keys(const char *in, char *out, size_t size)
{
    char copy[2 * TMPL_KEYS_MAX];
    snprintf(copy, sizeof copy, "%s", in);
    char *kv[256];
    size_t n = 0;
    for (char *p = strtok(copy, " "); p && n < 256; p = strtok(NULL, " "))
        kv[n++] = p;
    out[0] = '\0';
    size_t o = 0;
    for (size_t i = 0; i < n; i++) {
        const size_t kl = strcspn(kv[i], "=");
        int seen = 0;
        for (size_t j = 0; j < i && !seen; j++)
            seen = strncmp(kv[j], kv[i], kl) == 0 && kv[j][kl] == '=';
        if (seen)
            continue;
        const char *last = kv[i];
        for (size_t j = i + 1; j < n; j++)
            if (strncmp(kv[j], kv[i], kl) == 0 && kv[j][kl] == '=')
                last = kv[j];
        const int w = snprintf(out + o, size - o, "%s%s", o ? " " : "", last);
        if (w < 0 || (size_t)w >= size - o)
            break;
        o += (size_t)w;
    }
}

/* ---- provenance ------------------------------------------------------------- */

static int note_command(ev *e, const char *fn, const char *callkeys)
{
    static const struct {
        const char *fn, *cmd;
    } map[] = {{"mc", "montecarlo"},        {"rec", "timehist"},      {"rec_duration", "timehist"},
               {"rec_pga", "timehist"},     {"rec_arias", "timehist"}, {"rec_fpeak", "timehist"},
               {"rec_pred_pga", "timehist"}, {"rec_pred_arias", "timehist"},
               {"psd_fpeak", "psd"},        {"psd_peak", "psd"},       {"psd_at", "psd"}};
    const char *cmd = "sigma";
    for (size_t i = 0; i < sizeof map / sizeof map[0]; i++)
        if (strcmp(map[i].fn, fn) == 0)
            cmd = map[i].cmd;
    char all[2 * TMPL_KEYS_MAX], merged[TMPL_KEYS_MAX], line[TMPL_KEYS_MAX + 32];
    snprintf(all, sizeof all, "%s %s", e->ctxshow, callkeys);
    merge_keys(all, merged, sizeof merged);
    snprintf(line, sizeof line, "rfbi %s %s", cmd, merged);
    for (size_t i = 0; i < e->ncmds; i++)
        if (strcmp(e->cmds[i].cmd, line) == 0) {
            command *c = &e->cmds[i];
            if (c->last_line != e->line) {
                const size_t l = strlen(c->lines);
                if (l + 16 < sizeof c->lines)
                    snprintf(c->lines + l, sizeof c->lines - l, ", %zu", e->line);
                else if (l + 4 < sizeof c->lines && c->lines[l - 1] != '.')
                    snprintf(c->lines + l, sizeof c->lines - l, ", …");
                c->last_line = e->line;
            }
            return RFBI_OK;
        }
    if (e->ncmds == e->capcmds) {
        const size_t cap = e->capcmds ? 2 * e->capcmds : 64;
        command *nc = realloc(e->cmds, cap * sizeof *nc);
        if (!nc)
            return RFBI_ENOMEM;
        e->cmds = nc;
        e->capcmds = cap;
    }
    command *c = &e->cmds[e->ncmds];
    c->cmd = malloc(strlen(line) + 1);
    if (!c->cmd)
        return RFBI_ENOMEM;
    strcpy(c->cmd, line);
    snprintf(c->lines, sizeof c->lines, "%zu", e->line);
    c->last_line = e->line;
    e->ncmds++;
    return RFBI_OK;
}

/* ---- expressions -------------------------------------------------------------- */

static int parse_expr(ev *e, val *out);
static int parse_or(ev *e, val *out);

static int expect_op(ev *e, const char *op)
{
    if (!is_op(peek(e), op))
        return fail(e, RFBI_EFORMAT, peek(e)->off, "expected '%s'", op);
    e->pos++;
    return RFBI_OK;
}

static int need_num(ev *e, const val *v, size_t off)
{
    if (v->str)
        return fail(e, RFBI_EINVAL, off, "a text value where a number is needed");
    return RFBI_OK;
}

/* A query: FUNCTION WORD... KEY=VALUE|@set ... */
static int parse_call(ev *e, const rquery_function *f, size_t off, val *out)
{
    const size_t first = e->pos;
    char words[2][TMPL_NAME_MAX];
    const char *w[3] = {NULL, NULL, NULL};
    for (unsigned i = 0; i < f->words; i++) {
        const tok *k = peek(e);
        if (k->t != T_ID && k->t != T_NUM)
            return fail(e, RFBI_EINVAL, k->off, "'%s' needs %u word%s before its keys", f->name,
                        f->words, f->words == 1 ? "" : "s");
        tok_text(k, words[i], sizeof words[i]);
        w[i] = words[i];
        e->pos++;
    }
    char callkeys[TMPL_KEYS_MAX] = "";
    while (peek(e)->t == T_KV || peek(e)->t == T_SET) {
        if (!f->keys)
            return fail(e, RFBI_EINVAL, peek(e)->off, "'%s' takes no keys", f->name);
        int st = add_keys(e, peek(e), callkeys, sizeof callkeys);
        if (st != RFBI_OK)
            return st;
        e->pos++;
    }
    char keys[2 * TMPL_KEYS_MAX];
    snprintf(keys, sizeof keys, "%s%s%s", e->ctx, e->ctx[0] && callkeys[0] ? " " : "", callkeys);
    char msg[1024];
    int st;
    if (f->text) {
        const char *s = NULL;
        st = rquery_text(e->q, f->name, w, keys, &s, msg, sizeof msg);
        if (st == RFBI_OK) {
            out->str = 1;
            snprintf(out->text, sizeof out->text, "%s", s);
            snprintf(out->shown, sizeof out->shown, "%s", s);
        }
    } else {
        double x = NAN;
        st = rquery_number(e->q, f->name, w, keys, &x, msg, sizeof msg);
        if (st == RFBI_OK && !isfinite(x)) {
            snprintf(msg, sizeof msg, "the value is not finite (%g)", x);
            st = RFBI_EINVAL;
        }
        if (st == RFBI_OK)
            set_num(out, x, NULL);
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
        return fail(e, st, off, "%s: %s", f->name, msg[0] ? msg : rfbi_strerror(st));
    }
    if (f->keys)
        return note_command(e, f->name, callkeys);
    return RFBI_OK;
}

/* The points of a sweep KEY=a:b:step or KEY=v1,v2,... : *n values written
   (as text) into vals, each at most 31 characters. */
static int sweep_points(ev *e, const tok *k, char *key, size_t keysize, char (*vals)[32],
                        size_t cap, size_t *n)
{
    char t[TMPL_KEYS_MAX];
    tok_text(k, t, sizeof t);
    char *eq = strchr(t, '=');
    *eq = '\0';
    snprintf(key, keysize, "%s", t);
    const char *r = eq + 1;
    *n = 0;
    if (strchr(r, ':')) {
        double a, b, s;
        char tail;
        if (sscanf(r, "%lf:%lf:%lf%c", &a, &b, &s, &tail) != 3 || !(s > 0.0) || !(b >= a))
            return fail(e, RFBI_EFORMAT, k->off, "range '%s' is not start:stop:step", r);
        const double m = floor((b - a) / s * (1.0 + 64.0 * DBL_EPSILON)) + 1.0;
        if (m > (double)cap)
            return fail(e, RFBI_EINVAL, k->off, "range '%s' has more than %zu points", r, cap);
        for (size_t i = 0; i < (size_t)m; i++)
            snprintf(vals[(*n)++], 32, "%.15g", a + (double)i * s);
        return RFBI_OK;
    }
    char copy[TMPL_KEYS_MAX];
    snprintf(copy, sizeof copy, "%s", r);
    for (char *p = strtok(copy, ","); p; p = strtok(NULL, ",")) {
        if (*n == cap || strlen(p) > 31)
            return fail(e, RFBI_EINVAL, k->off, "list '%s' too long", r);
        snprintf(vals[(*n)++], 32, "%s", p);
    }
    if (*n == 0)
        return fail(e, RFBI_EFORMAT, k->off, "empty sweep '%s'", r);
    return RFBI_OK;
}

/* AGG KEY=RANGE ( EXPR ) */
static int parse_aggregate(ev *e, const char *agg, size_t off, val *out)
{
    const tok *k = peek(e);
    if (k->t != T_KV)
        return fail(e, RFBI_EFORMAT, k->off, "'%s' needs KEY=RANGE and then ( expression )", agg);
    e->pos++;
    char key[TMPL_NAME_MAX];
    char(*vals)[32] = malloc(TMPL_SWEEP_MAX * sizeof *vals);
    if (!vals)
        return RFBI_ENOMEM;
    size_t n = 0;
    int st = sweep_points(e, k, key, sizeof key, vals, TMPL_SWEEP_MAX, &n);
    if (st == RFBI_OK)
        st = expect_op(e, "(");
    const size_t start = e->pos;
    char savectx[TMPL_KEYS_MAX], saveshow[TMPL_KEYS_MAX];
    memcpy(savectx, e->ctx, sizeof savectx);
    memcpy(saveshow, e->ctxshow, sizeof saveshow);
    char rng[TMPL_KEYS_MAX];
    tok_text(k, rng, sizeof rng);
    snprintf(e->ctxshow, sizeof e->ctxshow, "%s%s%s", saveshow, saveshow[0] ? " " : "", rng);
    double acc = 0.0, best = NAN, arg = NAN, prev = NAN;
    int all = 1, any = 0, inc = 1, dec = 1;
    size_t cnt = 0, ups = 0;
    const int amin = !strcmp(agg, "min") || !strcmp(agg, "argmin");
    for (size_t i = 0; i < n && st == RFBI_OK; i++) {
        snprintf(e->ctx, sizeof e->ctx, "%s%s%s=%s", savectx, savectx[0] ? " " : "", key, vals[i]);
        e->pos = start;
        val v;
        st = parse_expr(e, &v);
        if (st == RFBI_OK)
            st = need_num(e, &v, off);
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
            arg = strtod(vals[i], NULL);
        }
    }
    memcpy(e->ctx, savectx, sizeof savectx);
    memcpy(e->ctxshow, saveshow, sizeof saveshow);
    free(vals);
    if (st == RFBI_OK)
        st = expect_op(e, ")");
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
    set_num(out, r, NULL);
    return RFBI_OK;
}

static int parse_primary(ev *e, val *out)
{
    const tok *k = peek(e);
    const size_t off = k->off;
    if (k->t == T_NUM) {
        char t[64];
        tok_text(k, t, sizeof t);
        set_num(out, k->num, t);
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
    if (is_op(k, "(")) {
        e->pos++;
        val v;
        int st = parse_or(e, &v);
        if (st == RFBI_OK)
            st = expect_op(e, ")");
        if (st != RFBI_OK)
            return st;
        *out = v;
        snprintf(out->shown, sizeof out->shown, "(%s)", v.shown);
        return RFBI_OK;
    }
    if (k->t != T_ID)
        return fail(e, RFBI_EFORMAT, off, k->t == T_END ? "expected a value" : "unexpected '%.*s'",
                    (int)k->n, k->s);
    char name[TMPL_NAME_MAX];
    tok_text(k, name, sizeof name);
    e->pos++;
    if (!strcmp(name, "abs") || !strcmp(name, "sqrt")) {
        val v;
        int st = parse_primary(e, &v);
        if (st == RFBI_OK)
            st = need_num(e, &v, off);
        if (st != RFBI_OK)
            return st;
        const double r = name[0] == 'a' ? fabs(v.v) : sqrt(v.v);
        if (!isfinite(r))
            return fail(e, RFBI_EINVAL, off, "sqrt of a negative number");
        char shown[TMPL_SHOWN_MAX];
        snprintf(shown, sizeof shown, "%s %s", name, v.shown);
        set_num(out, r, shown);
        return RFBI_OK;
    }
    if (in_list(aggregates, name))
        return parse_aggregate(e, name, off, out);
    if (!strcmp(name, "maxof") || !strcmp(name, "minof")) {
        /* maxof(a, b, ...) */
        int st = expect_op(e, "(");
        int first = 1;
        double best = NAN;
        char shown[TMPL_SHOWN_MAX];
        snprintf(shown, sizeof shown, "%s(", name);
        while (st == RFBI_OK) {
            val v;
            st = parse_or(e, &v);
            if (st == RFBI_OK)
                st = need_num(e, &v, off);
            if (st != RFBI_OK)
                break;
            if (first || (name[1] == 'a' ? v.v > best : v.v < best))
                best = v.v;
            snprintf(shown + strlen(shown), sizeof shown - strlen(shown), "%s%s",
                     first ? "" : ", ", v.shown);
            first = 0;
            if (!is_op(peek(e), ","))
                break;
            e->pos++;
        }
        if (st == RFBI_OK)
            st = expect_op(e, ")");
        if (st != RFBI_OK)
            return st;
        snprintf(shown + strlen(shown), sizeof shown - strlen(shown), ")");
        set_num(out, best, shown);
        return RFBI_OK;
    }
    const rquery_function *f = rquery_find(name);
    if (f)
        return parse_call(e, f, off, out);
    const var *v = find_var(e, name);
    if (v) {
        *out = v->v;
        return RFBI_OK;
    }
    return fail(e, RFBI_EINVAL, off, "unknown function or name '%s'", name);
}

static int parse_unary(ev *e, val *out)
{
    if (is_op(peek(e), "-")) {
        const size_t off = peek(e)->off;
        e->pos++;
        val v;
        int st = parse_unary(e, &v);
        if (st == RFBI_OK)
            st = need_num(e, &v, off);
        if (st != RFBI_OK)
            return st;
        char shown[TMPL_SHOWN_MAX];
        snprintf(shown, sizeof shown, "\xe2\x88\x92%s", v.shown);
        set_num(out, -v.v, shown);
        return RFBI_OK;
    }
    return parse_primary(e, out);
}

static int binary(ev *e, val *l, const val *r, const char *op, size_t off)
{
    int st = need_num(e, l, off);
    if (st == RFBI_OK)
        st = need_num(e, r, off);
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
            return fail(e, RFBI_EINVAL, off, "division by zero");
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
    set_num(l, x, shown);
    return RFBI_OK;
}

static int parse_prod(ev *e, val *out)
{
    int st = parse_unary(e, out);
    while (st == RFBI_OK && (is_op(peek(e), "*") || is_op(peek(e), "/"))) {
        const char *op = is_op(peek(e), "*") ? "*" : "/";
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
    while (st == RFBI_OK && (is_op(peek(e), "+") || is_op(peek(e), "-"))) {
        const char *op = is_op(peek(e), "+") ? "+" : "-";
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
        if (is_op(peek(e), ops[i])) {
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

static int parse_not(ev *e, val *out)
{
    if (is_word(peek(e), "not")) {
        const size_t off = peek(e)->off;
        e->pos++;
        val v;
        int st = parse_not(e, &v);
        if (st == RFBI_OK)
            st = need_num(e, &v, off);
        if (st != RFBI_OK)
            return st;
        char shown[TMPL_SHOWN_MAX];
        snprintf(shown, sizeof shown, "not %s", v.shown);
        set_num(out, v.v == 0.0, shown);
        return RFBI_OK;
    }
    return parse_cmp(e, out);
}

static int parse_and(ev *e, val *out)
{
    int st = parse_not(e, out);
    while (st == RFBI_OK && is_word(peek(e), "and")) {
        const size_t off = peek(e)->off;
        e->pos++;
        val r;
        st = parse_not(e, &r);
        if (st == RFBI_OK)
            st = binary(e, out, &r, "and", off);
    }
    return st;
}

static int parse_or(ev *e, val *out)
{
    int st = parse_and(e, out);
    while (st == RFBI_OK && is_word(peek(e), "or")) {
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
static int parse_expr(ev *e, val *out)
{
    int st = parse_or(e, out);
    if (st != RFBI_OK || !is_op(peek(e), "?"))
        return st;
    const size_t off = peek(e)->off;
    e->pos++;
    if ((st = need_num(e, out, off)) != RFBI_OK)
        return st;
    val a, b;
    st = parse_primary(e, &a);
    if (st == RFBI_OK)
        st = expect_op(e, ":");
    if (st == RFBI_OK)
        st = parse_primary(e, &b);
    if (st != RFBI_OK)
        return st;
    *out = out->v != 0.0 ? a : b;
    return RFBI_OK;
}

/* Filters after '|': mm cm pct g abs, "text", and a format (last). The
   result text goes to out. */
static int apply_filters(ev *e, val *v, char *out, size_t size)
{
    const char *fmt = NULL;
    char fbuf[32], suffix[TMPL_SHOWN_MAX] = "";
    int changed = 0;
    while (peek(e)->t == T_PIPE) {
        e->pos++;
        changed = changed || peek(e)->t != T_STR;
        const tok *k = peek(e);
        char t[TMPL_SHOWN_MAX];
        tok_text(k, t, sizeof t);
        if (fmt && k->t != T_STR)
            return fail(e, RFBI_EFORMAT, k->off, "the format must be the last filter");
        if (k->t == T_STR) {
            snprintf(suffix + strlen(suffix), sizeof suffix - strlen(suffix), "%s", t);
        } else if (v->str) {
            return fail(e, RFBI_EINVAL, k->off, "filter '%s' on a text value", t);
        } else if (k->t == T_FMT) {
            if (!fmt_ok(t) || strlen(t) >= sizeof fbuf)
                return fail(e, RFBI_EFORMAT, k->off,
                            "bad format '%s' (one of %%[flags][width][.prec]f, e, g, E, G or d)",
                            t);
            snprintf(fbuf, sizeof fbuf, "%s", t);
            fmt = fbuf;
        } else if (k->t == T_ID && !strcmp(t, "mm")) {
            v->v *= 1e3;
        } else if (k->t == T_ID && !strcmp(t, "cm")) {
            v->v *= 1e2;
        } else if (k->t == T_ID && !strcmp(t, "cm2")) {
            v->v *= 1e4;
        } else if (k->t == T_ID && !strcmp(t, "pct")) {
            v->v *= 1e2;
        } else if (k->t == T_ID && !strcmp(t, "g")) {
            v->v /= RFBI_G;
        } else if (k->t == T_ID && !strcmp(t, "abs")) {
            v->v = fabs(v->v);
        } else {
            return fail(e, RFBI_EFORMAT, k->off,
                        "unknown filter '%s' (mm, cm, cm2, pct, g, abs, \"text\" or a %%format)", t);
        }
        e->pos++;
    }
    if (peek(e)->t != T_END)
        return fail(e, RFBI_EFORMAT, peek(e)->off, "unexpected '%.*s'", (int)peek(e)->n,
                    peek(e)->s);
    if (v->str)
        snprintf(out, size, "%s%s", v->text, suffix);
    else if (v->disp && !fmt && !changed)
        snprintf(out, size, "%s%s", v->shown, suffix);
    else {
        fmt_number(v->v, fmt, out, size);
        snprintf(out + strlen(out), size - strlen(out), "%s", suffix);
    }
    return RFBI_OK;
}

/* ---- placeholder forms ------------------------------------------------------- */

static int def_name(ev *e, char *name, const char *what)
{
    const tok *k = peek(e);
    if (k->t != T_ID || k->n >= TMPL_NAME_MAX)
        return fail(e, RFBI_EFORMAT, k->off, "'%s' needs NAME = ... (spaces around '=')", what);
    tok_text(k, name, TMPL_NAME_MAX);
    if (rquery_find(name) || in_list(aggregates, name) || in_list(reserved, name))
        return fail(e, RFBI_EINVAL, k->off, "'%s' is a function's name", name);
    e->pos++;
    return expect_op(e, "=");
}

static int form_let(ev *e)
{
    char name[TMPL_NAME_MAX];
    int st = def_name(e, name, "let");
    val v;
    if (st == RFBI_OK)
        st = parse_expr(e, &v);
    char shown[TMPL_SHOWN_MAX];
    /* without filters a condition keeps its criterion as its shown text,
       so that a verdict on it shows the rule and its numbers */
    const int plain = peek(e)->t == T_END;
    const val raw = v;
    if (st == RFBI_OK)
        st = apply_filters(e, &v, shown, sizeof shown);
    if (st != RFBI_OK)
        return st;
    if (plain && !v.str)
        snprintf(shown, sizeof shown, "%s", raw.shown);
    var *slot = find_var(e, name);
    if (!slot) {
        if (e->nvars == e->capvars) {
            const size_t cap = e->capvars ? 2 * e->capvars : 64;
            var *nv = realloc(e->vars, cap * sizeof *nv);
            if (!nv)
                return RFBI_ENOMEM;
            e->vars = nv;
            e->capvars = cap;
        }
        slot = &e->vars[e->nvars++];
        snprintf(slot->name, sizeof slot->name, "%s", name);
    }
    slot->v = v;
    slot->v.disp = 1;
    snprintf(slot->v.shown, sizeof slot->v.shown, "%s", shown);
    if (v.str)
        snprintf(slot->v.text, sizeof slot->v.text, "%s", shown);
    return RFBI_OK;
}

static int form_keys(ev *e)
{
    char name[TMPL_NAME_MAX];
    int st = def_name(e, name, "keys");
    char keys[TMPL_KEYS_MAX] = "";
    while (st == RFBI_OK && (peek(e)->t == T_KV || peek(e)->t == T_SET)) {
        st = add_keys(e, peek(e), keys, sizeof keys);
        e->pos++;
    }
    if (st == RFBI_OK && peek(e)->t != T_END)
        st = fail(e, RFBI_EFORMAT, peek(e)->off, "a key set holds KEY=VALUE and @set only");
    if (st != RFBI_OK)
        return st;
    keyset *s = find_set(e, name);
    if (!s) {
        if (e->nsets == e->capsets) {
            const size_t cap = e->capsets ? 2 * e->capsets : 32;
            keyset *ns = realloc(e->sets, cap * sizeof *ns);
            if (!ns)
                return RFBI_ENOMEM;
            e->sets = ns;
            e->capsets = cap;
        }
        s = &e->sets[e->nsets++];
        snprintf(s->name, sizeof s->name, "%s", name);
        s->keys = NULL;
    }
    free(s->keys);
    s->keys = malloc(strlen(keys) + 1);
    if (!s->keys)
        return RFBI_ENOMEM;
    strcpy(s->keys, keys);
    return RFBI_OK;
}

/* verdict / criterion COND */
static int form_verdict(ev *e, int verdict, sbuf *out)
{
    const size_t off = peek(e)->off;
    val v;
    int st = parse_or(e, &v);
    if (st == RFBI_OK)
        st = need_num(e, &v, off);
    if (st == RFBI_OK && peek(e)->t != T_END)
        st = fail(e, RFBI_EFORMAT, peek(e)->off, "unexpected '%.*s'", (int)peek(e)->n,
                  peek(e)->s);
    if (st != RFBI_OK)
        return st;
    if (verdict)
        sbuf_printf(out, "%s (criterion %s: %s)", v.v != 0.0 ? "holds" : "does not hold",
                    v.v != 0.0 ? "met" : "not met", v.shown);
    else
        sbuf_puts(out, v.shown);
    return RFBI_OK;
}

static int form_value(ev *e, sbuf *out)
{
    val v;
    char text[TMPL_SHOWN_MAX];
    int st = parse_expr(e, &v);
    if (st == RFBI_OK)
        st = apply_filters(e, &v, text, sizeof text);
    if (st == RFBI_OK)
        sbuf_puts(out, text);
    return st;
}

/* {{figure ID ... [cols=N]}}: a figure's panels, or chosen panels of one
   figure, as a pandoc div the filter templates/rfbi.lua lays out. */
static int form_figure(ev *e, sbuf *out)
{
    const figdef_file *fig = NULL;
    const figdef_panel *pan[FIGDEF_MAX_PANELS];
    size_t np = 0;
    long cols = 0;
    double width = 0.0;
    for (const tok *k = peek(e); k->t != T_END; k = peek(e)) {
        char id[TMPL_NAME_MAX];
        tok_text(k, id, sizeof id);
        if (k->t == T_KV && !strncmp(id, "cols=", 5)) {
            cols = strtol(id + 5, NULL, 10);
            if (cols < 1 || cols > 3)
                return fail(e, RFBI_EINVAL, k->off, "cols must be 1, 2 or 3");
            e->pos++;
            continue;
        }
        if (k->t == T_KV && !strncmp(id, "width=", 6)) {
            char *end;
            width = strtod(id + 6, &end);
            if (*end || !(width > 0.05 && width <= 1.0))
                return fail(e, RFBI_EINVAL, k->off, "width is a fraction of the line, 0.05 to 1");
            e->pos++;
            continue;
        }
        if (k->t != T_ID)
            return fail(e, RFBI_EFORMAT, k->off, "figure takes figure or panel ids");
        int found = 0;
        for (size_t i = 0; i < e->nfigs && !found; i++) {
            const figdef_file *f = &e->figs[i];
            if (fig && fig != f)
                continue;
            if (!strcmp(f->id, id)) {
                for (size_t p = 0; p < f->npanels && np < FIGDEF_MAX_PANELS; p++)
                    pan[np++] = &f->panels[p];
                fig = f;
                found = 1;
            }
            for (size_t p = 0; p < f->npanels && !found; p++)
                if (!strcmp(f->panels[p].id, id) && np < FIGDEF_MAX_PANELS) {
                    pan[np++] = &f->panels[p];
                    fig = f;
                    found = 1;
                }
        }
        if (!found)
            return fail(e, RFBI_EINVAL, k->off, "no figure or panel '%s'%s", id,
                        fig ? " in the same figure" : "");
        e->pos++;
    }
    if (!fig)
        return fail(e, RFBI_EFORMAT, peek(e)->off, "figure needs an id");
    if (!cols)
        cols = np == 1 ? 1 : 2;
    const char *num = fig->id;
    while (*num && !isdigit((unsigned char)*num))
        num++;
    sbuf_printf(out, "::: {#%s .rfbi-figure number=\"%s\" cols=\"%ld\"", fig->id, num, cols);
    if (width > 0.0)
        sbuf_printf(out, " width=\"%.2f\"", width);
    sbuf_puts(out, "}\n");
    for (size_t i = 0; i < np; i++) {
        sbuf_puts(out, "![");
        if (np > 1) /* one panel: the figure's caption says it all */
            tmpl_caption(pan[i]->title, out);
        sbuf_printf(out, "](%s/%s){#%s}\n\n", e->figdir, pan[i]->id, pan[i]->id);
    }
    /* the figure's title less its "Fig. N:" label, which the layout adds */
    const char *t = fig->title, *colon = strchr(t, ':');
    if (!strncmp(t, "Fig", 3) && colon && colon - t < 12)
        t = colon + 1;
    while (*t == ' ')
        t++;
    /* a sentence: its first letter upper-case */
    char cap[FIGDEF_TEXT];
    snprintf(cap, sizeof cap, "%s", t);
    if (cap[0] >= 'a' && cap[0] <= 'z')
        cap[0] = (char)(cap[0] - 'a' + 'A');
    tmpl_caption(cap, out);
    sbuf_puts(out, ".\n:::");
    return sbuf_status(out);
}

/* A table line "WORD REST": the offset of REST's start and its end. */
typedef struct {
    size_t a, b;      /* the part after the word */
    size_t split;     /* offset of "::" (0: none) */
} tline;

static int form_table(ev *e, size_t a, size_t b, sbuf *out)
{
    typedef struct {
        size_t off, a, b; /* the expression's span */
        char head[TMPL_SHOWN_MAX];
    } column;
    column cols[TMPL_TABLE_COLS];
    size_t ncol = 0;
    char label[TMPL_SHOWN_MAX] = "", caption[1024] = "";
    int have_label = 0;
    /* pass 1: the columns, label and caption; rows kept as spans */
    typedef struct {
        size_t off, a, b, split;
        int sweep;
    } rowspec;
    rowspec rs[256];
    size_t nrs = 0;
    const char *t = e->text;
    size_t i = a;
    int st = RFBI_OK;
    while (i < b && st == RFBI_OK) {
        size_t j = i;
        while (j < b && t[j] != '\n')
            j++;
        size_t s = i;
        while (s < j && isspace((unsigned char)t[s]))
            s++;
        size_t w = s;
        while (w < j && !isspace((unsigned char)t[w]))
            w++;
        size_t r = w;
        while (r < j && isspace((unsigned char)t[r]))
            r++;
        size_t end = j;
        while (end > r && isspace((unsigned char)t[end - 1]))
            end--;
        size_t split = 0;
        for (size_t x = r; x + 1 < end; x++)
            if (t[x] == ':' && t[x + 1] == ':') {
                split = x;
                break;
            }
        const size_t wl = w - s;
        if (wl == 0) {
            /* blank line */
        } else if (wl == 7 && !strncmp(t + s, "caption", 7)) {
            snprintf(caption, sizeof caption, "%.*s", (int)(end - r), t + r);
        } else if (wl == 5 && !strncmp(t + s, "label", 5)) {
            snprintf(label, sizeof label, "%.*s", (int)(end - r), t + r);
            have_label = 1;
        } else if (wl == 3 && !strncmp(t + s, "col", 3)) {
            if (!split)
                st = fail(e, RFBI_EFORMAT, s, "a column is `col HEADER :: EXPRESSION`");
            else if (ncol == TMPL_TABLE_COLS)
                st = fail(e, RFBI_EINVAL, s, "more than %d columns", TMPL_TABLE_COLS);
            else {
                size_t he = split;
                while (he > r && isspace((unsigned char)t[he - 1]))
                    he--;
                snprintf(cols[ncol].head, sizeof cols[ncol].head, "%.*s", (int)(he - r), t + r);
                cols[ncol].off = s;
                cols[ncol].a = split + 2;
                cols[ncol].b = end;
                ncol++;
            }
        } else if ((wl == 3 && !strncmp(t + s, "row", 3)) ||
                   (wl == 4 && !strncmp(t + s, "rows", 4))) {
            if (!split)
                st = fail(e, RFBI_EFORMAT, s, "a row is `row LABEL :: KEYS`");
            else if (nrs == 256)
                st = fail(e, RFBI_EINVAL, s, "more than 256 row lines");
            else
                rs[nrs++] = (rowspec){s, r, end, split, wl == 4};
        } else {
            st = fail(e, RFBI_EFORMAT, s, "a table line starts with row, rows, col, label or "
                                          "caption, not '%.*s'", (int)wl, t + s);
        }
        i = j + 1;
    }
    if (st == RFBI_OK && (!ncol || !nrs || !have_label))
        st = fail(e, RFBI_EFORMAT, a, "a table needs a label line, rows and columns");
    if (st != RFBI_OK)
        return st;
    /* the header */
    sbuf_printf(out, "| %s |", label);
    for (size_t c = 0; c < ncol; c++)
        sbuf_printf(out, " %s |", cols[c].head);
    sbuf_puts(out, "\n|:--|");
    for (size_t c = 0; c < ncol; c++)
        sbuf_puts(out, "--:|");
    sbuf_puts(out, "\n");
    char savectx[TMPL_KEYS_MAX], saveshow[TMPL_KEYS_MAX];
    memcpy(savectx, e->ctx, sizeof savectx);
    memcpy(saveshow, e->ctxshow, sizeof saveshow);
    char(*vals)[32] = malloc(TMPL_SWEEP_MAX * sizeof *vals);
    if (!vals)
        st = RFBI_ENOMEM;
    for (size_t r = 0; r < nrs && st == RFBI_OK; r++) {
        /* the row keys: lex the part after "::" */
        char keys[TMPL_KEYS_MAX] = "", rowlabel[TMPL_SHOWN_MAX] = "";
        st = lex(e, rs[r].split + 2, rs[r].b);
        while (st == RFBI_OK && (peek(e)->t == T_KV || peek(e)->t == T_SET)) {
            st = add_keys(e, peek(e), keys, sizeof keys);
            e->pos++;
        }
        if (st == RFBI_OK && peek(e)->t != T_END)
            st = fail(e, RFBI_EFORMAT, peek(e)->off, "row keys are KEY=VALUE and @set only");
        size_t npts = 1;
        char key[TMPL_NAME_MAX] = "", fmt[32] = "";
        if (st == RFBI_OK && rs[r].sweep) {
            /* rows KEY=RANGE [| FORMAT] :: KEYS */
            st = lex(e, rs[r].a, rs[r].split);
            if (st == RFBI_OK && peek(e)->t != T_KV)
                st = fail(e, RFBI_EFORMAT, rs[r].a, "rows needs KEY=RANGE");
            if (st == RFBI_OK)
                st = sweep_points(e, peek(e), key, sizeof key, vals, TMPL_SWEEP_MAX, &npts);
            e->pos++;
            if (st == RFBI_OK && peek(e)->t == T_PIPE) {
                e->pos++;
                tok_text(peek(e), fmt, sizeof fmt);
                if (peek(e)->t != T_FMT || !fmt_ok(fmt))
                    st = fail(e, RFBI_EFORMAT, peek(e)->off, "bad row format");
                e->pos++;
            }
        } else if (st == RFBI_OK) {
            size_t le = rs[r].split;
            while (le > rs[r].a && isspace((unsigned char)t[le - 1]))
                le--;
            snprintf(rowlabel, sizeof rowlabel, "%.*s", (int)(le - rs[r].a), t + rs[r].a);
        }
        for (size_t p = 0; p < npts && st == RFBI_OK; p++) {
            if (rs[r].sweep) {
                snprintf(e->ctx, sizeof e->ctx, "%s %s %s=%s", savectx, keys, key, vals[p]);
                snprintf(e->ctxshow, sizeof e->ctxshow, "%s %s %s=%s", saveshow, keys, key,
                         vals[p]);
                fmt_number(strtod(vals[p], NULL), fmt[0] ? fmt : NULL, rowlabel, sizeof rowlabel);
            } else {
                snprintf(e->ctx, sizeof e->ctx, "%s %s", savectx, keys);
                snprintf(e->ctxshow, sizeof e->ctxshow, "%s %s", saveshow, keys);
            }
            sbuf_printf(out, "| %s |", rowlabel);
            for (size_t c = 0; c < ncol && st == RFBI_OK; c++) {
                char cell[TMPL_SHOWN_MAX];
                st = lex(e, cols[c].a, cols[c].b);
                val v;
                if (st == RFBI_OK)
                    st = parse_expr(e, &v);
                if (st == RFBI_OK)
                    st = apply_filters(e, &v, cell, sizeof cell);
                if (st == RFBI_OK)
                    sbuf_printf(out, " %s |", cell);
            }
            sbuf_puts(out, "\n");
        }
    }
    free(vals);
    memcpy(e->ctx, savectx, sizeof savectx);
    memcpy(e->ctxshow, saveshow, sizeof saveshow);
    if (st == RFBI_OK && caption[0])
        sbuf_printf(out, "\nTable: %s", caption);
    return st;
}

/* The keys of command c with key j left out ("" when c has no key j). */
static void command_mask(const char *c, size_t j, char *out, size_t size, char *key, char *value)
{
    out[0] = key[0] = value[0] = '\0';
    char copy[TMPL_KEYS_MAX + 32];
    snprintf(copy, sizeof copy, "%s", c);
    size_t i = 0, o = 0;
    int found = 0;
    for (char *t = strtok(copy, " "); t; t = strtok(NULL, " "), i++) {
        const int kv = strchr(t, '=') != NULL;
        if (kv && i == j + 2) { /* "rfbi CMD" first */
            const size_t kl = strcspn(t, "=");
            snprintf(key, TMPL_NAME_MAX, "%.*s", (int)kl, t);
            snprintf(value, 64, "%s", t + kl + 1);
            snprintf(out + o, size - o, "%s%.*s=*", o ? " " : "", (int)kl, t);
            found = 1;
        } else {
            snprintf(out + o, size - o, "%s%s", o ? " " : "", t);
        }
        o = strlen(out);
    }
    if (!found)
        out[0] = '\0';
}

/* The commands behind every value so far, numbered, each with the template
   lines that use it; commands that differ in one key only are one line, the
   key's values listed (KEY={v1,v2,...}).  A div the Lua filter sets in two
   columns. */
static int form_provenance(ev *e, sbuf *out)
{
    sbuf_puts(out, "::: {.rfbi-provenance}\n");
    char *done = calloc(e->ncmds + 1, 1);
    size_t *grp = malloc((e->ncmds + 1) * sizeof *grp);
    char (*sig)[TMPL_KEYS_MAX + 32] = malloc(2 * sizeof *sig);
    if (!done || !grp || !sig) {
        free(done);
        free(grp);
        free(sig);
        return RFBI_ENOMEM;
    }
    size_t num = 0;
    for (size_t i = 0; i < e->ncmds; i++) {
        if (done[i])
            continue;
        /* the key whose values, varied, gather most later commands */
        size_t best_j = 0, best_n = 1;
        for (size_t j = 0; j < 64; j++) {
            char key[TMPL_NAME_MAX], value[64];
            command_mask(e->cmds[i].cmd, j, sig[0], sizeof sig[0], key, value);
            if (!sig[0][0])
                break;
            size_t n = 1;
            for (size_t k = i + 1; k < e->ncmds; k++) {
                char k2[TMPL_NAME_MAX], v2[64];
                if (done[k])
                    continue;
                command_mask(e->cmds[k].cmd, j, sig[1], sizeof sig[1], k2, v2);
                n += sig[1][0] && !strcmp(sig[0], sig[1]);
            }
            if (n > best_n) {
                best_n = n;
                best_j = j;
            }
        }
        size_t ng = 0;
        grp[ng++] = i;
        done[i] = 1;
        char key[TMPL_NAME_MAX] = "", value[64];
        if (best_n > 1) {
            command_mask(e->cmds[i].cmd, best_j, sig[0], sizeof sig[0], key, value);
            for (size_t k = i + 1; k < e->ncmds; k++) {
                char k2[TMPL_NAME_MAX], v2[64];
                if (done[k])
                    continue;
                command_mask(e->cmds[k].cmd, best_j, sig[1], sizeof sig[1], k2, v2);
                if (sig[1][0] && !strcmp(sig[0], sig[1])) {
                    grp[ng++] = k;
                    done[k] = 1;
                }
            }
        }
        sbuf_printf(out, "%zu. `", ++num);
        if (ng == 1) {
            sbuf_puts(out, e->cmds[i].cmd);
        } else {
            /* the masked command with the values listed in place of '*' */
            const char *star = strstr(sig[0], "=*");
            sbuf_append(out, sig[0], (size_t)(star - sig[0]) + 1);
            sbuf_puts(out, "{");
            for (size_t g = 0; g < ng; g++) {
                char k2[TMPL_NAME_MAX], v2[64];
                command_mask(e->cmds[grp[g]].cmd, best_j, sig[1], sizeof sig[1], k2, v2);
                sbuf_printf(out, "%s%s", g ? "," : "", v2);
            }
            sbuf_puts(out, "}");
            sbuf_puts(out, star + 2);
        }
        sbuf_puts(out, "` (");
        /* the lines of the group, each once, ascending */
        size_t last = 0;
        for (;;) {
            size_t next = (size_t)-1;
            for (size_t g = 0; g < ng; g++) {
                const char *l = e->cmds[grp[g]].lines;
                while (*l) {
                    char *end;
                    const size_t v = strtoul(l, &end, 10);
                    if (end == l)
                        break;
                    if (v > last && v < next)
                        next = v;
                    l = end;
                    while (*l == ',' || *l == ' ')
                        l++;
                }
            }
            if (next == (size_t)-1)
                break;
            sbuf_printf(out, "%s%zu", last ? ", " : "", next);
            last = next;
        }
        sbuf_puts(out, ")\n");
    }
    sbuf_puts(out, ":::");
    free(done);
    free(grp);
    free(sig);
    return sbuf_status(out);
}

/* One placeholder, text [a, b) between the braces. */
static int placeholder(ev *e, size_t a, size_t b, sbuf *out)
{
    size_t line, col;
    line_col(e, a, &line, &col);
    e->line = line;
    size_t s = a;
    while (s < b && isspace((unsigned char)e->text[s]))
        s++;
    if (s < b && e->text[s] == '#')
        return RFBI_OK;
    if (b - s >= 5 && !strncmp(e->text + s, "table", 5) &&
        (s + 5 == b || isspace((unsigned char)e->text[s + 5])))
        return form_table(e, s + 5, b, out);
    int st = lex(e, a, b);
    if (st != RFBI_OK)
        return st;
    const tok *k = peek(e);
    if (k->t == T_END)
        return fail(e, RFBI_EFORMAT, a, "empty placeholder");
    if (is_word(k, "let") || is_word(k, "keys") || is_word(k, "verdict") ||
        is_word(k, "criterion") || is_word(k, "figure") || is_word(k, "provenance")) {
        char w[16];
        tok_text(k, w, sizeof w);
        e->pos++;
        if (!strcmp(w, "let"))
            return form_let(e);
        if (!strcmp(w, "keys"))
            return form_keys(e);
        if (!strcmp(w, "verdict") || !strcmp(w, "criterion"))
            return form_verdict(e, w[0] == 'v', out);
        if (!strcmp(w, "figure"))
            return form_figure(e, out);
        return form_provenance(e, out);
    }
    return form_value(e, out);
}

int tmpl_render(rquery *q, const char *text, const char *name, const figdef_file *figs,
                size_t nfigs, const char *figdir, sbuf *out, char *err, size_t errlen)
{
    if (!q || !text || !name || !out || !err || !errlen)
        return RFBI_EINVAL;
    ev e;
    memset(&e, 0, sizeof e);
    e.q = q;
    e.text = text;
    e.name = name;
    e.figs = figs;
    e.nfigs = nfigs;
    e.figdir = figdir ? figdir : "figures";
    e.err = err;
    e.errlen = errlen;
    err[0] = '\0';
    int st = RFBI_OK;
    size_t i = 0;
    while (st == RFBI_OK && text[i]) {
        const char *open = strstr(text + i, "{{");
        if (!open) {
            sbuf_puts(out, text + i);
            break;
        }
        sbuf_append(out, text + i, (size_t)(open - (text + i)));
        const size_t a = (size_t)(open - text) + 2;
        /* the closing braces outside $math$ (a table's labels may hold TeX,
           whose braces close in pairs) */
        const char *close = NULL, *again = NULL;
        int math = 0;
        for (const char *s = text + a; *s && !close; s++) {
            if (*s == '$')
                math = !math;
            else if (!math && s[0] == '}' && s[1] == '}')
                close = s;
            else if (!math && !again && s[0] == '{' && s[1] == '{')
                again = s;
        }
        if (!close || (again && again < close)) {
            st = fail(&e, RFBI_EFORMAT, a - 2, "unterminated placeholder (no '}}')");
            break;
        }
        const size_t b = (size_t)(close - text);
        const size_t before = out->len;
        st = placeholder(&e, a, b, out);
        i = b + 2;
        /* a placeholder that renders nothing on a line of its own takes
           its line with it (definitions and comments leave no blank line) */
        const size_t ls = a - 2;
        if (st == RFBI_OK && out->len == before && (ls == 0 || text[ls - 1] == '\n') &&
            text[i] == '\n')
            i++;
    }
    if (st == RFBI_OK)
        st = sbuf_status(out);
    if (st != RFBI_OK && !err[0])
        snprintf(err, errlen, "%s: %s", name, rfbi_strerror(st));
    free(e.toks);
    free(e.vars);
    for (size_t k = 0; k < e.nsets; k++)
        free(e.sets[k].keys);
    free(e.sets);
    for (size_t k = 0; k < e.ncmds; k++)
        free(e.cmds[k].cmd);
    free(e.cmds);
    return st;
}

/* ---- captions -------------------------------------------------------------- */

int tmpl_caption(const char *s, sbuf *sb)
{
    static const struct {
        const char *utf8, *tex;
    } greek[] = {{"\xcf\x83", "\\sigma"}, {"\xce\xbe", "\\xi"},    {"\xce\xa6", "\\Phi"},
                 {"\xce\xbc", "\\mu"},    {"\xcf\x89", "\\omega"}, {"\xce\xb1", "\\alpha"},
                 {"\xe2\x80\xb2", "'"}};
    const char *p = s;
    while (*p) {
        if (*p == ' ') {
            sbuf_append(sb, p++, 1);
            continue;
        }
        const char *q = p;
        while (*q && *q != ' ')
            q++;
        /* trailing punctuation stays outside the math; a ')' only when it
           closes nothing inside the token */
        const char *end = q;
        for (;;) {
            if (end > p && strchr(",.;:", end[-1])) {
                end--;
                continue;
            }
            if (end > p && end[-1] == ')') {
                int depth = 0;
                for (const char *t = p; t < end - 1; t++)
                    depth += (*t == '(') - (*t == ')');
                if (depth <= 0) {
                    end--;
                    continue;
                }
            }
            break;
        }
        int mathy = 0;
        for (const char *t = p; t < end; t++)
            if (*t == '_' || *t == '^' || (unsigned char)*t == 0xcf || (unsigned char)*t == 0xce)
                mathy = 1;
        if (!mathy) {
            sbuf_append(sb, p, (size_t)(q - p));
            p = q;
            continue;
        }
        /* a leading '(' stays outside too */
        const char *start = p;
        while (start < end && *start == '(') {
            int depth = 0;
            for (const char *t = start; t < end; t++)
                depth += (*t == '(') - (*t == ')');
            if (depth <= 0)
                break;
            start++;
        }
        sbuf_append(sb, p, (size_t)(start - p));
        sbuf_puts(sb, "$");
        for (const char *t = start; t < end;) {
            int done = 0;
            for (size_t k = 0; k < sizeof greek / sizeof greek[0] && !done; k++) {
                const size_t l = strlen(greek[k].utf8);
                if (!strncmp(t, greek[k].utf8, l)) {
                    sbuf_puts(sb, greek[k].tex);
                    /* a letter after a command needs a space */
                    if (isalpha((unsigned char)t[l]) && greek[k].tex[0] == '\\')
                        sbuf_puts(sb, " ");
                    t += l;
                    done = 1;
                }
            }
            if (!done)
                sbuf_append(sb, t++, 1);
        }
        sbuf_puts(sb, "$");
        sbuf_append(sb, end, (size_t)(q - end));
        p = q;
    }
    return sbuf_status(sb);
}
