#!/usr/bin/env python3
"""check_layout.py — the report's page rules, checked on the built PDF.

Usage: check_layout.py REPORT.pdf REPORT.aux [--max-body-pages N] [--max-blank F]

The rules (issue 26, "Layout"), in their order of priority:
  1. every float (a figure; the report's tables are set in the text, not
     floated) is printed on the page of its first reference in the text or
     on the next one: the float's page comes from LaTeX's aux file
     (\\newlabel{fig:figN}{{N}{PAGE}...}), the first reference from the
     PDF's text ("Fig. N", "Figs. M–N", "Figs. M and N", ...; the caption's
     own "Figure N." does not count);
  2. no page but the last of the body (the page before the appendices,
     which begin on a page of their own) and the last of the document is
     more than a quarter blank.  Blank is measured on the page rendered in
     grey at 40 dpi: the rows of the text block (A4 less the 2.2 cm
     margins of templates/report.latex) holding no ink, counted only in
     runs of at least two lines of body text (24 pt), so that the spaces
     between paragraphs, around headings and floats count as print, and a
     page that ends early counts its empty foot;
  3. the body, up to the page before Appendix A, is at most 20 pages;
  and no page's content runs past its text block into the foot (LaTeX's
  "Overfull \\vbox" in the log beside the aux file, REPORT.log).

Prints one line a violation and exits 1 if there is any; otherwise one
line with the pages' largest blank share.  Needs pdftoppm and pdftotext
(poppler-utils), which the report's build installs.
"""
import os
import re
import subprocess
import sys
import tempfile

DPI = 40
MARGIN_CM = 2.2           # templates/report.latex: \usepackage[margin=2.2cm]{geometry}
PAGE_CM = (21.0, 29.7)    # A4
RUN_PT = 24.0             # two lines of the 10 pt body text (12 pt baselines)
INK = 160                 # a grey level below this is ink (0 black, 255 white)


def read_pgm(path):
    """The width, height and bytes of a binary PGM (P5, maxval 255)."""
    with open(path, 'rb') as f:
        data = f.read()
    fields, pos = [], 0
    while len(fields) < 4:
        while data[pos:pos + 1].isspace():
            pos += 1
        if data[pos:pos + 1] == b'#':
            pos = data.index(b'\n', pos) + 1
            continue
        end = pos
        while not data[end:end + 1].isspace():
            end += 1
        fields.append(data[pos:end])
        pos = end
    pos += 1
    if fields[0] != b'P5' or int(fields[3]) != 255:
        raise ValueError(path + ': not an 8-bit binary PGM')
    w, h = int(fields[1]), int(fields[2])
    return w, h, data[pos:pos + w * h]


def blank_share(pgm):
    """The share of the text block's height in ink-free runs of RUN_PT or more."""
    w, h, px = read_pgm(pgm)
    cm = DPI / 2.54
    x0, x1 = int(MARGIN_CM * cm), int((PAGE_CM[0] - MARGIN_CM) * cm)
    y0, y1 = int(MARGIN_CM * cm), int((PAGE_CM[1] - MARGIN_CM) * cm)
    run_min = RUN_PT / 72.0 * DPI
    blank = run = 0
    for y in range(y0, min(y1, h)):
        row = px[y * w + x0:y * w + min(x1, w)]
        if min(row) >= INK:
            run += 1
        else:
            if run >= run_min:
                blank += run
            run = 0
    if run >= run_min:
        blank += run
    return blank / float(y1 - y0)


def figure_pages(aux):
    """{figure number: page} of the figures' labels, and {section label: page}."""
    figs, secs = {}, {}
    with open(aux, encoding='utf-8', errors='replace') as f:
        for line in f:
            m = re.match(r'\\newlabel\{fig:fig(\d+)\}\{\{(\d+)\}\{(\d+)\}', line)
            if m:
                figs[int(m.group(1))] = int(m.group(3))
                continue
            m = re.match(r'\\newlabel\{([\w.-]+)\}\{\{\}\{(\d+)\}', line)
            if m:
                secs[m.group(1)] = int(m.group(2))
    return figs, secs


