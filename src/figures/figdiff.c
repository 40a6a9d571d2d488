/*
 * figdiff.c — image and data comparison; see figdiff.h.
 */
#include "figures/figdiff.h"
#include "core/errors.h"

#include <cairo.h>
#include <errno.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* Open a PNG or say why not. */
static cairo_surface_t *load(const char *path, char *err, size_t errlen)
{
    FILE *fp = fopen(path, "rb");
    if (!fp) {
        snprintf(err, errlen, "%s: %s", path, strerror(errno));
        return NULL;
    }
    fclose(fp);
    cairo_surface_t *s = cairo_image_surface_create_from_png(path);
    cairo_status_t cs = cairo_surface_status(s);
    if (cs != CAIRO_STATUS_SUCCESS) {
        snprintf(err, errlen, "%s: not a readable PNG (%s)", path, cairo_status_to_string(cs));
        cairo_surface_destroy(s);
        return NULL;
    }
    cairo_format_t f = cairo_image_surface_get_format(s);
    if (f != CAIRO_FORMAT_RGB24 && f != CAIRO_FORMAT_ARGB32) {
        snprintf(err, errlen, "%s: unsupported pixel format %d", path, (int)f);
        cairo_surface_destroy(s);
        return NULL;
    }
    cairo_surface_flush(s);
    return s;
}

/* Unpremultiplied RGBA of pixel x of a row (cairo: native-endian 0xAARRGGBB). */
static void rgba(const unsigned char *row, int x, int argb, double px[4])
{
    uint32_t v;
    memcpy(&v, row + 4 * x, 4);
    const double a = argb ? (double)((v >> 24) & 0xff) : 255.0;
    const double r = (double)((v >> 16) & 0xff), g = (double)((v >> 8) & 0xff),
                 b = (double)(v & 0xff);
    if (a > 0.0 && a < 255.0) {
        px[0] = r * 255.0 / a;
        px[1] = g * 255.0 / a;
        px[2] = b * 255.0 / a;
    } else {
        px[0] = r;
        px[1] = g;
        px[2] = b;
    }
    px[3] = a;
}

static int opaque(cairo_surface_t *s)
{
    if (cairo_image_surface_get_format(s) == CAIRO_FORMAT_RGB24)
        return 1;
    const int w = cairo_image_surface_get_width(s), h = cairo_image_surface_get_height(s);
    const int stride = cairo_image_surface_get_stride(s);
    const unsigned char *d = cairo_image_surface_get_data(s);
    for (int y = 0; y < h; y++)
        for (int x = 0; x < w; x++) {
            uint32_t v;
            memcpy(&v, d + y * stride + 4 * x, 4);
            if ((v >> 24) != 0xff)
                return 0;
        }
    return 1;
}

int figdiff_images(const char *a, const char *b, const char *diff_png,
                   figdiff_image_result *out, char *err, size_t errlen)
{
    if (!a || !b || !out)
        return RFBI_EINVAL;
    cairo_surface_t *sa = load(a, err, errlen);
    if (!sa)
        return RFBI_EIO;
    cairo_surface_t *sb = load(b, err, errlen);
    if (!sb) {
        cairo_surface_destroy(sa);
        return RFBI_EIO;
    }
    const int w = cairo_image_surface_get_width(sa), h = cairo_image_surface_get_height(sa);
    const int wb = cairo_image_surface_get_width(sb), hb = cairo_image_surface_get_height(sb);
    int st = RFBI_OK;
    if (w != wb || h != hb) {
        snprintf(err, errlen, "sizes differ: %s is %dx%d, %s is %dx%d", a, w, h, b, wb, hb);
        st = RFBI_EINVAL;
        goto done;
    }
    const int argb_a = cairo_image_surface_get_format(sa) == CAIRO_FORMAT_ARGB32;
    const int argb_b = cairo_image_surface_get_format(sb) == CAIRO_FORMAT_ARGB32;
    const size_t ch = (opaque(sa) && opaque(sb)) ? 3 : 4;
    cairo_surface_t *sd = diff_png ? cairo_image_surface_create(CAIRO_FORMAT_RGB24, w, h) : NULL;
    unsigned char *dd = sd ? cairo_image_surface_get_data(sd) : NULL;
    const int stride_d = sd ? cairo_image_surface_get_stride(sd) : 0;
    const int stride_a = cairo_image_surface_get_stride(sa), stride_b = cairo_image_surface_get_stride(sb);
    const unsigned char *da = cairo_image_surface_get_data(sa), *db = cairo_image_surface_get_data(sb);
    double sum = 0.0;
    for (int y = 0; y < h; y++)
        for (int x = 0; x < w; x++) {
            double pa[4], pb[4];
            rgba(da + y * stride_a, x, argb_a, pa);
            rgba(db + y * stride_b, x, argb_b, pb);
            unsigned int amp[3];
            for (size_t c = 0; c < ch; c++) {
                const double d = pa[c] - pb[c];
                sum += d * d;
                if (c < 3) {
                    const double v = fabs(d) * 10.0;
                    amp[c] = v > 255.0 ? 255u : (unsigned int)v;
                }
            }
            if (dd) {
                const uint32_t v = 0xff000000u | (amp[0] << 16) | (amp[1] << 8) | amp[2];
                memcpy(dd + y * stride_d + 4 * x, &v, 4);
            }
        }
    out->rms = sqrt(sum / ((double)w * (double)h * (double)ch));
    out->width = w;
    out->height = h;
    out->channels = ch;
    if (sd) {
        cairo_surface_mark_dirty(sd);
        if (cairo_surface_write_to_png(sd, diff_png) != CAIRO_STATUS_SUCCESS) {
            snprintf(err, errlen, "%s: cannot write the diff image", diff_png);
            st = RFBI_EIO;
        }
        cairo_surface_destroy(sd);
    }
done:
    cairo_surface_destroy(sa);
    cairo_surface_destroy(sb);
    return st;
}

