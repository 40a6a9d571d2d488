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
    char buf[4096];
    for (int h = 1; h <= 4; h++) {
        if (!fgets(buf, sizeof buf, fp)) {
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
    if (p && q) {
        p = strchr(p, '=');
        q = strchr(q, '=');
        if (p && q) {
            npts = strtol(p + 1, NULL, 10);
            d = strtod(q + 1, NULL);
        }
    }
    if (npts <= 0 || !(d > 0.0) || !isfinite(d)) {
        snprintf(err, errlen, "the fourth header line is not 'NPTS= n, DT= dt SEC'");
        return RFBI_EFORMAT;
    }
    size_t cap = 0;
    *n = 0;
    while (fgets(buf, sizeof buf, fp)) {
        (*line)++;
        char *s = buf;
        double v;
        int got;
        while ((got = next_number(&s, 0, &v, err, errlen)) > 0) {
            if ((long)*n >= npts) {
                snprintf(err, errlen, "more values than NPTS = %ld", npts);
                return RFBI_EFORMAT;
            }
            if (push(acc, n, &cap, v * to_si) != RFBI_OK)
                return RFBI_ENOMEM;
        }
        if (got < 0)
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
    char buf[4096];
    size_t cap = 0, tcap = 0, nt = 0, lcap = 0, nl = 0, ncols = 0;
    double *t = NULL, *lines = NULL;
    int st = RFBI_OK;
    *n = 0;
    while (st == RFBI_OK && fgets(buf, sizeof buf, fp)) {
        (*line)++;
        if (buf[0] == '#' || blank(buf))
            continue;
        double v[64], x;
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
        } else if (push(acc, n, &cap, v[column - 1] * to_si) != RFBI_OK ||
                   push(&t, &nt, &tcap, v[0]) != RFBI_OK ||
                   push(&lines, &nl, &lcap, (double)*line) != RFBI_OK) {
            st = RFBI_ENOMEM;
        }
    }
    if (st == RFBI_OK && *n < 2) {
        *line = 0;
        snprintf(err, errlen, "%s", *n ? "a single data line" : "no data");
        st = RFBI_EFORMAT;
    }
    if (st == RFBI_OK) {
        /* a uniform step: every time within 1% of a step of the grid from the
           first time to the last (records print float-rounded times such as
           64.43999 for 64.44) */
        const double step = (t[nt - 1] - t[0]) / (double)(nt - 1);
        for (size_t i = 0; i < nt; i++)
            if (fabs(t[i] - (t[0] + (double)i * step)) > 0.01 * step) {
                *line = (int)lines[i];
                snprintf(err, errlen, "time %.9g is off the uniform step %.9g s (expected %.9g)",
                         t[i], step, t[0] + (double)i * step);
                st = RFBI_EFORMAT;
                break;
            }
        *dt = step;
        *t0 = t[0];
    }
    free(t);
    free(lines);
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

int record_path(const char *dir, const char *name, char *buf, size_t size)
{
    if (!dir || !name || !buf || size == 0)
        return RFBI_EINVAL;
    const int w = strchr(name, '/') ? snprintf(buf, size, "%s", name)
                                    : snprintf(buf, size, "%s/%s", dir, name);
    return (w < 0 || (size_t)w >= size) ? RFBI_EINVAL : RFBI_OK;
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
