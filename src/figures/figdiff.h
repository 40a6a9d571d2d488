/*
 * figdiff.h — comparing a regenerated figure with its baseline.
 *
 * Images: the RMS of the pixel difference in 0-255 units over every channel
 * of every pixel, the measure of matplotlib's compare_images and pytest-mpl:
 * sqrt(mean((a - b)^2)).  Both PNGs are read with cairo (RGB24 or ARGB32);
 * cairo's premultiplied alpha is undone; when both images are fully opaque
 * the three colour channels are compared, otherwise all four.  The diff
 * image is |a - b| amplified ten times and clipped, opaque, as matplotlib
 * writes it.
 *
 * Data files: the numbers of two panel data files, compared row by row with
 * a relative and an absolute tolerance (|a - b| <= atol + rtol |b|); comment
 * lines (the configuration of every curve) must match too, except for the
 * first, which names the source path.
 */
#ifndef FIGDIFF_H
#define FIGDIFF_H

#include <stddef.h>

typedef struct {
    double rms;          /* 0-255 units */
    int width, height;
    size_t channels;     /* 3 (both opaque) or 4 */
} figdiff_image_result;

/*
 * Compare PNG files a and b; write the diff image to diff_png unless NULL.
 * Errors: RFBI_EIO (a file is missing, unreadable or not a PNG; err says
 * which), RFBI_EINVAL (the sizes differ; err gives both).
 */
int figdiff_images(const char *a, const char *b, const char *diff_png,
                   figdiff_image_result *out, char *err, size_t errlen);

typedef struct {
    size_t rows, values;      /* compared */
    int differ;               /* 1 if a value is outside the tolerance */
    size_t row, col;          /* the first that differs (1-based data row, column) */
    double a, b, rel;         /* its values and relative difference */
    double x;                 /* the first column (the abscissa) of that row */
    double max_rel;           /* the largest relative difference seen */
    size_t header_line;       /* first comment line that differs (0: none) */
    char header_a[160], header_b[160];
} figdiff_data_result;

/*
 * Compare two data files.  Errors: RFBI_EIO (missing or unreadable),
 * RFBI_EFORMAT (different row or column counts, a non-number: err says
 * where).  A differing comment line is a result (header_line), not an error.
 */
int figdiff_data(const char *a, const char *b, double rtol, double atol,
                 figdiff_data_result *out, char *err, size_t errlen);

#endif