/* ---- data ---- */

typedef struct {
    char *text;
    char *p;      /* read position */
    size_t line;  /* physical line of p */
} textfile;

static char *read_all(const char *path, char *err, size_t errlen)
{
    FILE *fp = fopen(path, "rb");
    if (!fp) {
        snprintf(err, errlen, "%s: %s", path, strerror(errno));
        return NULL;
    }
    fseek(fp, 0, SEEK_END);
    long n = ftell(fp);
    fseek(fp, 0, SEEK_SET);
    char *t = n >= 0 ? malloc((size_t)n + 1) : NULL;
    size_t got = t ? fread(t, 1, (size_t)n, fp) : 0;
    fclose(fp);
    if (!t || got != (size_t)n) {
        free(t);
        snprintf(err, errlen, "%s: cannot read", path);
        return NULL;
    }
    t[n] = '\0';
    return t;
}

/* Next line (NUL-terminated in place), or NULL at the end. */
static char *next_line(textfile *f)
{
    if (!*f->p)
        return NULL;
    char *s = f->p, *nl = strchr(s, '\n');
    if (nl) {
        *nl = '\0';
        f->p = nl + 1;
    } else {
        f->p = s + strlen(s);
    }
    f->line++;
    return s;
}

int figdiff_data(const char *a, const char *b, double rtol, double atol,
                 figdiff_data_result *out, char *err, size_t errlen)
{
    if (!a || !b || !out || !(rtol >= 0.0) || !(atol >= 0.0))
        return RFBI_EINVAL;
    memset(out, 0, sizeof *out);
    textfile fa = {read_all(a, err, errlen), NULL, 0};
    if (!fa.text)
        return RFBI_EIO;
    textfile fb = {read_all(b, err, errlen), NULL, 0};
    if (!fb.text) {
        free(fa.text);
        return RFBI_EIO;
    }
    fa.p = fa.text;
    fb.p = fb.text;
    int st = RFBI_OK;
    for (;;) {
        char *la = next_line(&fa), *lb = next_line(&fb);
        if (!la && !lb)
            break;
        if (!la || !lb) {
            snprintf(err, errlen, "%s has %s lines than %s", a, la ? "more" : "fewer", b);
            st = RFBI_EFORMAT;
            break;
        }
        if (la[0] == '#' || lb[0] == '#') {
            /* comments must match, but for the first (it names the source file); a
               difference is recorded and the numbers are still compared */
            if (fa.line > 1 && strcmp(la, lb) != 0 && !out->header_line) {
                out->header_line = fa.line;
                snprintf(out->header_a, sizeof out->header_a, "%s", la);
                snprintf(out->header_b, sizeof out->header_b, "%s", lb);
            }
            continue;
        }
        out->rows++;
        char *pa = la, *pb = lb;
        const double x0 = strtod(lb, NULL);
        for (size_t col = 1;; col++) {
            while (*pa == ' ' || *pa == '\t')
                pa++;
            while (*pb == ' ' || *pb == '\t')
                pb++;
            if (!*pa && !*pb)
                break;
            if (!*pa || !*pb) {
                snprintf(err, errlen, "line %zu: %s has %s columns", fa.line, a,
                         *pa ? "more" : "fewer");
                st = RFBI_EFORMAT;
                break;
            }
            char *ea, *eb;
            const double va = strtod(pa, &ea), vb = strtod(pb, &eb);
            if (ea == pa || eb == pb) {
                /* the file whose cell it is, at its own line */
                snprintf(err, errlen, "%s:%zu, column %zu: not a number", ea == pa ? a : b,
                         ea == pa ? fa.line : fb.line, col);
                st = RFBI_EFORMAT;
                break;
            }
            pa = ea;
            pb = eb;
            out->values++;
            /* the same value, nan and the infinities included, is no difference */
            const int same = va == vb || (isnan(va) && isnan(vb));
            const double d = same ? 0.0 : fabs(va - vb), scale = fabs(vb);
            const double rel = scale > 0.0 ? d / scale : (d > 0.0 ? INFINITY : 0.0);
            if (rel > out->max_rel)
                out->max_rel = rel;
            if (!same && !(d <= atol + rtol * scale) && !out->differ) {
                out->differ = 1;
                out->row = out->rows;
                out->col = col;
                out->a = va;
                out->b = vb;
                out->rel = rel;
                out->x = x0;
            }
        }
        if (st != RFBI_OK)
            break;
    }
    free(fa.text);
    free(fb.text);
    return st;
}
