/*
 * gnuplot.c — the gnuplot script of a panel and its running; see gnuplot.h.
 */
#include "figures/gnuplot.h"
#include "core/errors.h"

#include <errno.h>
#include <ctype.h>
#include <math.h>
#include <fcntl.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

/* Append byte c of a string as gnuplot reads it inside double quotes: '"'
   and '\\' escaped with a backslash; the backquote, which gnuplot runs as a
   shell command even inside double quotes, and every control byte as an
   octal escape (\140), which gnuplot reads back as the byte and never runs. */
static void gp_byte(sbuf *gp, unsigned char c)
{
    if (c == '"' || c == '\\')
        sbuf_puts(gp, "\\");
    if (c == '`' || c < 0x20 || c == 0x7f)
        sbuf_printf(gp, "\\%03o", c);
    else
        sbuf_append(gp, (const char *)&c, 1);
}

/* Append s as a gnuplot double-quoted string of enhanced text (gp_byte),
   every sub- and superscript set at FIGDEF_SUB_PT: "_{yb}" becomes
   "_{/=7 yb}" and "_s" "_{/=7 s}" (a single character: one byte, or one
   UTF-8 sequence), where gnuplot would shrink them to 0.8 of the text. */
static void gp_string(sbuf *gp, const char *s)
{
    sbuf_puts(gp, "\"");
    for (; *s; s++) {
        const unsigned char c = (unsigned char)*s, n = (unsigned char)s[1];
        if ((c == '_' || c == '^') && n == '{') {
            sbuf_printf(gp, "%c{/=%g ", c, FIGDEF_SUB_PT);
            s++;
        } else if ((c == '_' || c == '^') && (isalnum(n) || n >= 0xc0)) {
            sbuf_printf(gp, "%c{/=%g ", c, FIGDEF_SUB_PT);
            s++;
            gp_byte(gp, n);
            while (n >= 0xc0 && ((unsigned char)s[1] & 0xc0) == 0x80)
                gp_byte(gp, (unsigned char)*++s);
            sbuf_puts(gp, "}");
        } else {
            gp_byte(gp, c);
        }
    }
    sbuf_puts(gp, "\"");
}

/* Append s to a '#' comment line: no control byte (a line break would end
   the comment), no backslash (one at the end would continue it onto the
   next line) and no backquote (none in the script at all), each replaced
   by '?'. */
static void gp_comment(sbuf *gp, const char *s)
{
    for (; *s; s++) {
        const unsigned char c = (unsigned char)*s;
        sbuf_append(gp, c < 0x20 || c == 0x7f || c == '\\' || c == '`' ? "?" : s, 1);
    }
}

/* ---- style -------------------------------------------------------------- */

/* Okabe-Ito colours, distinguishable by most colour-blind readers; a dash
   pattern and a marker per curve, so that curves stay apart in grey print. */
static const char *const colour[] = {"#0072B2", "#D55E00", "#009E73", "#CC79A7",
                                     "#E69F00", "#56B4E9", "#000000", "#8C564B"};
static const char *const dash[] = {"1", "(6,3)", "(2,2)", "(8,3,2,3)", "(3,4)",
                                   "(12,3,3,3)", "(1,3)", "(10,2,2,2,2,2)"};
static const int marker[] = {7, 5, 9, 13, 6, 4, 8, 12};
#define MARKS 8 /* markers a curve */
#define PNG_PPI 150.0 /* the PNG's pixels an inch of the printed size */
#define CAIRO_PPI 96.0 /* the resolution at which gnuplot's cairo terminals size text */

/* A style slot: the style's own index (1-based; 0 none) or the default d. */
static int slot(int given, int d) { return given < 0 ? d : given - 1; }

/* A colour slot's colour: "none" (c=0) draws in black. */
static const char *colour_of(int c) { return c >= 0 ? colour[c % 8] : "#000000"; }

/* The label of quantity q of panel p in enhanced text: sigma_{y5} for a
   sweep, S_{y5} for a PSD, the statistic's name for Monte Carlo kinds. */
