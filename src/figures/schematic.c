/*
 * schematic.c — Fig. 1 with cairo; see schematic.h.  One drawing function
 * renders to any cairo surface, so the PNG and the PDF are the same picture.
 */
#include "figures/schematic.h"
#include "core/errors.h"

#include <cairo-pdf.h>
#include <cairo.h>
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

/* Text with subscripts: "m_1", "k_b" and "M_t" are drawn with the part after
   each '_' (up to a space or comma) smaller and lowered. */
/* Lay out s from (x, y): measure it, and draw it when draw is set.
   Returns the advance width. */
static double text_run(cairo_t *cr, double x, double y, double size, const char *s, int draw)
{
    double cx = x;
    int sub = 0;
    for (const unsigned char *p = (const unsigned char *)s; *p; p++) {
        if (*p == '_') {
            sub = 1;
            continue;
        }
        if (*p == ' ' || *p == ',' || *p == '(' || *p == ')' || *p == ':' || *p == ';')
            sub = 0;
        /* whole UTF-8 sequences at once */
        const size_t len = (*p >= 0xF0) ? 4 : (*p >= 0xE0) ? 3 : (*p >= 0xC0) ? 2 : 1;
        char seq[5] = {0};
        memcpy(seq, p, len);
        p += len - 1;
        cairo_set_font_size(cr, sub ? 0.7 * size : size);
        if (draw) {
            cairo_move_to(cr, cx, sub ? y + 0.25 * size : y);
            cairo_show_text(cr, seq);
        }
        cairo_text_extents_t e;
        cairo_text_extents(cr, seq, &e);
        cx += e.x_advance;
    }
    return cx - x;
}

static void text(cairo_t *cr, double x, double y, double size, const char *s, int anchor_right)
{
    const double x0 = anchor_right ? x - text_run(cr, x, y, size, s, 0) : x;
    text_run(cr, x0, y, size, s, 1);
}

/* The drawing is in points at the size it is printed (SCHEMATIC_WIDTH x
   SCHEMATIC_HEIGHT pt); the labels are LABEL pt, their subscripts SUB of
   that, so that every character on the page is at least 7 pt. */
#define LABEL 9.5
#define SUB 0.78

/* A zig-zag spring between (x, y0) and (x, y1), vertical. */
static void spring(cairo_t *cr, double x, double y0, double y1)
{
    const int turns = 4;
    const double lead = 0.18 * (y1 - y0), w = 3.5;
    cairo_move_to(cr, x, y0);
    cairo_line_to(cr, x, y0 + lead);
    const double h = (y1 - y0 - 2 * lead) / (2 * turns);
    for (int i = 0; i < 2 * turns; i++)
        cairo_line_to(cr, x + ((i % 2) ? -w : w), y0 + lead + h * (i + 0.5));
    cairo_line_to(cr, x, y1 - lead);
    cairo_line_to(cr, x, y1);
    cairo_stroke(cr);
}

/* A dashpot between (x, y0) and (x, y1): cylinder and piston. */
static void dashpot(cairo_t *cr, double x, double y0, double y1)
{
    const double mid = 0.5 * (y0 + y1), w = 3.5;
    cairo_move_to(cr, x, y0);
    cairo_line_to(cr, x, mid - 2);
    cairo_move_to(cr, x - w, mid - 2);
    cairo_line_to(cr, x + w, mid - 2);
    cairo_stroke(cr);
    cairo_move_to(cr, x - w - 1.5, mid - 6);
    cairo_line_to(cr, x - w - 1.5, mid + 4);
    cairo_line_to(cr, x + w + 1.5, mid + 4);
    cairo_line_to(cr, x + w + 1.5, mid - 6);
    cairo_move_to(cr, x, mid + 4);
    cairo_line_to(cr, x, y1);
    cairo_stroke(cr);
}

static void arrow(cairo_t *cr, double x0, double y, double x1)
{
    cairo_move_to(cr, x0, y);
    cairo_line_to(cr, x1, y);
    cairo_stroke(cr);
    const double d = x1 > x0 ? -1.0 : 1.0;
    cairo_move_to(cr, x1, y);
    cairo_line_to(cr, x1 + d * 4, y - 2);
    cairo_line_to(cr, x1 + d * 4, y + 2);
    cairo_close_path(cr);
    cairo_fill(cr);
}

