/*
 * fuzz_figdiff.c — the figure checks' readers: the input, cut at its first
 * NUL byte into two data files, compared number by number (figdiff_data);
 * and the input as a PNG compared with itself (figdiff_images), which must
 * find no difference when it reads it at all; and the first data file with
 * itself, likewise.
 */
#include "fuzzutil.h"
#include "core/errors.h"
#include "figures/figdiff.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t n)
{
    char err[1024];
    const uint8_t *cut = memchr(data, '\0', n);
    const size_t na = cut ? (size_t)(cut - data) : n / 2;
    const size_t nb_off = cut ? na + 1 : na;
    int fa, fb;
    char pa[64], pb[64];
    snprintf(pa, sizeof pa, "%s", fuzz_file(data, na, &fa));
    snprintf(pb, sizeof pb, "%s", fuzz_file(data + nb_off, n - nb_off, &fb));
    figdiff_data_result d;
    figdiff_data(pa, pb, 1e-9, 1e-300, &d, err, sizeof err);
    /* a file read at all equals itself, nan and inf included */
    if (figdiff_data(pa, pa, 1e-9, 1e-300, &d, err, sizeof err) == RFBI_OK && d.differ)
        abort();
    close(fa);
    close(fb);
    int fp;
    const char *png = fuzz_file(data, n, &fp);
    char p2[64];
    snprintf(p2, sizeof p2, "%s", png);
    figdiff_image_result im;
    if (figdiff_images(p2, p2, NULL, &im, err, sizeof err) == RFBI_OK && im.rms != 0.0)
        abort();
    close(fp);
    return 0;
}
