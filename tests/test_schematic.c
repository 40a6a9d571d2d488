/*
 * test_schematic.c — Fig. 1: a PNG of the documented size, the same bytes
 * on a second drawing, a PDF, and refused story counts.
 */
#include "core/errors.h"
#include "figures/schematic.h"
#include "testutil.h"

#include <cairo.h>

static void test_the_schematic_is_a_png_and_a_pdf_of_the_documented_size(void **state)
{
    (void)state;
    assert_int_equal(schematic_draw(5, "/tmp/rfbi-fig1-test.png", "/tmp/rfbi-fig1-test.pdf"),
                     RFBI_OK);
    cairo_surface_t *s = cairo_image_surface_create_from_png("/tmp/rfbi-fig1-test.png");
    assert_int_equal(cairo_surface_status(s), CAIRO_STATUS_SUCCESS);
    assert_int_equal(cairo_image_surface_get_width(s), SCHEMATIC_WIDTH);
    assert_int_equal(cairo_image_surface_get_height(s), SCHEMATIC_HEIGHT);
    /* something is drawn: not every pixel is white */
    cairo_surface_flush(s);
    const unsigned char *px = cairo_image_surface_get_data(s);
    const int stride = cairo_image_surface_get_stride(s);
    size_t dark = 0;
    for (int y = 0; y < SCHEMATIC_HEIGHT; y++)
        for (int x = 0; x < SCHEMATIC_WIDTH; x++)
            dark += px[y * stride + 4 * x] < 128;
    assert_true(dark > 10000);
    cairo_surface_destroy(s);
    FILE *fp = fopen("/tmp/rfbi-fig1-test.pdf", "rb");
    char head[5] = {0};
    assert_non_null(fp);
    assert_int_equal(fread(head, 1, 4, fp), 4);
    fclose(fp);
    assert_string_equal(head, "%PDF");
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