static void draw(cairo_t *cr, size_t N)
{
    const double W = SCHEMATIC_WIDTH, H = SCHEMATIC_HEIGHT;
    cairo_set_source_rgb(cr, 1, 1, 1);
    cairo_paint(cr);
    cairo_set_source_rgb(cr, 0, 0, 0);
    cairo_set_line_width(cr, 0.8);
    cairo_set_line_cap(cr, CAIRO_LINE_CAP_ROUND);
    cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
    cairo_select_font_face(cr, "DejaVu Sans", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);

    const double left = 78, right = 168, slab = 13;
    const double ground = H - 26, top = 8;
    const double iso_h = 44;                      /* isolator height */
    const double base_y = ground - iso_h - slab;  /* top of the base mass */
    const double story = (base_y - top) / (double)N;

    /* ground with hatching, and the ground acceleration */
    cairo_move_to(cr, 40, ground);
    cairo_line_to(cr, W - 40, ground);
    cairo_stroke(cr);
    cairo_set_line_width(cr, 0.5);
    for (double x = 44; x < W - 40; x += 7) {
        cairo_move_to(cr, x, ground);
        cairo_line_to(cr, x - 5, ground + 5);
    }
    cairo_stroke(cr);
    cairo_set_line_width(cr, 0.8);
    arrow(cr, 44, ground + 14, 76);
    text(cr, 80, ground + 17.5, LABEL, "ground acceleration \xc3\xbf_g (t)", 0);

    /* isolator: laminated rubber bearing (left) and friction plates (right) */
    const double iy0 = ground - iso_h;
    for (int layer = 0; layer < 7; layer++) {
        const double y = iy0 + 3 + layer * (iso_h - 6) / 7.0;
        cairo_rectangle(cr, left + 5, y, 36, (iso_h - 6) / 7.0 - 1);
        if (layer % 2)
            cairo_fill(cr);
        else
            cairo_stroke(cr);
    }
    text(cr, left - 3, iy0 + 16, LABEL, "rubber", 1);
    text(cr, left - 3, iy0 + 30, LABEL, "k_b, c_b", 1);
    /* concentric Teflon-coated plates */
    for (int layer = 0; layer < 5; layer++) {
        const double y = iy0 + 5 + layer * (iso_h - 10) / 5.0;
        const double inset = 3.0 * (layer % 2);
        cairo_rectangle(cr, right - 44 + inset, y, 38 - 2 * inset, 3.5);
        cairo_stroke(cr);
    }
    text(cr, right + 3, iy0 + 16, LABEL, "friction plates", 0);
    text(cr, right + 3, iy0 + 30, LABEL, "\xce\xbc' M_t g sgn(\xe1\xba\x8f_b)", 0);

    /* base mass */
    cairo_rectangle(cr, left, base_y, right - left, slab);
    cairo_set_source_rgb(cr, 0.85, 0.85, 0.85);
    cairo_fill_preserve(cr);
    cairo_set_source_rgb(cr, 0, 0, 0);
    cairo_stroke(cr);
    text(cr, (left + right) / 2 - 6, base_y + slab - 4.0, LABEL, "m_b", 0);
    arrow(cr, right + 3, base_y + slab / 2, right + 24);
    text(cr, right + 27, base_y + slab / 2 + 3.5, LABEL, "y_b", 0);

    /* floors, top (N) to bottom (1); story i joins floor i-1 (or base) to i */
    char buf[64];
    for (size_t i = 1; i <= N; i++) {
        const double y = base_y - (double)i * story; /* top of floor i's slab */
        const double below = y + story;              /* top of the slab under it */
        cairo_rectangle(cr, left, y, right - left, slab);
        cairo_set_source_rgb(cr, 0.85, 0.85, 0.85);
        cairo_fill_preserve(cr);
        cairo_set_source_rgb(cr, 0, 0, 0);
        cairo_stroke(cr);
        snprintf(buf, sizeof buf, "m_%zu", i);
        text(cr, (left + right) / 2 - 6, y + slab - 4.0, LABEL, buf, 0);
        /* columns, a spring and a dashpot in the story below */
        const double y0 = y + slab, y1 = below;
        cairo_move_to(cr, left + 3, y0);
        cairo_line_to(cr, left + 3, y1);
        cairo_move_to(cr, right - 3, y0);
        cairo_line_to(cr, right - 3, y1);
        cairo_stroke(cr);
        spring(cr, left + 24, y0, y1);
        dashpot(cr, right - 30, y0, y1);
        snprintf(buf, sizeof buf, "k_%zu", i);
        text(cr, left + 31, 0.5 * (y0 + y1) + 3.5, LABEL, buf, 0);
        snprintf(buf, sizeof buf, "c_%zu", i);
        text(cr, right - 23, 0.5 * (y0 + y1) + 3.5, LABEL, buf, 0);
        arrow(cr, right + 3, y + slab / 2, right + 24);
        snprintf(buf, sizeof buf, "y_%zu", i);
        text(cr, right + 27, y + slab / 2 + 3.5, LABEL, buf, 0);
    }
}