static void quantity_label(const figdef_panel *p, const char *q, const char *stat, char *out,
                           size_t size)
{
    const char *pre = p->kind == FIGDEF_PSD || p->kind == FIGDEF_MCPSD ? "S" : "{/Symbol s}";
    if (p->kind == FIGDEF_MCSTAT) {
        static const struct {
            const char *k, *text;
        } names[] = {{"peak", "mean peak"}, {"p50", "median peak"}, {"p84", "84 % peak"},
                     {"p90", "90 % peak"}, {"sigma", "{/Symbol s}"}, {"elerr", "EL error"},
                     {"el", "{/Symbol s}_{EL}"}, {"slip", "slip share"},
                     {"residual", "mean residual"}, {"residual_p84", "84 % residual"}};
        const char *t = stat;
        for (size_t i = 0; i < sizeof names / sizeof names[0]; i++)
            if (!strcmp(names[i].k, stat))
                t = names[i].text;
        if (!strcmp(q, "base") || p->nq == 1) /* the axis names the one quantity */
            snprintf(out, size, "%s", t);
        else
            snprintf(out, size, "%s, %s", q, t);
        return;
    }
    if (!strcmp(q, "input"))
        snprintf(out, size, "{/Symbol F}_g");
    else
        snprintf(out, size, "%s_{%s}", pre, q);
}

/* The gnuplot string of the rows marked for line k of nk: MARKS places
   evenly along the axis (in log x when xlog), staggered by (k + 1) / (nk + 1)
   of a place, each at the row nearest it. */
static void marks(sbuf *gp, const figdef_panel *p, const double *x, size_t nx, size_t k,
                  size_t nk)
{
    sbuf_printf(gp, "mk%zu = \" ", k);
    if (nx >= 2) {
        const int lg = p->xlog && x[0] > 0.0;
        const double a = lg ? log(x[0]) : x[0], b = lg ? log(x[nx - 1]) : x[nx - 1];
        size_t last = (size_t)-1;
        for (size_t j = 0; j < MARKS; j++) {
            const double u = ((double)j + (double)(k + 1) / (double)(nk + 1)) / MARKS;
            const double t = a + u * (b - a);
            size_t best = 0;
            double bd = INFINITY;
            for (size_t i = 0; i < nx; i++) {
                const double d = fabs((lg ? log(x[i]) : x[i]) - t);
                if (d < bd) {
                    bd = d;
                    best = i;
                }
            }
            if (best != last)
                sbuf_printf(gp, "%zu ", best);
            last = best;
        }
    }
    sbuf_puts(gp, "\"\n");
}

/* A legend entry of its own: a plot of NaN in the style, titled text. */
static void key_entry(sbuf *gp, int c, int d, int m, const char *text)
{
    sbuf_puts(gp, "  NaN with ");
    if (d >= 0 && m >= 0)
        sbuf_printf(gp, "linespoints lw 1.5 dt %s pt %d ps 0.6", dash[d % 8], marker[m % 8]);
    else if (d >= 0)
        sbuf_printf(gp, "lines lw 1.5 dt %s", dash[d % 8]);
    else
        sbuf_printf(gp, "points pt %d ps 0.6", marker[(m < 0 ? 0 : m) % 8]);
    sbuf_printf(gp, " lc rgb \"%s\" title ", colour_of(c));
    gp_string(gp, text);
}

/* The line kinds (sweep, psd, mcstat, mcpsd): for each curve and each of
   its sub-lines (quantities, statistics, or Monte Carlo and EL), a line, its
   markers, and the legend: the curves by colour and marker, the sub-lines by
   dash (in black) when a curve has several. */
