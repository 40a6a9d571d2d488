/*
 * sbuf.c — string builder with a sticky error; see sbuf.h.
 */
#include "core/sbuf.h"
#include "core/errors.h"

#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

void sbuf_init(sbuf *sb)
{
    sb->text = NULL;
    sb->len = 0;
    sb->cap = 0;
    sb->status = RFBI_OK;
}

void sbuf_free(sbuf *sb)
{
    if (!sb)
        return;
    free(sb->text);
    sbuf_init(sb);
}

/* Make room for extra more bytes plus the NUL. */
static int sbuf_reserve(sbuf *sb, size_t extra)
{
    if (sb->status != RFBI_OK)
        return sb->status;
    if (extra >= (size_t)-1 / 2 - sb->len) {
        sb->status = RFBI_ENOMEM;
        return sb->status;
    }
    size_t need = sb->len + extra + 1;
    if (need <= sb->cap)
        return RFBI_OK;
    size_t cap = sb->cap ? sb->cap : 256;
    while (cap < need)
        cap *= 2;
    char *t = realloc(sb->text, cap);
    if (!t) {
        sb->status = RFBI_ENOMEM;
        return sb->status;
    }
    sb->text = t;
    sb->cap = cap;
    return RFBI_OK;
}

int sbuf_append(sbuf *sb, const char *s, size_t n)
{
    if (sbuf_reserve(sb, n) != RFBI_OK)
        return sb->status;
    memcpy(sb->text + sb->len, s, n);
    sb->len += n;
    sb->text[sb->len] = '\0';
    return RFBI_OK;
}

int sbuf_puts(sbuf *sb, const char *s)
{
    return sbuf_append(sb, s, strlen(s));
}

int sbuf_printf(sbuf *sb, const char *fmt, ...)
{
    if (sb->status != RFBI_OK)
        return sb->status;
    va_list ap;
    va_start(ap, fmt);
    char small[256];
    int n = vsnprintf(small, sizeof small, fmt, ap);
    va_end(ap);
    if (n < 0) {
        sb->status = RFBI_EFORMAT;
        return sb->status;
    }
    if ((size_t)n < sizeof small)
        return sbuf_append(sb, small, (size_t)n);
    if (sbuf_reserve(sb, (size_t)n) != RFBI_OK)
        return sb->status;
    va_start(ap, fmt);
    vsnprintf(sb->text + sb->len, (size_t)n + 1, fmt, ap);
    va_end(ap);
    sb->len += (size_t)n;
    return RFBI_OK;
}

int sbuf_double(sbuf *sb, double x)
{
    return sbuf_printf(sb, "%.17g", x);
}

const char *sbuf_text(const sbuf *sb)
{
    return sb->text ? sb->text : "";
}

int sbuf_status(const sbuf *sb)
{
    return sb->status;
}

int sbuf_read(sbuf *sb, FILE *fp)
{
    char buf[65536];
    size_t n;
    while ((n = fread(buf, 1, sizeof buf, fp)) > 0)
        sbuf_append(sb, buf, n);
    if (ferror(fp) && sb->status == RFBI_OK)
        return RFBI_EIO;
    return sb->status;
}

int sbuf_write_file(const sbuf *sb, const char *path)
{
    if (sbuf_status(sb) != RFBI_OK)
        return sbuf_status(sb);
    /* a name of its own beside path (mkstemp), so that two writers of the
       same file never share a temporary; removed on every failure */
    char tmp[4096];
    if (snprintf(tmp, sizeof tmp, "%s.XXXXXX", path) >= (int)sizeof tmp)
        return RFBI_EIO;
    const int fd = mkstemp(tmp);
    if (fd < 0)
        return RFBI_EIO;
    FILE *fp = fchmod(fd, 0644) == 0 ? fdopen(fd, "wb") : NULL;
    if (!fp) {
        close(fd);
        remove(tmp);
        return RFBI_EIO;
    }
    int ok = fwrite(sbuf_text(sb), 1, sb->len, fp) == sb->len;
    ok = (fclose(fp) == 0) && ok;
    if (!ok || rename(tmp, path) != 0) {
        remove(tmp);
        return RFBI_EIO;
    }
    return RFBI_OK;
}
