/*
 * fuzzutil.h — for the libFuzzer harnesses of tests/fuzz/: the input as a
 * file that the readers open by path (an anonymous memfd, /proc/self/fd/N),
 * and as a NUL-terminated string; the template harnesses' query engine and
 * the templates they skip.
 */
#ifndef RFBI_FUZZUTIL_H
#define RFBI_FUZZUTIL_H

#define _GNU_SOURCE
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/mman.h>
#include <unistd.h>

#include "core/errors.h"
#include "report/rquery.h"

/* data[0..n) as a file; *fd is the caller's to close. */
static inline const char *fuzz_file(const uint8_t *data, size_t n, int *fd)
{
    static char path[64];
    *fd = memfd_create("rfbi-fuzz", 0);
    if (*fd < 0)
        abort();
    if (n && write(*fd, data, n) != (ssize_t)n)
        abort();
    snprintf(path, sizeof path, "/proc/self/fd/%d", *fd);
    return path;
}

/* data[0..n) as a string (the caller frees it). */
static inline char *fuzz_string(const uint8_t *data, size_t n)
{
    char *s = malloc(n + 1);
    if (!s)
        abort();
    memcpy(s, data, n);
    s[n] = '\0';
    return s;
}

/* The query engine of the template harnesses (fuzz_tmpl, fuzz_tmplrange,
   fuzz_number): rfbi's, with no figures and no cache, made once. */
static inline rquery *fuzz_rquery(void)
{
    static rquery *q;
    if (!q) {
        const rquery_opts o = {NULL, NULL, NULL, 0, 1};
        if (rquery_alloc(&o, &q) != RFBI_OK)
            abort();
    }
    return q;
}

/* 1 when template text t would start a Monte Carlo, read a record, build a
   tall building or run the quadrature: slow, not wrong, and the readers of
   those inputs have harnesses of their own, so the template harnesses skip
   it. */
static inline int fuzz_tmpl_slow(const char *t)
{
    return strstr(t, "mc") || strstr(t, "rec") || strstr(t, "N=") || strstr(t, "quadrature");
}

#endif