static void lines_plot(const figdef_panel *p, const double *x, size_t nx, sbuf *gp)
{
    const size_t nsub = p->kind == FIGDEF_MCSTAT ? p->nq * p->nstat
                        : p->kind == FIGDEF_MCPSD ? 2 * p->nq
                                                  : p->nq;
    for (size_t k = 0; k < p->ncurves; k++)
        marks(gp, p, x, nx, k, p->ncurves);
    sbuf_puts(gp, "mark(s, i) = strstrt(s, sprintf(\" %d \", int(i))) > 0\nplot \\\n");
    int first = 1;
    for (size_t ci = 0; ci < p->ncurves; ci++) {
        const figdef_style *st = &p->curves[ci].style;
        const int c = slot(st->colour, (int)ci), m = slot(st->marker, (int)ci);
        for (size_t j = 0; j < nsub; j++) {
            const size_t col = 2 + ci * nsub + j;
            /* mcpsd: sub-line 2 q + 1 is the EL PSD, dashed, without markers */
            const int el = p->kind == FIGDEF_MCPSD && (j % 2);
            const int d = nsub > 1 ? (int)(p->kind == FIGDEF_MCPSD ? (j % 2) : j)
                                   : slot(st->dash, (int)ci);
            if (d < 0 && m < 0)
                continue;
            sbuf_printf(gp, "%s  \"%s.dat\" using 1:%zu with lines lw 1.5 dt %s lc rgb \"%s\" "
                            "notitle",
                        first ? "" : ", \\\n", p->id, col, dash[(d < 0 ? 0 : d) % 8],
                        colour_of(c));
            first = 0;
            /* the linearization's line (mcpsd) carries the open form of the
               curve's marker, so that each friction stays apart in grey */
            if (m >= 0)
                sbuf_printf(gp, ", \\\n  \"%s.dat\" using 1:(mark(mk%zu, $0) ? column(%zu) : NaN) "
                                "with points pt %d ps 0.6 lc rgb \"%s\" notitle",
                            p->id, ci, col, marker[(m + (el ? 4 : 0)) % 8], colour_of(c));
        }
    }
    /* the legend */
    for (size_t ci = 0; ci < p->ncurves; ci++) {
        const figdef_curve *cv = &p->curves[ci];
        if (!cv->legend[0] || !strcmp(cv->legend, "-"))
            continue;
        const int c = slot(cv->style.colour, (int)ci), m = slot(cv->style.marker, (int)ci);
        const int d = nsub > 1 ? 0 : slot(cv->style.dash, (int)ci);
        sbuf_puts(gp, ", \\\n");
        key_entry(gp, c, d, m, cv->legend);
    }
    if (nsub > 1 && p->nkeys == 0) {
        char label[FIGDEF_TEXT];
        for (size_t j = 0; j < nsub; j++) {
            if (p->kind == FIGDEF_MCPSD)
                snprintf(label, sizeof label, "%s",
                         j % 2 ? "equivalent linearization" : "Monte Carlo");
            else
                quantity_label(p, p->q[p->kind == FIGDEF_MCSTAT ? j / p->nstat : j],
                               p->kind == FIGDEF_MCSTAT ? p->stat[j % p->nstat] : "", label,
                               sizeof label);
            if (p->kind == FIGDEF_MCPSD && j >= 2)
                break; /* one pair explains every quantity's */
            sbuf_puts(gp, ", \\\n");
            key_entry(gp, -1, (int)(p->kind == FIGDEF_MCPSD ? j % 2 : j), -1, label);
        }
    }
    for (size_t k = 0; k < p->nkeys; k++) {
        const figdef_style *s = &p->keys[k].style;
        sbuf_puts(gp, ", \\\n");
        key_entry(gp, s->colour < 0 ? -1 : s->colour - 1, s->dash <= 0 ? -1 : s->dash - 1,
                  s->marker <= 0 ? -1 : s->marker - 1, p->keys[k].text);
    }
    sbuf_puts(gp, "\n");
}

/* The plot command of the older nonlinear kinds.  montecarlo: per curve
   and quantity the EL sigma as a line and the Monte Carlo sigma with its
   interval as points with bars (normalize: sigma_mc / sigma_el, and the
   line 1); history: lines; peaks: the record's peaks as points on a line,
   the predicted peaks dashed in the same colour. */
