/*
 * swapdirs_main.c — the swapdirs program: exchange two paths in one atomic
 * step (renameat2 with RENAME_EXCHANGE), so that `make report` replaces
 * report/ by the folder it built, as a whole or not at all.
 *
 *   swapdirs A B      exit 0 swapped; 1 not (the reason on one line); 2 usage
 *
 * A file system without RENAME_EXCHANGE is an error, never a half-done
 * swap: the caller keeps both folders as they were.
 */
#define _GNU_SOURCE /* renameat2 */
#include <errno.h>
#include <fcntl.h>
#include <stdio.h>
#include <string.h>

int main(int argc, char **argv)
{
    if (argc != 3) {
        fputs("usage: swapdirs A B (exchange the two paths atomically)\n", stderr);
        return 2;
    }
    if (renameat2(AT_FDCWD, argv[1], AT_FDCWD, argv[2], RENAME_EXCHANGE) != 0) {
        fprintf(stderr, "swapdirs: cannot exchange %s and %s: %s\n", argv[1], argv[2],
                strerror(errno));
        return 1;
    }
    return 0;
}
