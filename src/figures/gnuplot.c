/*
 * gnuplot.c — the gnuplot script of a panel and its running; see gnuplot.h.
 */
#include "figures/gnuplot.h"
#include "core/errors.h"

#include <errno.h>
#include <fcntl.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

/* Append s as a gnuplot double-quoted string: '"' and '\\' escaped with a
   backslash; the backquote, which gnuplot runs as a shell command even
   inside double quotes, and every control byte as an octal escape (\140),
   which gnuplot reads back as the byte and never runs. */
static void gp_string(sbuf *gp, const char *s)
{
    sbuf_puts(gp, "\"");
    for (; *s; s++) {
        const unsigned char c = (unsigned char)*s;
        if (c == '"' || c == '\\')
            sbuf_puts(gp, "\\");
        if (c == '`' || c < 0x20 || c == 0x7f)
            sbuf_printf(gp, "\\%03o", c);
        else
            sbuf_append(gp, s, 1);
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

/* The plot command of the nonlinear kinds.  montecarlo: per curve and
   quantity the EL sigma as a line and the Monte Carlo sigma with its interval
   as points with bars (normalize: sigma_mc / sigma_el, and the line 1);
   history: lines; peaks: the record's peaks as points on a line, the
   predicted peaks dashed in the same colour. */
static void lines_nonlinear(const figdef_panel *p, sbuf *gp, const char *const *colour,
                                 const char *const *dash, const int *marker)
{
    const size_t per = p->kind == FIGDEF_MONTECARLO ? 4 : p->kind == FIGDEF_HISTORY ? 1 : 2;
    const size_t n = p->ncurves * p->nq;
    sbuf_puts(gp, "plot \\\n");
    if (p->kind == FIGDEF_MONTECARLO && p->normalize)
        sbuf_puts(gp, "  1 with lines lw 1.5 lc rgb \"#000000\" title \"equivalent linearization\", \\\n");
    for (size_t i = 0; i < n; i++) {
        const size_t ci = i / p->nq, q = i % p->nq, col = 2 + i * per;
        const size_t style = p->nq > 1 ? q : ci;
        const char *lc = colour[style % 8];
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
                        "lw 1.5 dt %s lc rgb \"%s\" pt %d ps 1.3 title ",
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
                            "pt %d ps 1.3 title ",
                        p->id, col + 1, col + 2, col + 3, lc, marker[style % 8]);
            snprintf(t2, sizeof t2, "%s: Monte Carlo, 95%% interval", title);
            gp_string(gp, t2);
        } else if (p->kind == FIGDEF_HISTORY) {
            sbuf_printf(gp, "  \"%s.dat\" using 1:%zu with lines lw %s dt %s lc rgb \"%s\" title ",
                        p->id, col, ci ? "1.2" : "0.9", dash[style % 8], lc);
            gp_string(gp, title);
        } else {
            sbuf_printf(gp, "  \"%s.dat\" using 1:%zu with linespoints lw 1.5 lc rgb \"%s\" "
                            "pt %d ps 1.1 title ",
                        p->id, col, lc, marker[style % 8]);
            snprintf(t2, sizeof t2, "%s: under the record", title);
            gp_string(gp, t2);
            sbuf_printf(gp, ", \\\n  \"%s.dat\" using 1:%zu with lines lw 1.5 dt 2 lc rgb \"%s\" "
                            "title ",
                        p->id, col + 1, lc);
            snprintf(t2, sizeof t2, "%s: predicted (peak factor x {/Symbol s}_{EL})", title);
            gp_string(gp, t2);
        }
        sbuf_puts(gp, i + 1 == n ? "\n" : ", \\\n");
    }
}

