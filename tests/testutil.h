/*
 * testutil.h — helpers shared by the cmocka tests: relative comparison with
 * a readable failure message, and running the rfbi program (RFBI_BIN, set by
 * the Makefile) with its stdout, stderr and exit status captured.
 * Header-only (static functions) so each test stays one file.
 */
#ifndef TESTUTIL_H
#define TESTUTIL_H

#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <unistd.h>

/* |got - want| <= rtol |want|, with a message naming what was compared. */
#define assert_rel(got, want, rtol, what)                                                 \
    do {                                                                                  \
        double g_ = (got), w_ = (want);                                                   \
        double e_ = fabs(g_ - w_) / fabs(w_);                                             \
        if (!(e_ <= (rtol)))                                                              \
            fail_msg("%s: got %.17g, want %.17g, relative error %.3e > %.1e", (what), g_, \
                     w_, e_, (double)(rtol));                                             \
    } while (0)

typedef struct {
    int status;       /* exit status, or -1 if it did not exit normally */
    char *out, *err;  /* captured stdout and stderr (NUL-terminated) */
} run_result;

static inline char *slurp_fd(int fd)
{
    size_t cap = 4096, len = 0;
    char *buf = malloc(cap);
    lseek(fd, 0, SEEK_SET);
    for (;;) {
        if (len + 4096 > cap) {
            cap *= 2;
            buf = realloc(buf, cap);
        }
        ssize_t n = read(fd, buf + len, cap - len - 1);
        if (n <= 0)
            break;
        len += (size_t)n;
    }
    buf[len] = '\0';
    return buf;
}

/* Run the rfbi program with argv (NULL-terminated, without argv[0]) and
   input on its standard input (NULL: none, an empty stdin), in the working
   folder cwd (NULL: this one). */
static inline run_result run_rfbi_at(const char *const *args, const char *input, const char *cwd)
{
    const char *given = getenv("RFBI_BIN");
    if (!given)
        given = "build/rfbi";
    char bin[4096];
    if (!realpath(given, bin))
        snprintf(bin, sizeof bin, "%s", given);
    char outp[] = "/tmp/rfbi-test-outXXXXXX", errp[] = "/tmp/rfbi-test-errXXXXXX";
    char inp[] = "/tmp/rfbi-test-inXXXXXX";
    int fo = mkstemp(outp), fe = mkstemp(errp), fi = mkstemp(inp);
    unlink(outp);
    unlink(errp);
    unlink(inp);
    if (input && write(fi, input, strlen(input)) != (ssize_t)strlen(input))
        fi = -1;
    if (fi >= 0)
        lseek(fi, 0, SEEK_SET);
    size_t n = 0;
    while (args[n])
        n++;
    char **argv = calloc(n + 2, sizeof *argv);
    argv[0] = (char *)bin;
    for (size_t i = 0; i < n; i++)
        argv[i + 1] = (char *)args[i];
    fflush(stdout);
    fflush(stderr);
    pid_t pid = fork();
    if (pid == 0) {
        dup2(fo, 1);
        dup2(fe, 2);
        if (fi >= 0)
            dup2(fi, 0);
        if (cwd && chdir(cwd) != 0)
            _exit(126);
        execv(bin, argv);
        _exit(127);
    }
    int ws = 0;
    waitpid(pid, &ws, 0);
    run_result r;
    r.status = WIFEXITED(ws) ? WEXITSTATUS(ws) : -1;
    r.out = slurp_fd(fo);
    r.err = slurp_fd(fe);
    close(fo);
    close(fe);
    if (fi >= 0)
        close(fi);
    free(argv);
    return r;
}

static inline run_result run_rfbi_stdin(const char *const *args, const char *input)
{
    return run_rfbi_at(args, input, NULL);
}

/* Run the rfbi program with argv (NULL-terminated, without argv[0]). */
static inline run_result run_rfbi(const char *const *args)
{
    return run_rfbi_stdin(args, NULL);
}

static inline void run_free(run_result *r)
{
    free(r->out);
    free(r->err);
}

/* The whole file at path, NUL-terminated (the caller frees it), or NULL. */
static inline char *slurp_text(const char *path)
{
    FILE *fp = fopen(path, "rb");
    if (!fp)
        return NULL;
    char *s = slurp_fd(fileno(fp));
    fclose(fp);
    return s;
}

/* Number of '\n' in s. */
static inline size_t count_lines(const char *s)
{
    size_t n = 0;
    for (; *s; s++)
        n += *s == '\n';
    return n;
}


/* The cell of column col in the row whose first cell is q of a csv text
   whose header row starts with first (e.g. rfbi montecarlo's "quantity"):
   NaN where the cell is "n/a". */
static inline double csv_cell(const char *csv, const char *first, const char *q, const char *col)
{
    char hk[32];
    snprintf(hk, sizeof hk, "%s,", first);
    const char *h = strstr(csv, hk);
    if (!h)
        fail_msg("no csv header %s", hk);
    size_t k = 0;
    const size_t len = strlen(col);
    while (strncmp(h, col, len) || (h[len] != ',' && h[len] != '\n')) {
        h = strpbrk(h, ",\n");
        if (!h || *h == '\n')
            fail_msg("no column %s", col);
        h++;
        k++;
    }
    char key[40];
    snprintf(key, sizeof key, "\n%s,", q);
    const char *c = strstr(csv, key);
    if (!c)
        fail_msg("no csv row %s", q);
    c++;
    for (size_t j = 0; j < k; j++)
        c = strchr(c, ',') + 1;
    return strncmp(c, "n/a", 3) ? strtod(c, NULL) : NAN;
}

#endif
