/*
 * record.c — reading recorded accelerations; see record.h.
 */
#include "nonlinear/record.h"
#include "core/errors.h"

#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

int record_units(const char *name, double *to_si)
{
    if (!name || !to_si)
        return RFBI_EINVAL;
    if (strcmp(name, "g") == 0)
        *to_si = RFBI_G;
    else if (strcmp(name, "m/s2") == 0 || strcmp(name, "m/s^2") == 0)
        *to_si = 1.0;
    else if (strcmp(name, "cm/s2") == 0 || strcmp(name, "cm/s^2") == 0 || strcmp(name, "gal") == 0)
        *to_si = 0.01;
    else
        return RFBI_EINVAL;
    return RFBI_OK;
}

void record_free(record *r)
{
    if (!r)
        return;
    free(r->acc);
    free(r);
}

static int ends_with(const char *s, const char *suffix)
{
    size_t a = strlen(s), b = strlen(suffix);
    return a >= b && strcmp(s + a - b, suffix) == 0;
}

/* Append v to a growing array. */
static int push(double **a, size_t *n, size_t *cap, double v)
{
    if (*n == *cap) {
        size_t c = *cap ? 2 * *cap : 1024;
        double *na = realloc(*a, c * sizeof *na);
        if (!na)
            return RFBI_ENOMEM;
        *a = na;
        *cap = c;
    }
    (*a)[(*n)++] = v;
    return RFBI_OK;
}

/* The next line of fp into buf (without its newline), whole: 1 read, 0 at
   the end of the file, -1 a line longer than RECORD_LINE_MAX characters or
   holding a NUL byte (err says which).  Never splits a line. */
static int read_line(FILE *fp, char *buf, char *err, size_t errlen)
{
    size_t n = 0;
    int c;
    while ((c = getc(fp)) != EOF && c != '\n') {
        if (c == '\0') {
            snprintf(err, errlen, "a NUL byte: a record is text");
            return -1;
        }
        if (n == RECORD_LINE_MAX) {
            snprintf(err, errlen, "a line longer than %d characters (the limit)",
                     RECORD_LINE_MAX);
            return -1;
        }
        buf[n++] = (char)c;
    }
    buf[n] = '\0';
    return c == EOF && n == 0 ? 0 : 1;
}

/* The scaled value v * to_si, refused when it overflows. */
static int scaled(double v, double to_si, double *out, char *err, size_t errlen)
{
    *out = v * to_si;
    if (isfinite(*out) && fabs(*out) <= RECORD_ACC_MAX)
        return 1;
    if (isfinite(*out))
        snprintf(err, errlen,
                 "%g in the record's units is %.3g m/s^2, above the limit of %g m/s^2 (%.0f g; "
                 "no recorded earthquake reaches 5 g: are the units right?)",
                 v, *out, RECORD_ACC_MAX, RECORD_ACC_MAX / RFBI_G);
    else
        snprintf(err, errlen, "%g in the record's units overflows a double in m/s^2", v);
    return 0;
}

static int blank(const char *s)
{
    for (; *s; s++)
        if (!isspace((unsigned char)*s))
            return 0;
    return 1;
}

/* The next number of a line: 1 read into *v, 0 at the end of the line, -1
   not a number (err filled).  need_space: the number must end at a space
   (columns); AT2's fixed-width fields may touch ("-0.00128-0.00364"). */
static int next_number(char **s, int need_space, double *v, char *err, size_t errlen)
{
    while (isspace((unsigned char)**s))
        (*s)++;
    if (!**s)
        return 0;
    char *end;
    errno = 0;
    *v = strtod(*s, &end);
    if (end == *s || errno == ERANGE || !isfinite(*v) ||
        (need_space && *end && !isspace((unsigned char)*end))) {
        size_t len = 0; /* the token alone, never the line's newline */
        while ((*s)[len] && !isspace((unsigned char)(*s)[len]) && len < 20)
            len++;
        snprintf(err, errlen, "'%.*s' is not a number", (int)len, *s);
        return -1;
    }
    *s = end;
    return 1;
}

