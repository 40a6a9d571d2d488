/*
 * fuzz_tmplrange.c — the template evaluator (tmpl_render) with its sweeps:
 * the aggregates over KEY=a:b:step and KEY=v1,v2,... and the tables' rows
 * (fuzz_tmpl skips every input with a ':').  The cost is capped: inputs
 * that would start a Monte Carlo, read a record or build a tall building
 * are skipped as fuzz_tmpl skips them, and so is every input whose sweeps
 * could evaluate more than MAX_POINTS (2000) points in all, counted
 * conservatively here: each placeholder (found as tmpl_render finds them)
 * costs the product of the points of every range or list in it, whether
 * nested or not, and the placeholders' costs add up; or more than MAX_WORK
 * sigma evaluations, the points times the queries (a PSD scan or a peak
 * factor counting as 5 or 10 of them, a mu as a solve of 6): a sweep of
 * 1901 points of sigma y5 mu=0.05 takes 56 s under ASan, past the 20 s
 * timeout of run.sh.  The invariant: no crash, a failure always has a
 * message, and a success prints no "nan" or "inf": every number a sweep
 * gives reaches the page finite.  Inputs whose letters hold "nan" or
 * "inf" themselves are skipped, so that no text of the template can spell
 * one.
 */
#include "fuzzutil.h"
#include "core/errors.h"
#include "report/rquery.h"
#include "report/tmpl.h"

#include <ctype.h>
#include <math.h>
#include <strings.h>

#define MAX_POINTS 2000.0 /* a template's sweep points in all */
#define MAX_WORK 1500.0   /* its sigma evaluations, about 8 s under ASan */

/* The points of the KEY=VALUE value [v, e): a range a:b:step (read as
   tmpl_sweep_points reads it, but any tail accepted, and rounded up) or a
   list; 1 for anything else. */
static double value_points(const char *v, const char *e)
{
    char buf[256];
    const size_t l = (size_t)(e - v) < sizeof buf ? (size_t)(e - v) : sizeof buf - 1;
    memcpy(buf, v, l);
    buf[l] = '\0';
    if (strchr(buf, ':')) {
        char *p, *q, *r;
        const double a = strtod(buf, &p);
        if (p == buf || *p != ':')
            return 1.0;
        const double b = strtod(p + 1, &q);
        if (q == p + 1 || *q != ':')
            return 1.0;
        const double s = strtod(q + 1, &r);
        if (r == q + 1 || !(s > 0.0) || !(b >= a))
            return 1.0;
        const double n = (b - a) / s + 2.0;
        return isfinite(n) ? n : INFINITY;
    }
    double n = 1.0;
    for (const char *c = buf; *c; c++)
        n += *c == ',';
    return n;
}

/* A query's cost in plain sigma evaluations (about 5 ms each under ASan):
   the PSD scans, the peak factors' spectral moments; 0 for a name that is
   no function. */
static double call_weight(const char *name, size_t l)
{
    char nm[32];
    if (l >= sizeof nm)
        return 0.0;
    memcpy(nm, name, l);
    nm[l] = '\0';
    if (!rquery_find(nm))
        return 0.0;
    if (!strcmp(nm, "psd_fpeak") || !strcmp(nm, "psd_peak"))
        return 5.0;
    if (!strcmp(nm, "epeak") || !strcmp(nm, "pfactor"))
        return 10.0;
    return 1.0;
}

/* Of [a, b): *points, the points of every range or list in it multiplied
   (each KEY=VALUE as tmpl_lex cuts it: the value ends at a space, ')',
   '|', or a ',' before a space); *calls, its queries' weights added. */
