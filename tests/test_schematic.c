/*
 * test_schematic.c — Fig. 1: a PNG of the documented size, the same bytes
 * on a second drawing, a PDF, and refused story counts.
 */
#include "core/errors.h"
#include "figures/schematic.h"
#include "testutil.h"

#include <cairo.h>
#include <math.h>

static void test_the_schematic_is_a_png_and_a_pdf_of_the_documented_size(void **state)
{
    (void)state;
    assert_int_equal(schematic_draw(5, "/tmp/rfbi-fig1-test.png", "/tmp/rfbi-fig1-test.pdf"),
                     RFBI_OK);
    cairo_surface_t *s = cairo_image_surface_create_from_png("/tmp/rfbi-fig1-test.png");
    assert_int_equal(cairo_surface_status(s), CAIRO_STATUS_SUCCESS);
    /* the printed size in points at SCHEMATIC_PNG_PPI: 275 pt -> 572.9 px */
    const int w = (int)ceil(SCHEMATIC_WIDTH * SCHEMATIC_PNG_PPI / 72.0);
    const int h = (int)ceil(SCHEMATIC_HEIGHT * SCHEMATIC_PNG_PPI / 72.0);
    assert_int_equal(cairo_image_surface_get_width(s), w);
    assert_int_equal(cairo_image_surface_get_height(s), h);
    /* something is drawn: not every pixel is white */
    cairo_surface_flush(s);
    const unsigned char *px = cairo_image_surface_get_data(s);
    const int stride = cairo_image_surface_get_stride(s);
    size_t dark = 0;
    for (int y = 0; y < h; y++)
        for (int x = 0; x < w; x++)
            dark += px[y * stride + 4 * x] < 128;
    assert_true(dark > 10000);
    cairo_surface_destroy(s);
    FILE *fp = fopen("/tmp/rfbi-fig1-test.pdf", "rb");
    static char pdf[1 << 20];
    assert_non_null(fp);
    const size_t n = fread(pdf, 1, sizeof pdf - 1, fp);
    fclose(fp);
    pdf[n] = 0;
    assert_true(n > 4 && memcmp(pdf, "%PDF", 4) == 0);
    /* the PDF's page is the printed size, in points */
    const char box[] = "/MediaBox [ 0 0 275 300 ]";
    int found = 0;
    for (size_t i = 0; !found && i + sizeof box - 1 <= n; i++)
        found = memcmp(pdf + i, box, sizeof box - 1) == 0; /* the PDF holds NUL bytes */
    assert_true(found);
}

static void test_the_same_story_count_gives_the_same_png_bytes(void **state)
{
    (void)state;
    assert_int_equal(schematic_draw(3, "/tmp/rfbi-fig1-a.png", "/tmp/rfbi-fig1-a.pdf"), RFBI_OK);
    assert_int_equal(schematic_draw(3, "/tmp/rfbi-fig1-b.png", "/tmp/rfbi-fig1-b.pdf"), RFBI_OK);
    assert_int_equal(system("cmp -s /tmp/rfbi-fig1-a.png /tmp/rfbi-fig1-b.png"), 0);
    assert_int_equal(schematic_draw(4, "/tmp/rfbi-fig1-b.png", "/tmp/rfbi-fig1-b.pdf"), RFBI_OK);
    assert_int_not_equal(system("cmp -s /tmp/rfbi-fig1-a.png /tmp/rfbi-fig1-b.png"), 0);
}

static void test_story_counts_outside_1_to_12_are_refused(void **state)
{
    (void)state;
    assert_int_equal(schematic_draw(0, "/tmp/x.png", "/tmp/x.pdf"), RFBI_EINVAL);
    assert_int_equal(schematic_draw(13, "/tmp/x.png", "/tmp/x.pdf"), RFBI_EINVAL);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_the_schematic_is_a_png_and_a_pdf_of_the_documented_size),
        cmocka_unit_test(test_the_same_story_count_gives_the_same_png_bytes),
        cmocka_unit_test(test_story_counts_outside_1_to_12_are_refused),
    };
    return cmocka_run_group_tests_name("schematic", tests, NULL, NULL);
}