int gnuplot_script(const figdef_file *f, const figdef_panel *p, sbuf *gp)
{
    if (!f || !p || !gp)
        return RFBI_EINVAL;
    /* Okabe-Ito colours, distinguishable by most colour-blind readers, and a
       dash pattern per curve so that curves stay apart in grey print. */
    static const char *const colour[] = {"#0072B2", "#D55E00", "#009E73", "#CC79A7",
                                         "#E69F00", "#56B4E9", "#000000", "#8C564B"};
    sbuf_printf(gp, "# gnuplot script for panel %s of %s, written by rfbi figures from ", p->id,
                f->id);
    gp_comment(gp, f->path);
    sbuf_puts(gp, ".\n# ");
    gp_comment(gp, p->title);
    sbuf_printf(gp, "\n# Plots %s.dat; writes out.png and out.pdf (out = \"%s\" unless set).\n",
                p->id, p->id);
    sbuf_printf(gp, "if (!exists(\"out\")) out = \"%s\"\n", p->id);
    sbuf_puts(gp, "set encoding utf8\n");
    sbuf_puts(gp, "set terminal pngcairo size 1200,800 enhanced font \"DejaVu Sans,17\" linewidth 2\n");
    sbuf_puts(gp, "set output out.\".png\"\n");
    sbuf_puts(gp, "set title ");
    gp_string(gp, p->title);
    sbuf_puts(gp, " font \",15\"\nset xlabel ");
    gp_string(gp, p->xlabel[0] ? p->xlabel : p->x);
    sbuf_puts(gp, "\nset ylabel ");
    gp_string(gp, p->ylabel);
    sbuf_puts(gp, "\n");
    /* the range, with a margin so that no marker sits on an axis line; tics
       from the range's start (no tic below it), about eight of them */
    if (p->xlog) {
        sbuf_printf(gp, "set logscale x\nset xrange [%.17g:%.17g]\n", p->start, p->stop);
    } else if (p->kind != FIGDEF_HISTORY) {
        const double span = p->stop - p->start;
        /* gnuplot's own tics at round values; none falls outside the range */
        sbuf_printf(gp, "set xrange [%.17g:%.17g]\n", p->start - 0.02 * span,
                    p->stop + 0.02 * span);
    } else {
        sbuf_printf(gp, "set xrange [%.17g:%.17g]\n", p->start, p->stop);
    }
    if (p->ylog)
        sbuf_puts(gp, "set logscale y\nset format y \"10^{%L}\"\n");
    sbuf_puts(gp, "set grid lw 0.5 lc rgb \"#c0c0c0\"\n");
    /* the legend below the plot, so the plot keeps the panel's width */
    sbuf_puts(gp, "set key outside top center horizontal Left reverse samplen 3 spacing 1.1 "
                  "maxcols 3 font \",13\"\n");
    sbuf_puts(gp, "set border lw 1\nset tics out nomirror\n");
    /* ... and a marker per curve every tenth of the range, so that even
       same-dash curves (several quantities per curve) differ in grey */
    static const char *const dash[] = {"1", "2", "3", "4", "5", "(18,6,3,6)", "(3,3)",
                                       "(24,4,4,4,4,4)"};
    static const int marker[] = {7, 5, 9, 13, 6, 4, 8, 12};
    const size_t every = p->npoints / 10 > 1 ? p->npoints / 10 : 1;
    if (p->kind == FIGDEF_MONTECARLO || p->kind == FIGDEF_HISTORY || p->kind == FIGDEF_PEAKS) {
        lines_nonlinear(p, gp, colour, dash, marker);
        sbuf_puts(gp, "set terminal pdfcairo size 4.8in,3.4in enhanced font \"DejaVu Sans,9\" "
                      "linewidth 1.5\n");
        sbuf_puts(gp, "unset title\nset key font \",8\"\n");
        sbuf_puts(gp, "set output out.\".pdf\"\nreplot\nunset output\n");
        return sbuf_status(gp);
    }
    sbuf_printf(gp, "plot \\\n");
    size_t col = 2;
    for (size_t ci = 0; ci < p->ncurves; ci++)
        for (size_t q = 0; q < p->nq; q++, col++) {
            const char *dt = p->nq > 1 ? dash[q % 8] : dash[ci % 8];
            sbuf_printf(gp,
                        "  \"%s.dat\" using 1:%zu with linespoints lw 1.5 dt %s lc rgb \"%s\" "
                        "pt %d ps 1.1 pi %zu ",
                        p->id, col, dt, colour[ci % 8], marker[ci % 8], every);
            /* several quantities per curve: one legend entry per curve (the
               panel's title says which dash is which quantity) */
            if (q > 0) {
                sbuf_puts(gp, "notitle");
            } else {
                sbuf_puts(gp, "title ");
                gp_string(gp, p->curves[ci].legend);
            }
            sbuf_puts(gp, (ci + 1 == p->ncurves && q + 1 == p->nq) ? "\n" : ", \\\n");
        }
    sbuf_puts(gp, "set terminal pdfcairo size 4.8in,3.4in enhanced font \"DejaVu Sans,9\" linewidth 1.5\n");
    sbuf_puts(gp, "unset title\nset key font \",8\"\n");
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