static void lines_nonlinear(const figdef_panel *p, sbuf *gp)
{
    const size_t per = p->kind == FIGDEF_MONTECARLO ? 4 : p->kind == FIGDEF_HISTORY ? 1 : 2;
    const size_t n = p->ncurves * p->nq;
    sbuf_puts(gp, "plot \\\n");
    if (p->kind == FIGDEF_MONTECARLO && p->normalize)
        sbuf_puts(gp, "  1 with lines lw 1.5 lc rgb \"#000000\" title \"equivalent linearization\", \\\n");
    for (size_t i = 0; i < n; i++) {
        const size_t ci = i / p->nq, q = i % p->nq, col = 2 + i * per;
        const size_t style = p->nq > 1 ? q : ci;
        /* the curve's own colour when its definition gives one (c=N) */
        const figdef_style *cs = &p->curves[ci].style;
        const char *lc = p->nq == 1 && cs->colour > 0 ? colour_of(cs->colour - 1)
                                                      : colour[style % 8];
        char title[2 * FIGDEF_TEXT];
        if (p->nq > 1 && p->ncurves > 1)
            snprintf(title, sizeof title, "%s, %s", p->curves[ci].legend, p->q[q]);
        else if (p->nq > 1)
            snprintf(title, sizeof title, "%s", p->q[q]);
        else
            snprintf(title, sizeof title, "%s", p->curves[ci].legend);
        char t2[2 * FIGDEF_TEXT + 64];
        if (p->kind == FIGDEF_MONTECARLO && p->normalize) {
            sbuf_printf(gp,
                        "  \"%s.dat\" using 1:($%zu/$%zu):($%zu/$%zu):($%zu/$%zu) with yerrorlines "
                        "lw 1.5 dt %s lc rgb \"%s\" pt %d ps 0.7 title ",
                        p->id, col + 1, col, col + 2, col, col + 3, col, dash[style % 8], lc,
                        marker[style % 8]);
            snprintf(t2, sizeof t2, "%s: Monte Carlo / EL, 95%% interval", title);
            gp_string(gp, t2);
        } else if (p->kind == FIGDEF_MONTECARLO) {
            sbuf_printf(gp, "  \"%s.dat\" using 1:%zu with lines lw 1.5 dt %s lc rgb \"%s\" title ",
                        p->id, col, dash[style % 8], lc);
            snprintf(t2, sizeof t2, "%s: equivalent linearization", title);
            gp_string(gp, t2);
            sbuf_printf(gp, ", \\\n  \"%s.dat\" using 1:%zu:%zu:%zu with yerrorbars lc rgb \"%s\" "
                            "pt %d ps 0.7 title ",
                        p->id, col + 1, col + 2, col + 3, lc, marker[style % 8]);
            snprintf(t2, sizeof t2, "%s: Monte Carlo, 95%% interval", title);
            gp_string(gp, t2);
        } else if (p->kind == FIGDEF_HISTORY) {
            /* histories are dense: solid unless the curve asks for a dash
               (d=N), told apart in grey print by a light and a dark colour */
            const int d = cs->dash > 0 ? cs->dash - 1 : (cs->colour > 0 ? 0 : (int)style);
            sbuf_printf(gp, "  \"%s.dat\" using 1:%zu with lines lw %s dt %s lc rgb \"%s\" title ",
                        p->id, col, ci ? "1.0" : "0.9", dash[d % 8], lc);
            gp_string(gp, title);
        } else {
            sbuf_printf(gp, "  \"%s.dat\" using 1:%zu with linespoints lw 1.5 lc rgb \"%s\" "
                            "pt %d ps 0.7 title ",
                        p->id, col, lc, marker[style % 8]);
            snprintf(t2, sizeof t2, "%s, record", title);
            gp_string(gp, t2);
            /* the prediction dashed, with the open form of the curve's
               marker at every third point: apart from the other curves'
               in grey print too */
            sbuf_printf(gp, ", \\\n  \"%s.dat\" using 1:%zu with linespoints lw 1.5 dt 2 pt %d "
                            "ps 0.6 pi 3 lc rgb \"%s\" title ",
                        p->id, col + 1, marker[(style + 4) % 8], lc);
            snprintf(t2, sizeof t2, "%s, predicted", title);
            gp_string(gp, t2);
        }
        sbuf_puts(gp, i + 1 == n ? "\n" : ", \\\n");
    }
}

/* mcmap: the statistic over x and y as a grey map, its contours at the
   levels dashed one by one, with a legend of the levels. */
