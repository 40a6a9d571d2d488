/*
 * qcache.c — the keyed result cache; see qcache.h.  An open-addressing hash
 * table (FNV-1a 64, linear probing, grown at half load) in memory, and one
 * file per entry in the optional folder.
 */
#include "core/qcache.h"
#include "core/errors.h"
#include "core/sbuf.h"

#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#define QCACHE_FILE_MAX (1u << 20) /* a persisted entry larger than this is ignored */

typedef struct {
    char *key;   /* NULL: empty slot */
    uint64_t h;
    double *v;
    size_t n;
} slot;

struct qcache {
    slot *s;
    size_t cap, used;
    size_t hits, misses;
    char *dir;         /* NULL: memory only */
    char build[17];    /* hex of the executable's hash */
};

uint64_t qcache_hash(uint64_t h, const void *p, size_t n)
{
    const unsigned char *b = p;
    for (size_t i = 0; i < n; i++) {
        h ^= b[i];
        h *= 1099511628211ULL;
    }
    return h;
}

static int build_id(char *out)
{
    FILE *fp = fopen("/proc/self/exe", "rb");
    if (!fp)
        return RFBI_EIO;
    unsigned char buf[65536];
    uint64_t h = QCACHE_FNV_INIT;
    size_t n;
    while ((n = fread(buf, 1, sizeof buf, fp)) > 0)
        h = qcache_hash(h, buf, n);
    const int bad = ferror(fp);
    fclose(fp);
    if (bad)
        return RFBI_EIO;
    snprintf(out, 17, "%016llx", (unsigned long long)h);
    return RFBI_OK;
}

int qcache_alloc(const char *dir, qcache **out)
{
    *out = NULL;
    qcache *c = calloc(1, sizeof *c);
    if (!c)
        return RFBI_ENOMEM;
    c->cap = 256;
    c->s = calloc(c->cap, sizeof *c->s);
    int st = c->s ? RFBI_OK : RFBI_ENOMEM;
    if (st == RFBI_OK && dir) {
        c->dir = malloc(strlen(dir) + 1);
        if (!c->dir)
            st = RFBI_ENOMEM;
        else
            strcpy(c->dir, dir);
        if (st == RFBI_OK && mkdir(dir, 0777) != 0 && errno != EEXIST)
            st = RFBI_EIO;
        if (st == RFBI_OK)
            st = build_id(c->build);
    }
    if (st != RFBI_OK) {
        qcache_free(c);
        return st;
    }
    *out = c;
    return RFBI_OK;
}

void qcache_free(qcache *c)
{
    if (!c)
        return;
    for (size_t i = 0; c->s && i < c->cap; i++) {
        free(c->s[i].key);
        free(c->s[i].v);
    }
    free(c->s);
    free(c->dir);
    free(c);
}

static slot *find(const qcache *c, const char *key, uint64_t h)
{
    size_t i = (size_t)h & (c->cap - 1);
    while (c->s[i].key) {
        if (c->s[i].h == h && strcmp(c->s[i].key, key) == 0)
            return &c->s[i];
        i = (i + 1) & (c->cap - 1);
    }
    return &c->s[i];
}

static int grow(qcache *c)
{
    slot *old = c->s;
    const size_t oldcap = c->cap;
    slot *ns = calloc(2 * oldcap, sizeof *ns);
    if (!ns)
        return RFBI_ENOMEM;
    c->s = ns;
    c->cap = 2 * oldcap;
    for (size_t i = 0; i < oldcap; i++)
        if (old[i].key)
            *find(c, old[i].key, old[i].h) = old[i];
    free(old);
    return RFBI_OK;
}

/* Store in memory only. */
static int mem_put(qcache *c, const char *key, uint64_t h, const double *v, size_t n)
{
    if (2 * (c->used + 1) > c->cap && grow(c) != RFBI_OK)
        return RFBI_ENOMEM;
    slot *s = find(c, key, h);
    double *nv = malloc((n ? n : 1) * sizeof *nv);
    if (!nv)
        return RFBI_ENOMEM;
    if (n)
        memcpy(nv, v, n * sizeof *nv);
    if (!s->key) {
        s->key = malloc(strlen(key) + 1);
        if (!s->key) {
            free(nv);
            return RFBI_ENOMEM;
        }
        strcpy(s->key, key);
        s->h = h;
        c->used++;
    }
    free(s->v);
    s->v = nv;
    s->n = n;
    return RFBI_OK;
}