REF = re.compile(r'\bFigs?\.\s*(\d+)((?:\s*\([a-h]\))*'
                 r'(?:\s*(?:,|and|–|-|to)\s*(?:\d+)(?:\s*\([a-h]\))*)*)')


def referenced(match):
    """The figure numbers a "Fig. N" or "Figs. M–N, P and Q" reference names."""
    nums = [int(match.group(1))]
    rest = re.sub(r'\([a-h]\)', '', match.group(2))
    for sep, n in re.findall(r'(,|and|–|-|to)\s*(\d+)', rest):
        n = int(n)
        if sep in ('–', '-', 'to') and n > nums[-1]:
            nums.extend(range(nums[-1] + 1, n + 1))
        else:
            nums.append(n)
    return nums


def first_references(pages_text):
    """{figure number: first page (1-based) whose text refers to it}."""
    first = {}
    for i, text in enumerate(pages_text):
        # the paper's own figures ("the paper's Fig. 3") are the report's too
        for m in REF.finditer(text.replace('\u00ad', '')):
            for n in referenced(m):
                first.setdefault(n, i + 1)
    return first


def main(argv):
    args = [a for a in argv[1:] if not a.startswith('--')]
    opts = dict(a[2:].split('=', 1) for a in argv[1:] if a.startswith('--') and '=' in a)
    if len(args) != 2:
        sys.stderr.write(__doc__.split('\n\n')[1] + '\n')
        return 2
    pdf, aux = args
    max_body = int(opts.get('max-body-pages', 20))
    max_blank = float(opts.get('max-blank', 0.25))
    figs, secs = figure_pages(aux)
    text = subprocess.run(['pdftotext', '-enc', 'UTF-8', pdf, '-'], check=True,
                          stdout=subprocess.PIPE).stdout.decode('utf-8')
    pages = text.split('\f')
    if pages and not pages[-1].strip():
        pages.pop()
    npages = len(pages)
    appendix = min((p for s, p in secs.items() if s.startswith('appendix-a')), default=npages + 1)
    body = appendix - 1
    bad = []
    # 1. floats near their first reference
    first = first_references(pages)
    for n in sorted(figs):
        p = figs[n]
        r = first.get(n)
        if r is None:
            bad.append('Figure %d (page %d) is never referred to in the text' % (n, p))
        elif not r <= p <= r + 1:
            bad.append('Figure %d is on page %d, its first reference on page %d' % (n, p, r))
    # 2. blank share of every page but the body's last and the document's last
    shares = {}
    with tempfile.TemporaryDirectory() as tmp:
        subprocess.run(['pdftoppm', '-gray', '-r', str(DPI), pdf, os.path.join(tmp, 'p')],
                       check=True)
        names = sorted(os.listdir(tmp))
        for name in names:
            page = int(re.search(r'(\d+)\.pgm$', name).group(1))
            shares[page] = blank_share(os.path.join(tmp, name))
    for page, share in sorted(shares.items()):
        if page in (body, npages):
            continue
        if share > max_blank:
            bad.append('page %d is %.0f %% blank (at most %.0f %%)'
                       % (page, 100 * share, 100 * max_blank))
    # 3. the body's length, and nothing past a page's foot
    if body > max_body:
        bad.append('the body (up to Appendix A) has %d pages (at most %d)' % (body, max_body))
    log = os.path.splitext(aux)[0] + '.log'
    if os.path.exists(log):
        with open(log, encoding='utf-8', errors='replace') as f:
            for line in f:
                if line.startswith('Overfull \\vbox'):
                    bad.append('a page overflows its text block (LaTeX: %s)' % line.strip())
    for b in bad:
        print('check-layout: ' + b)
    if bad:
        return 1
    worst = max((s, p) for p, s in shares.items() if p not in (body, npages))
    print('check-layout: ok: %d body pages of %d; every figure within a page of its first '
          'reference; the blankest page %d is %.0f %% blank' % (body, npages, worst[1],
                                                              100 * worst[0]))
    return 0


if __name__ == '__main__':
    sys.exit(main(sys.argv))