static void map_plot(const figdef_panel *p, sbuf *gp)
{
    sbuf_puts(gp, "set palette defined (0 \"#ffffff\", 1 \"#d9d9d9\", 2 \"#969696\", 3 \"#525252\")\n");
    sbuf_puts(gp, "set colorbox vertical user origin graph 1.03, graph 0 size graph 0.04, graph 1\n");
    if (p->zlabel[0]) {
        sbuf_puts(gp, "set cblabel ");
        gp_string(gp, p->zlabel);
        sbuf_puts(gp, "\n");
    }
    sbuf_puts(gp, "set rmargin at screen 0.70\n");
    /* room between the contour entries: the narrow panels' key is otherwise
       set at the text's own width, and the lines run into the next label */
    sbuf_puts(gp, "set key width 1.5 samplen 2\n");
    sbuf_puts(gp, "set contour base\nset cntrparam levels discrete ");
    for (size_t i = 0; i < p->nlevels; i++)
        sbuf_printf(gp, "%s%.17g", i ? ", " : "", p->levels[i]);
    sbuf_printf(gp, "\nunset surface\nset table $cont\nsplot \"%s.dat\" using 1:2:3\nunset table\n"
                    "unset contour\n",
                p->id);
    sbuf_printf(gp, "plot \"%s.dat\" using 1:2:3 with image notitle", p->id);
    for (size_t i = 0; i < p->nlevels; i++) {
        char t[64];
        snprintf(t, sizeof t, "%g %%", 100.0 * p->levels[i]);
        /* the table writes each level to 6 digits: 1e-5 of it tells them apart */
        sbuf_printf(gp, ", \\\n  $cont using 1:(abs($3 - %.17g) <= 1e-5 * abs(%.17g) ? $2 : NaN) "
                        "with lines lw 2 dt %s lc rgb \"#000000\" title ",
                    p->levels[i], p->levels[i], dash[i % 8]);
        gp_string(gp, t);
    }
    sbuf_puts(gp, "\n");
}

/* Characters of UTF-8 text s as printed: its enhanced-text markup (_ ^ {
   }) left out. */
static size_t text_chars(const char *s)
{
    size_t n = 0;
    for (; *s; s++)
        n += ((unsigned char)*s & 0xc0) != 0x80 && !strchr("_^{}", *s);
    return n;
}

/* The legend's columns: as many entries of the longest text as fit the
   panel's width, each the text (about 0.55 em a character of DejaVu Sans)
   and its sample line and gaps (about 5 em), 1 to 4; gnuplot warns, which
   rfbi takes as a failure, when the titles do not fit the columns asked. */
static int key_columns(const figdef_file *f, const figdef_panel *p)
{
    size_t longest = 0;
    /* the nonlinear kinds append to each legend: ", predicted" and the like */
    const size_t extra = p->kind == FIGDEF_PEAKS ? 11 : p->kind == FIGDEF_MONTECARLO ? 30 : 0;
    for (size_t c = 0; c < p->ncurves; c++) {
        const size_t n = text_chars(p->curves[c].legend) + extra;
        longest = n > longest ? n : longest;
    }
    for (size_t k = 0; k < p->nkeys; k++) {
        const size_t n = text_chars(p->keys[k].text);
        longest = n > longest ? n : longest;
    }
    /* the dash entries of several quantities or statistics: "σ_{y5}", "p84" */
    longest = longest < 8 ? 8 : longest;
    const double em = FIGDEF_FONT_PT, width_pt = f->width_cm / 2.54 * 72.0;
    const int cols = (int)(width_pt / (0.55 * em * (double)longest + 5.0 * em));
    return cols < 1 ? 1 : cols > 4 ? 4 : cols;
}