static void file_name(const qcache *c, const char *key, char *path, size_t size)
{
    uint64_t h = qcache_hash(QCACHE_FNV_INIT, c->build, strlen(c->build));
    h = qcache_hash(h, key, strlen(key));
    snprintf(path, size, "%s/%016llx.q", c->dir, (unsigned long long)h);
}

/* A persisted entry: "BUILD KEY\n" then "n v1 v2 ...\n".  Anything else,
   another build's entry or a hash collision is a miss. */
static int file_get(qcache *c, const char *key, uint64_t h)
{
    char path[4096];
    file_name(c, key, path, sizeof path);
    FILE *fp = fopen(path, "rb");
    if (!fp)
        return 0;
    char *text = malloc(QCACHE_FILE_MAX + 1);
    size_t len = text ? fread(text, 1, QCACHE_FILE_MAX, fp) : 0;
    fclose(fp);
    if (!text)
        return 0;
    text[len] = '\0';
    const size_t bl = strlen(c->build), kl = strlen(key);
    int ok = len > bl + kl + 2 && strncmp(text, c->build, bl) == 0 && text[bl] == ' ' &&
             strncmp(text + bl + 1, key, kl) == 0 && text[bl + 1 + kl] == '\n';
    double *v = NULL;
    size_t n = 0;
    if (ok) {
        char *p = text + bl + kl + 2, *end;
        const unsigned long long cnt = strtoull(p, &end, 10);
        ok = end != p && cnt < QCACHE_FILE_MAX / 2;
        n = ok ? (size_t)cnt : 0;
        v = ok ? malloc((n ? n : 1) * sizeof *v) : NULL;
        ok = ok && v;
        for (size_t i = 0; ok && i < n; i++) {
            p = end;
            v[i] = strtod(p, &end);
            ok = end != p;
        }
        ok = ok && *end == '\n';
    }
    if (ok)
        ok = mem_put(c, key, h, v, n) == RFBI_OK;
    free(v);
    free(text);
    return ok;
}

static int file_put(const qcache *c, const char *key, const double *v, size_t n)
{
    char path[4096], tmp[4200];
    file_name(c, key, path, sizeof path);
    snprintf(tmp, sizeof tmp, "%s.%ld.tmp", path, (long)getpid());
    sbuf sb;
    sbuf_init(&sb);
    sbuf_printf(&sb, "%s %s\n%zu", c->build, key, n);
    for (size_t i = 0; i < n; i++) {
        sbuf_puts(&sb, " ");
        sbuf_double(&sb, v[i]);
    }
    sbuf_puts(&sb, "\n");
    int st = sbuf_status(&sb);
    FILE *fp = st == RFBI_OK ? fopen(tmp, "wb") : NULL;
    if (st == RFBI_OK && !fp)
        st = RFBI_EIO;
    if (fp) {
        int ok = fwrite(sbuf_text(&sb), 1, sb.len, fp) == sb.len;
        ok = fclose(fp) == 0 && ok;
        if (!ok || rename(tmp, path) != 0) {
            remove(tmp);
            st = RFBI_EIO;
        }
    }
    sbuf_free(&sb);
    return st;
}

const double *qcache_get(qcache *c, const char *key, size_t *n)
{
    const uint64_t h = qcache_hash(QCACHE_FNV_INIT, key, strlen(key));
    slot *s = find(c, key, h);
    if (!s->key && c->dir && file_get(c, key, h))
        s = find(c, key, h);
    if (!s->key) {
        c->misses++;
        *n = 0;
        return NULL;
    }
    c->hits++;
    *n = s->n;
    return s->v;
}

int qcache_put(qcache *c, const char *key, const double *v, size_t n)
{
    const uint64_t h = qcache_hash(QCACHE_FNV_INIT, key, strlen(key));
    int st = mem_put(c, key, h, v, n);
    if (st == RFBI_OK && c->dir)
        st = file_put(c, key, v, n);
    return st;
}

void qcache_counts(const qcache *c, size_t *hits, size_t *misses)
{
    *hits = c->hits;
    *misses = c->misses;
}