static void span_cost(const char *t, size_t a, size_t b, double *points, double *calls)
{
    *points = 1.0;
    *calls = 0.0;
    for (size_t i = a; i < b;) {
        if (!(isalpha((unsigned char)t[i]) || t[i] == '_') ||
            (i > a && (isalnum((unsigned char)t[i - 1]) || t[i - 1] == '_'))) {
            i++;
            continue;
        }
        size_t j = i;
        while (j < b && (isalnum((unsigned char)t[j]) || t[j] == '_'))
            j++;
        if (j < b && t[j] == '=' && !(j + 1 < b && t[j + 1] == '=')) {
            size_t k = ++j;
            while (k < b && !isspace((unsigned char)t[k]) && t[k] != ')' && t[k] != '|' &&
                   !(t[k] == ',' && (k + 1 >= b || isspace((unsigned char)t[k + 1]))))
                k++;
            *points *= value_points(t + j, t + k);
            j = k;
        } else {
            *calls += call_weight(t + i, j - i);
        }
        i = j;
    }
}

/* The points (*points) and the work (*work, in plain sigma evaluations) of
   the whole template: its placeholders' added, each found as tmpl_render
   finds it (the closing braces outside $math$; an unclosed one, an error,
   costs nothing), each placeholder's work its points times its queries'
   weights, and six times that when a mu (a solve of Eq. 7 for each sigma)
   appears anywhere in the template. */
static void template_cost(const char *t, double *points, double *work)
{
    *points = 0.0;
    *work = 0.0;
    for (const char *open = strstr(t, "{{"); open; open = strstr(open, "{{")) {
        const char *s = open + 2, *close = NULL;
        int math = 0;
        for (; *s && !close; s++) {
            if (*s == '$')
                math = !math;
            else if (!math && s[0] == '}' && s[1] == '}')
                close = s;
        }
        if (!close)
            break;
        double p, c;
        span_cost(t, (size_t)(open + 2 - t), (size_t)(close - t), &p, &c);
        *points += p;
        *work += p * (c > 1.0 ? c : 1.0);
        open = close + 2;
    }
    if (strstr(t, "mu"))
        *work *= 6.0;
}

/* 1 if the letters of s, read as one word, hold nan or inf (any case) */
static int spells_nonfinite(const char *s)
{
    char w[4] = "   "; /* the last three letters */
    for (; *s; s++) {
        if (!isalpha((unsigned char)*s))
            continue;
        w[0] = w[1];
        w[1] = w[2];
        w[2] = (char)tolower((unsigned char)*s);
        if (!strcmp(w, "nan") || !strcmp(w, "inf"))
            return 1;
    }
    return 0;
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t n)
{
    rquery *q = fuzz_rquery();
    if (n > 4096)
        return 0;
    char *t = fuzz_string(data, n);
    double points = INFINITY, work = INFINITY;
    if (!fuzz_tmpl_slow(t) && !spells_nonfinite(t))
        template_cost(t, &points, &work);
    if (!(points <= MAX_POINTS) || !(work <= MAX_WORK)) {
        free(t);
        return 0;
    }
    sbuf out;
    sbuf_init(&out);
    char err[1024] = "";
    const int st = tmpl_render(q, t, "fuzz", NULL, 0, "figures", &out, err, sizeof err);
    if (st != RFBI_OK && !err[0]) {
        fprintf(stderr, "fuzz_tmplrange: a failure (%d) without a message\n", st);
        abort();
    }
    if (st == RFBI_OK) {
        /* every run of letters of the page: none is nan, inf or infinity */
        const char *s = sbuf_text(&out);
        for (size_t i = 0; s[i];) {
            if (!isalpha((unsigned char)s[i])) {
                i++;
                continue;
            }
            size_t j = i;
            while (isalpha((unsigned char)s[j]))
                j++;
            if ((j - i == 3 && (!strncasecmp(s + i, "nan", 3) || !strncasecmp(s + i, "inf", 3))) ||
                (j - i == 8 && !strncasecmp(s + i, "infinity", 8))) {
                fprintf(stderr, "fuzz_tmplrange: a non-finite number on the page:\n%s\n", s);
                abort();
            }
            i = j;
        }
    }
    sbuf_free(&out);
    free(t);
    return 0;
}