static int read_at2(FILE *fp, double to_si, double **acc, size_t *n, double *dt, int *line,
                    char *err, size_t errlen)
{
    char buf[RECORD_LINE_MAX + 1];
    for (int h = 1; h <= 4; h++) {
        const int got = read_line(fp, buf, err, errlen);
        if (got < 0) {
            *line = h;
            return RFBI_EFORMAT;
        }
        if (got == 0) {
            *line = h;
            snprintf(err, errlen, "%s: the AT2 header has %d of its 4 lines",
                     h == 1 ? "empty file" : "no data", h - 1);
            return RFBI_EFORMAT;
        }
        (*line)++;
    }
    /* NPTS= n, DT= dt SEC (spacing and case as PEER writes them vary) */
    char *p = strstr(buf, "NPTS");
    char *q = strstr(buf, "DT");
    long npts = -1;
    double d = -1.0;
    const char *np = NULL, *dp = NULL;
    int n_range = 0, d_range = 0;
    if (p && q) {
        p = strchr(p, '=');
        q = strchr(q, '=');
        if (p && q) {
            np = p + 1;
            dp = q + 1;
            while (isspace((unsigned char)*np))
                np++;
            while (isspace((unsigned char)*dp))
                dp++;
            errno = 0;
            npts = strtol(np, NULL, 10);
            n_range = errno == ERANGE;
            errno = 0;
            d = strtod(dp, NULL);
            d_range = errno == ERANGE;
        }
    }
    if (!np || (npts <= 0 && !n_range) || !(d > 0.0) || !isfinite(d)) {
        snprintf(err, errlen, "the fourth header line is not 'NPTS= n, DT= dt SEC'");
        return RFBI_EFORMAT;
    }
    if (n_range || npts > RECORD_POINTS_MAX) {
        size_t len = strspn(np, "+-0123456789");
        snprintf(err, errlen, "NPTS = %.*s: more than %d points (the limit)",
                 (int)(len > 24 ? 24 : len), np, RECORD_POINTS_MAX);
        return RFBI_EFORMAT;
    }
    if (d_range || d < RECORD_DT_MIN || d > RECORD_DT_MAX) {
        size_t len = strcspn(dp, " \t\r\n,");
        snprintf(err, errlen, "DT = %.*s s is outside %g..%g s (the step of an accelerograph)",
                 (int)(len > 24 ? 24 : len), dp, RECORD_DT_MIN, RECORD_DT_MAX);
        return RFBI_EFORMAT;
    }
    size_t cap = 0;
    *n = 0;
    int got_line;
    while ((got_line = read_line(fp, buf, err, errlen)) > 0) {
        (*line)++;
        char *s = buf;
        double v, a;
        int got;
        while ((got = next_number(&s, 0, &v, err, errlen)) > 0) {
            if ((long)*n >= npts) {
                snprintf(err, errlen, "more values than NPTS = %ld", npts);
                return RFBI_EFORMAT;
            }
            if (!scaled(v, to_si, &a, err, errlen))
                return RFBI_EFORMAT;
            if (push(acc, n, &cap, a) != RFBI_OK)
                return RFBI_ENOMEM;
        }
        if (got < 0)
            return RFBI_EFORMAT;
    }
    if (got_line < 0) {
        (*line)++;
        return RFBI_EFORMAT;
    }
    if ((long)*n != npts) {
        *line = 0;
        snprintf(err, errlen, "%zu values but NPTS = %ld", *n, npts);
        return RFBI_EFORMAT;
    }
    *dt = d;
    return RFBI_OK;
}

static int read_columns(FILE *fp, size_t column, double to_si, double **acc, size_t *n,
                        double *dt, double *t0, int *line, char *err, size_t errlen)
{
    char buf[RECORD_LINE_MAX + 1];
    size_t cap = 0, tcap = 0, nt = 0, ncols = 0;
    double *t = NULL;
    int st = RFBI_OK, got_line;
    *n = 0;
    while (st == RFBI_OK && (got_line = read_line(fp, buf, err, errlen)) != 0) {
        (*line)++;
        if (got_line < 0) {
            st = RFBI_EFORMAT;
            break;
        }
        if (buf[0] == '#' || blank(buf))
            continue;
        double v[64], x, a = 0.0;
        size_t k = 0;
        char *s = buf;
        int got;
        while ((got = next_number(&s, 1, &x, err, errlen)) > 0) {
            if (k == 64) {
                snprintf(err, errlen, "more than 64 columns");
                got = -1;
                break;
            }
            v[k++] = x;
        }
        if (got < 0) {
            st = RFBI_EFORMAT;
            break;
        }
        if (ncols == 0)
            ncols = k;
        if (k != ncols) {
            snprintf(err, errlen, "%zu columns where the first data line has %zu", k, ncols);
            st = RFBI_EFORMAT;
        } else if (column > k || k < 2) {
            snprintf(err, errlen, "acceleration column %zu asked for, the file has %zu columns",
                     column, k);
            st = RFBI_EFORMAT;
        } else if (nt > 0 && !(v[0] > t[nt - 1])) {
            snprintf(err, errlen, "time does not increase");
            st = RFBI_EFORMAT;
        } else if (nt >= 2 && fabs((v[0] - t[nt - 1]) - (t[1] - t[0])) > 0.01 * (t[1] - t[0])) {
            /* the step of the first two lines is the record's: a line whose
               own step differs by more than 1 % is the one to blame (times
               are printed rounded, as 64.43999 for 64.44) */
            snprintf(err, errlen, "time %.9g is off the step %.9g s of the first lines", v[0],
                     t[1] - t[0]);
            st = RFBI_EFORMAT;
        } else if (*n == RECORD_POINTS_MAX) {
            snprintf(err, errlen, "more than %d points (the limit)", RECORD_POINTS_MAX);
            st = RFBI_EFORMAT;
        } else if (!scaled(v[column - 1], to_si, &a, err, errlen)) {
            st = RFBI_EFORMAT;
        } else if (push(acc, n, &cap, a) != RFBI_OK || push(&t, &nt, &tcap, v[0]) != RFBI_OK) {
            st = RFBI_ENOMEM;
        }
    }
    if (st == RFBI_OK && *n < 2) {
        *line = 0;
        snprintf(err, errlen, "%s", *n ? "a single data line" : "no data");
        st = RFBI_EFORMAT;
    }
    if (st == RFBI_OK) {
        *dt = (t[nt - 1] - t[0]) / (double)(nt - 1);
        *t0 = t[0];
        if (!(*dt >= RECORD_DT_MIN && *dt <= RECORD_DT_MAX) || !isfinite(*t0) ||
            !isfinite(t[nt - 1])) {
            *line = 0;
            snprintf(err, errlen, "the time step %.9g s is outside %g..%g s (the step of an "
                     "accelerograph)", *dt, RECORD_DT_MIN, RECORD_DT_MAX);
            st = RFBI_EFORMAT;
        }
    }
    free(t);
    return st;
}

