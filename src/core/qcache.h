/*
 * qcache.h — a keyed cache of computed results: text key -> vector of
 * doubles.  The key is the canonical text of what was computed (a query
 * kind and config_canonical), so an entry can only be served for the very
 * configuration that made it.  In memory, every key is computed once per
 * process (the report counts hits and misses).  With a folder, entries also
 * persist there as one small text file each (the key on the first line, the
 * values as %.17g on the second, written under a temporary name and renamed),
 * shared by `rfbi figures` and `rfbi report`; a persisted entry is served
 * only when its first line equals the key and the key carries the build id
 * of the program that reads it (a hash of the running executable), so a
 * rebuilt program never reads a value an older one wrote.
 *
 * Not thread-safe: one cache per thread, or the caller serialises.
 */
#ifndef QCACHE_H
#define QCACHE_H

#include <stddef.h>
#include <stdint.h>

typedef struct qcache qcache;

/*
 * A cache in memory; dir non-NULL also persists entries in dir (created when
 * missing).  Errors: RFBI_ENOMEM; RFBI_EIO (dir cannot be created, or the
 * executable cannot be read for the build id).
 */
int qcache_alloc(const char *dir, qcache **out);
/* NULL-safe. */
void qcache_free(qcache *c);

/*
 * The values stored under key, or NULL (a miss).  *n receives their count.
 * The pointer stays valid until qcache_free.  A hit from the folder is also
 * kept in memory.
 */
const double *qcache_get(qcache *c, const char *key, size_t *n);

/* Store n values under key (copied; replaces an entry).  Errors: RFBI_ENOMEM,
   RFBI_EIO (the folder's file could not be written). */
int qcache_put(qcache *c, const char *key, const double *v, size_t n);

/* Counts since qcache_alloc: lookups answered (hits) and not (misses). */
void qcache_counts(const qcache *c, size_t *hits, size_t *misses);

/* FNV-1a 64 of n bytes, continuing from h (start with QCACHE_FNV_INIT). */
#define QCACHE_FNV_INIT 1469598103934665603ULL
uint64_t qcache_hash(uint64_t h, const void *p, size_t n);

#endif
