/*
 * cmd_fig1.c — rfbi fig1: the schematic of Fig. 1 (cairo), PNG and PDF,
 * drawn by the rfbi-fig1 program beside rfbi (fig1_main.c), so that rfbi
 * itself never loads cairo.
 */
#include "cli/args.h"
#include "cli/commands.h"
#include "core/errors.h"

#include <errno.h>
#include <spawn.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <unistd.h>

extern char **environ;

/* Run rfbi-fig1 N PNG PDF and wait for it: 0, or CLI_EXIT_NUMERIC having
   said why (rfbi-fig1 says its own errors). */
static int draw(long N, const char *png, const char *pdf)
{
    char prog[4200], n[8];
    if (cli_sibling("rfbi-fig1", prog, sizeof prog) != 0)
        return cli_fail("fig1: cannot find the rfbi-fig1 program beside rfbi");
    snprintf(n, sizeof n, "%ld", N);
    char *argv[] = {prog, n, (char *)png, (char *)pdf, NULL};
    pid_t pid;
    const int err = posix_spawn(&pid, prog, NULL, NULL, argv, environ);
    if (err != 0)
        return cli_fail("fig1: cannot run %s: %s", prog, strerror(err));
    int ws;
    while (waitpid(pid, &ws, 0) < 0)
        if (errno != EINTR)
            return cli_fail("fig1: lost %s: %s", prog, strerror(errno));
    if (WIFSIGNALED(ws))
        return cli_fail("fig1: %s ended by signal %d", prog, WTERMSIG(ws));
    return WIFEXITED(ws) && WEXITSTATUS(ws) == 0 ? 0 : CLI_EXIT_NUMERIC;
}

static const cli_command command = {
    "fig1",
    "usage: rfbi fig1 [--out DIR] [N=5]\n\n"
    "Draws the schematic of Fig. 1, an N-story shear building (1..12 stories) on\n"
    "the R-FBI, to DIR/fig1.png and DIR/fig1.pdf (default DIR: the current folder).\n",
    CLI_OPT_OUT,
    0,
    CLI_TABLE,
    "",
    0,
};

int cmd_fig1(int argc, char **argv)
{
    /* parse: the schematic's own N (1..12), not a configuration */
    cli_args a;
    cli_parse(&command, argc, argv, &a);
    const char *out = a.out ? a.out : ".";
    long N = 5;
    for (int i = 0; i < a.noperands; i++) {
        const char *arg = a.operands[i];
        if (strncmp(arg, "N=", 2) != 0)
            cli_die("command line: argument '%s': rfbi fig1 takes --out DIR and N=", arg);
        if (i > 0)
            cli_die("command line: argument '%s': key 'N' is given twice", arg);
        char *end;
        N = strtol(arg + 2, &end, 10);
        if (!arg[2] || *end || N < 1 || N > 12)
            cli_die("command line: argument '%s': key 'N': the schematic draws 1..12 stories",
                    arg);
    }
    cli_ensure_dir(out);

    /* draw into a staging folder of this run's own, then rename both files
       into place: the old ones stay until the new ones are whole */
    char stage[4096], png[4200], pdf[4200], to[4200];
    if (snprintf(stage, sizeof stage, "%s/.fig1.XXXXXX", out) >= (int)sizeof stage ||
        !mkdtemp(stage))
        return cli_fail("cannot write in %s", out);
    snprintf(png, sizeof png, "%s/fig1.png", stage);
    snprintf(pdf, sizeof pdf, "%s/fig1.pdf", stage);
    const double t0 = cli_seconds();
    int rc = draw(N, png, pdf);
    snprintf(to, sizeof to, "%s/fig1.png", out);
    if (rc == 0 && rename(png, to) != 0)
        rc = cli_fail("cannot write %s", to);
    snprintf(to, sizeof to, "%s/fig1.pdf", out);
    if (rc == 0 && rename(pdf, to) != 0)
        rc = cli_fail("cannot write %s", to);
    remove(png);
    remove(pdf);
    rmdir(stage);
    if (rc != 0)
        return rc;
    fprintf(stderr, "rfbi: fig1: schematic in %.2f s\n", cli_seconds() - t0);
    return 0;
}