static int render_png(size_t N, const char *path)
{
    char tmp[4096];
    snprintf(tmp, sizeof tmp, "%s.tmp", path);
    /* 150 px an inch of the printed size, as the panels' PNGs */
    const double k = SCHEMATIC_PNG_PPI / 72.0;
    cairo_surface_t *s = cairo_image_surface_create(CAIRO_FORMAT_ARGB32,
                                                    (int)ceil(SCHEMATIC_WIDTH * k),
                                                    (int)ceil(SCHEMATIC_HEIGHT * k));
    cairo_t *cr = cairo_create(s);
    cairo_scale(cr, k, k);
    draw(cr, N);
    cairo_destroy(cr);
    cairo_status_t cs = cairo_surface_write_to_png(s, tmp);
    cairo_surface_destroy(s);
    if (cs != CAIRO_STATUS_SUCCESS || rename(tmp, path) != 0) {
        remove(tmp);
        return RFBI_EIO;
    }
    return RFBI_OK;
}

/* The PDF's CreationDate from SOURCE_DATE_EPOCH (seconds since 1970, UTC), so
   that two runs give the same bytes.  Unset, empty or malformed: cairo's
   default, the current time.  (cairo 1.16 writes the date without the "D:"
   prefix; readers such as poppler accept it.) */
static void set_create_date(cairo_surface_t *s)
{
    const char *sde = getenv("SOURCE_DATE_EPOCH");
    if (!sde || !*sde)
        return;
    char *end;
    errno = 0;
    const long long v = strtoll(sde, &end, 10);
    if (errno != 0 || *end != '\0' || v < 0)
        return;
    const time_t t = (time_t)v;
    struct tm tm;
    char iso[32];
    if (!gmtime_r(&t, &tm) || strftime(iso, sizeof iso, "%Y-%m-%dT%H:%M:%SZ", &tm) == 0)
        return;
    cairo_pdf_surface_set_metadata(s, CAIRO_PDF_METADATA_CREATE_DATE, iso);
}

static int render_pdf(size_t N, const char *path)
{
    char tmp[4096];
    snprintf(tmp, sizeof tmp, "%s.tmp", path);
    /* the printed size: the drawing is in points */
    cairo_surface_t *s = cairo_pdf_surface_create(tmp, SCHEMATIC_WIDTH, SCHEMATIC_HEIGHT);
    set_create_date(s);
    cairo_t *cr = cairo_create(s);
    draw(cr, N);
    cairo_destroy(cr);
    cairo_surface_finish(s);
    cairo_status_t cs = cairo_surface_status(s);
    cairo_surface_destroy(s);
    if (cs != CAIRO_STATUS_SUCCESS || rename(tmp, path) != 0) {
        remove(tmp);
        return RFBI_EIO;
    }
    return RFBI_OK;
}

int schematic_draw(size_t n_stories, const char *path_png, const char *path_pdf)
{
    if (n_stories < 1 || n_stories > 12 || !path_png || !path_pdf)
        return RFBI_EINVAL;
    int st = render_png(n_stories, path_png);
    if (st == RFBI_OK)
        st = render_pdf(n_stories, path_pdf);
    return st;
}