int gnuplot_script(const figdef_file *f, const figdef_panel *p, const double *x, size_t nx,
                   sbuf *gp)
{
    if (!f || !p || !gp)
        return RFBI_EINVAL;
    sbuf_printf(gp, "# gnuplot script for panel %s of %s, written by rfbi figures from ", p->id,
                f->id);
    gp_comment(gp, f->path);
    sbuf_puts(gp, ".\n# ");
    gp_comment(gp, p->title);
    sbuf_printf(gp, "\n# Plots %s.dat; writes out.png and out.pdf (out = \"%s\" unless set), "
                    "%.1f x %.1f cm as printed, text %g pt.\n",
                p->id, p->id, f->width_cm, f->height_cm, FIGDEF_FONT_PT);
    sbuf_printf(gp, "if (!exists(\"out\")) out = \"%s\"\n", p->id);
    sbuf_puts(gp, "set encoding utf8\n");
    /* the PNG at PNG_PPI of the printed size, the PDF at the printed size.
       gnuplot 5.4's cairo terminals set a font of P points at P/96 inch (and
       pdfcairo at half that by default): fontscale 72/96 makes the PDF's
       text P points on the page (pdftotext -bbox measures it: an 8 pt
       DejaVu Sans line box is 9.3 pt), and PNG_PPI/96 makes the PNG's the
       same size at its resolution */
    const double px = PNG_PPI / 2.54;
    sbuf_printf(gp, "set terminal pngcairo size %.0f,%.0f enhanced font \"DejaVu Sans,%g\" "
                    "fontscale %.17g linewidth 1.2\n",
                f->width_cm * px, f->height_cm * px, FIGDEF_FONT_PT, PNG_PPI / CAIRO_PPI);
    sbuf_puts(gp, "set output out.\".png\"\nset xlabel ");
    gp_string(gp, p->xlabel[0] ? p->xlabel : p->x);
    sbuf_puts(gp, "\nset ylabel ");
    gp_string(gp, p->kind == FIGDEF_MCMAP && !p->ylabel[0] ? p->y : p->ylabel);
    sbuf_puts(gp, "\n");
    /* the range, with a margin so that no marker sits on an axis line */
    if (p->xlog) {
        sbuf_printf(gp, "set logscale x\nset xrange [%.17g:%.17g]\n", p->start, p->stop);
    } else if (p->kind != FIGDEF_HISTORY && p->kind != FIGDEF_MCMAP) {
        const double span = p->stop - p->start;
        sbuf_printf(gp, "set xrange [%.17g:%.17g]\n", p->start - 0.02 * span,
                    p->stop + 0.02 * span);
    } else {
        sbuf_printf(gp, "set xrange [%.17g:%.17g]\n", p->start, p->stop);
    }
    if (p->kind == FIGDEF_MCMAP)
        sbuf_printf(gp, "set yrange [%.17g:%.17g]\n", p->ystart, p->ystop);
    if (p->ylog)
        sbuf_printf(gp, "set logscale y\nset format y \"10^{/=%g %%L}\"\n", FIGDEF_SUB_PT);
    sbuf_puts(gp, "set grid lw 0.5 lc rgb \"#c8c8c8\"\n");
    /* the legend above the plot, so the plot keeps the panel's width */
    const int cols = key_columns(f, p);
    sbuf_printf(gp, "set key outside top center horizontal Left reverse maxcols %d samplen 2.5 "
                    "spacing 1.0 width -1 font \",%g\"\n",
                cols, FIGDEF_FONT_PT);
    if (p->keytitle[0]) {
        sbuf_puts(gp, "set key title ");
        gp_string(gp, p->keytitle);
        sbuf_puts(gp, "\n");
    }
    sbuf_puts(gp, "set border lw 1\nset tics out nomirror scale 0.6\n");
    if (p->kind == FIGDEF_MCMAP)
        map_plot(p, gp);
    else if (p->kind == FIGDEF_MONTECARLO || p->kind == FIGDEF_HISTORY || p->kind == FIGDEF_PEAKS)
        lines_nonlinear(p, gp);
    else {
        /* the definition's own grid when the rows' x are not given */
        double *own = NULL;
        if (!x) {
            nx = p->npoints;
            own = malloc((nx ? nx : 1) * sizeof *own);
            if (!own)
                return RFBI_ENOMEM;
            for (size_t i = 0; i < nx; i++)
                own[i] = p->kind == FIGDEF_PSD || p->kind == FIGDEF_MCPSD
                             ? p->start + (double)i * p->step
                             : sweep_axis_value(&p->axis, i);
            x = own;
        }
        lines_plot(p, x, nx, gp);
        free(own);
    }
    sbuf_printf(gp, "set terminal pdfcairo size %.2fcm,%.2fcm enhanced font \"DejaVu Sans,%g\" "
                    "fontscale %.17g linewidth 1.2\n",
                f->width_cm, f->height_cm, FIGDEF_FONT_PT, 72.0 / CAIRO_PPI);
    sbuf_puts(gp, "set output out.\".pdf\"\nreplot\nunset output\n");
    return sbuf_status(gp);
}

