/*
 * fuzzutil.h — for the libFuzzer harnesses of tests/fuzz/: the input as a
 * file that the readers open by path (an anonymous memfd, /proc/self/fd/N),
 * and as a NUL-terminated string.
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

#endif