int record_read(const char *path, record_format fmt, size_t column, double to_si, record **out,
                int *line, char *err, size_t errlen)
{
    if (!path || !out || !line)
        return RFBI_EINVAL;
    *out = NULL;
    *line = 0;
    if (to_si == 0.0)
        to_si = RFBI_G;
    if (column == 0)
        column = 2;
    if (fmt == RECORD_AUTO)
        fmt = (ends_with(path, ".AT2") || ends_with(path, ".at2")) ? RECORD_AT2 : RECORD_COLUMNS;
    FILE *fp = fopen(path, "r");
    if (!fp) {
        snprintf(err, errlen, "cannot open the record: %s", strerror(errno));
        return RFBI_EIO;
    }
    struct stat sb;
    if (fstat(fileno(fp), &sb) == 0 && S_ISDIR(sb.st_mode)) {
        fclose(fp);
        snprintf(err, errlen, "is a folder, not a record file");
        return RFBI_EIO;
    }
    record *r = calloc(1, sizeof *r);
    if (!r) {
        fclose(fp);
        return RFBI_ENOMEM;
    }
    int st = fmt == RECORD_AT2 ? read_at2(fp, to_si, &r->acc, &r->n, &r->dt, line, err, errlen)
                               : read_columns(fp, column, to_si, &r->acc, &r->n, &r->dt, &r->t0,
                                              line, err, errlen);
    if (st == RFBI_OK && ferror(fp)) {
        snprintf(err, errlen, "cannot read the record");
        st = RFBI_EIO;
    }
    fclose(fp);
    if (st != RFBI_OK) {
        record_free(r);
        return st;
    }
    for (size_t i = 0; i < r->n; i++)
        if (fabs(r->acc[i]) > r->pga) {
            r->pga = fabs(r->acc[i]);
            r->t_pga = r->t0 + (double)i * r->dt;
        }
    *out = r;
    return RFBI_OK;
}

/* the time at which the cumulative intensity e (e[0] = 0, e[i] at i dt) reaches x */
static double crossing_time(const double *e, size_t n, double dt, double x)
{
    size_t i = 1;
    while (i < n - 1 && e[i] < x)
        i++;
    const double de = e[i] - e[i - 1];
    const double f = de > 0.0 ? (x - e[i - 1]) / de : 0.0;
    return ((double)(i - 1) + f) * dt;
}

int record_significant_duration(const record *r, double lo, double hi, double *out)
{
    if (!r || !out || r->n < 2 || !(lo >= 0.0) || !(hi > lo) || !(hi <= 1.0))
        return RFBI_EINVAL;
    double *e = malloc(r->n * sizeof *e);
    if (!e)
        return RFBI_ENOMEM;
    e[0] = 0.0;
    for (size_t i = 1; i < r->n; i++)
        e[i] = e[i - 1] + 0.5 * r->dt * (r->acc[i - 1] * r->acc[i - 1] + r->acc[i] * r->acc[i]);
    const double tot = e[r->n - 1];
    int st = RFBI_OK;
    if (!(tot > 0.0))
        st = RFBI_EINVAL;
    else
        *out = crossing_time(e, r->n, r->dt, hi * tot) - crossing_time(e, r->n, r->dt, lo * tot);
    free(e);
    return st;
}