int gnuplot_run(const char *dir, const char *script, const char *outbase, char *err,
                     size_t errlen)
{
    int pfd[2];
    if (pipe(pfd) != 0) {
        snprintf(err, errlen, "cannot run gnuplot: %s", strerror(errno));
        return RFBI_EIO;
    }
    char expr[512];
    snprintf(expr, sizeof expr, "out='%s'", outbase);
    pid_t pid = fork();
    if (pid < 0) {
        close(pfd[0]);
        close(pfd[1]);
        snprintf(err, errlen, "cannot run gnuplot: %s", strerror(errno));
        return RFBI_EIO;
    }
    if (pid == 0) {
        close(pfd[0]);
        dup2(pfd[1], 2);
        int devnull = open("/dev/null", O_WRONLY);
        if (devnull >= 0)
            dup2(devnull, 1);
        if (chdir(dir) != 0)
            _exit(126);
        setenv("TZ", "UTC", 1); /* a fixed length for cairo's /CreationDate */
        execlp("gnuplot", "gnuplot", "-e", expr, script, (char *)NULL);
        _exit(127);
    }
    close(pfd[1]);
    char msg[1024];
    size_t len = 0;
    ssize_t n;
    while ((n = read(pfd[0], msg + len, sizeof msg - 1 - len)) > 0 && len < sizeof msg - 1)
        len += (size_t)n;
    char sink[256];
    while (read(pfd[0], sink, sizeof sink) > 0)
        ;
    msg[len] = '\0';
    close(pfd[0]);
    int ws = 0;
    waitpid(pid, &ws, 0);
    if (!WIFEXITED(ws) || WEXITSTATUS(ws) != 0 || len > 0) {
        char *nl = strchr(msg, '\n');
        if (nl)
            *nl = '\0';
        if (WIFEXITED(ws) && WEXITSTATUS(ws) == 127)
            snprintf(err, errlen, "gnuplot is not installed (run make deps)");
        else
            snprintf(err, errlen, "gnuplot failed on %s/%s: %s", dir, script,
                     len ? msg : "no message");
        return RFBI_EIO;
    }
    char pdf[4096];
    snprintf(pdf, sizeof pdf, "%s/%s.pdf", dir, outbase);
    if (gnuplot_pdf_date(pdf) != RFBI_OK) {
        snprintf(err, errlen, "%s: cannot set its /CreationDate from SOURCE_DATE_EPOCH", pdf);
        return RFBI_EIO;
    }
    return RFBI_OK;
}

int gnuplot_pdf_date(const char *path)
{
    const char *sde = getenv("SOURCE_DATE_EPOCH");
    if (!sde || !*sde)
        return RFBI_OK;
    char *end;
    errno = 0;
    const long long v = strtoll(sde, &end, 10);
    if (errno || *end || v < 0)
        return RFBI_EINVAL;
    const time_t t = (time_t)v;
    struct tm tm;
    char date[32];
    if (!gmtime_r(&t, &tm) || !strftime(date, sizeof date, "D:%Y%m%d%H%M%S", &tm))
        return RFBI_EINVAL;
    FILE *fp = fopen(path, "r+b");
    if (!fp)
        return RFBI_EIO;
    /* the Info dictionary is near the end: read the file, find the key */
    sbuf sb;
    sbuf_init(&sb);
    int st = sbuf_read(&sb, fp);
    const char key[] = "/CreationDate (";
    const char *text = sbuf_text(&sb), *hit = NULL;
    for (size_t i = 0; st == RFBI_OK && i + sizeof key - 1 <= sb.len; i++)
        if (memcmp(text + i, key, sizeof key - 1) == 0)
            hit = text + i + sizeof key - 1;
    const char *close = hit ? memchr(hit, ')', sb.len - (size_t)(hit - text)) : NULL;
    const size_t len = close ? (size_t)(close - hit) : 0;
    /* the same length keeps every xref offset valid: D:YYYYMMDDHHMMSS then Z
       (TZ=UTC) or +00'00 */
    if (st == RFBI_OK && close && (len == 17 || len == 22)) {
        strcat(date, len == 17 ? "Z" : "+00'00");
        if (fseek(fp, (long)(hit - text), SEEK_SET) != 0 || fwrite(date, 1, len, fp) != len)
            st = RFBI_EIO;
    } else if (st == RFBI_OK && close) {
        st = RFBI_EFORMAT;
    }
    if (fclose(fp) != 0 && st == RFBI_OK)
        st = RFBI_EIO;
    sbuf_free(&sb);
    return st;
}
