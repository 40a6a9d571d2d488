"""test_check_layout.py — the page-rule script's parts on inputs whose answer
is known: the figure numbers a reference names, the blank share of a page
drawn here, and the float and aux readers."""
import os
import re
import tempfile
import unittest

import check_layout as cl


def pgm(path, rows_with_ink, w=None, h=None):
    """An A4 page at the script's DPI, white but for full-width ink rows."""
    cm = cl.DPI / 2.54
    w = w or int(cl.PAGE_CM[0] * cm)
    h = h or int(cl.PAGE_CM[1] * cm)
    px = bytearray([255]) * (w * h)
    for y in rows_with_ink:
        px[y * w:(y + 1) * w] = bytes([0]) * w
    with open(path, 'wb') as f:
        f.write(b'P5\n%d %d\n255\n' % (w, h) + bytes(px))


class References(unittest.TestCase):
    def names(self, text):
        return [n for m in cl.REF.finditer(text) for n in cl.referenced(m)]

    def test_a_range_names_every_figure_in_it(self):
        self.assertEqual(self.names('as in its Figs. 3–6 below'), [3, 4, 5, 6])

    def test_panels_and_lists_name_their_figures(self):
        self.assertEqual(self.names('Figs. 5(d) and 5(f) plot'), [5, 5])
        self.assertEqual(self.names('(Fig. 14(c)) and Fig. 2'), [14, 2])

    def test_the_caption_label_is_not_a_reference(self):
        self.assertEqual(self.names('Figure 12. Design demands'), [])


class Blank(unittest.TestCase):
    def setUp(self):
        self.dir = tempfile.TemporaryDirectory()
        self.path = os.path.join(self.dir.name, 'p.pgm')

    def tearDown(self):
        self.dir.cleanup()

    def test_an_empty_page_is_all_blank(self):
        pgm(self.path, [])
        self.assertAlmostEqual(cl.blank_share(self.path), 1.0, places=6)

    def test_a_page_of_text_lines_is_not_blank(self):
        # a line of ink every 12 pt (a 10 pt text's baselines): gaps shorter
        # than the 24 pt run that counts as blank
        step = 12.0 / 72.0 * cl.DPI
        cm = cl.DPI / 2.54
        rows = [int(cl.MARGIN_CM * cm + k * step) for k in range(200)]
        pgm(self.path, rows)
        self.assertLess(cl.blank_share(self.path), 0.02)

    def test_a_page_full_to_its_middle_is_half_blank(self):
        step = 12.0 / 72.0 * cl.DPI
        cm = cl.DPI / 2.54
        top, bottom = cl.MARGIN_CM * cm, (cl.PAGE_CM[1] - cl.MARGIN_CM) * cm
        mid = (top + bottom) / 2
        rows = [int(top + k * step) for k in range(200) if top + k * step < mid]
        pgm(self.path, rows)
        self.assertAlmostEqual(cl.blank_share(self.path), 0.5, delta=0.03)


class Aux(unittest.TestCase):
    def test_figure_and_section_pages_come_from_the_labels(self):
        with tempfile.NamedTemporaryFile('w', suffix='.aux', delete=False) as f:
            f.write('\\newlabel{fig:fig7}{{7}{8}{A caption}{figure.caption.14}{}}\n'
                    '\\newlabel{fig:fig7a}{{7a}{8}{a}{figure.caption.14}{}}\n'
                    '\\newlabel{appendix-a-the-model}{{}{21}{Appendix A}{section*.3}{}}\n')
        figs, secs = cl.figure_pages(f.name)
        os.unlink(f.name)
        self.assertEqual(figs, {7: 8})
        self.assertEqual(secs, {'appendix-a-the-model': 21})


if __name__ == '__main__':
    unittest.main()
