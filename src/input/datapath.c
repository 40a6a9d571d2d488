/*
 * datapath.c — THE SEARCH of datapath.h: the records folder from the key,
 * the environment, or the place of the running code (dladdr on an object of
 * this file; /proc/self/exe when that object lies in the main program,
 * whose dladdr name is only its argv[0]).
 */
#define _GNU_SOURCE
#include "input/datapath.h"
#include "core/errors.h"

#include <dlfcn.h>
#include <limits.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/auxv.h>
#include <sys/stat.h>
#include <unistd.h>

#define DATAPATH_MAX 4096
#define DATAPATH_UP 3 /* parents of the code's folder searched for its source tree */

static const char datapath_anchor = 0; /* an address inside this object file */

/* The folder of the file that holds this code, into dir (size bytes). */
static int find_code_folder(char *dir, size_t size)
{
    Dl_info self, prog;
    char file[DATAPATH_MAX];
    const void *phdr = (const void *)(unsigned long)getauxval(AT_PHDR);
    int in_main = 1;
    if (dladdr(&datapath_anchor, &self) && self.dli_fname && phdr && dladdr(phdr, &prog))
        in_main = self.dli_fbase == prog.dli_fbase;
    if (in_main) {
        const ssize_t n = readlink("/proc/self/exe", file, sizeof file - 1);
        if (n <= 0)
            return RFBI_EIO;
        file[n] = '\0';
    } else if (!realpath(self.dli_fname, file)) {
        return RFBI_EIO;
    }
    char *slash = strrchr(file, '/');
    if (!slash)
        return RFBI_EIO;
    *slash = '\0';
    const int w = snprintf(dir, size, "%s", file[0] ? file : "/");
    return w > 0 && (size_t)w < size ? RFBI_OK : RFBI_EIO;
}

/* The code's folder, found once (it cannot move while the code runs): the
   search runs for every record query's cache key, so no readlink or dladdr
   there. */
static char code_dir[DATAPATH_MAX];
static int code_status = RFBI_EIO;
static pthread_once_t code_once = PTHREAD_ONCE_INIT;

static void code_init(void) { code_status = find_code_folder(code_dir, sizeof code_dir); }

static int code_folder(char *dir, size_t size)
{
    pthread_once(&code_once, code_init);
    if (code_status != RFBI_OK)
        return code_status;
    const int w = snprintf(dir, size, "%s", code_dir);
    return w > 0 && (size_t)w < size ? RFBI_OK : RFBI_EIO;
}

static int is_file(const char *path)
{
    struct stat sb;
    return stat(path, &sb) == 0 && S_ISREG(sb.st_mode);
}

/* Try dir/name: 1 found (path set), 0 not, -1 too long.  Appends dir to the
   list of places tried. */
static int try_folder(const char *what, const char *dir, const char *name, char *path,
                      size_t size, char *tried, size_t triedlen)
{
    const int w = snprintf(path, size, "%s/%s", dir, name);
    if (w < 0 || (size_t)w >= size)
        return -1;
    if (is_file(path))
        return 1;
    const size_t used = strlen(tried);
    if (used < triedlen)
        snprintf(tried + used, triedlen - used, "%s%s %s", used ? "; " : "", what, dir);
    return 0;
}

int datapath_record(const char *dir, const char *name, char *path, size_t size, char *err,
                    size_t errlen)
{
    if (!name || !*name || !path || !size)
        return RFBI_EINVAL;
    if (strchr(name, '/')) {
        const int w = snprintf(path, size, "%s", name);
        return w >= 0 && (size_t)w < size ? RFBI_OK : RFBI_EINVAL;
    }
    char tried[2 * DATAPATH_MAX] = "";
    int got = 0;
    if (dir && *dir)
        got = try_folder("records=", dir, name, path, size, tried, sizeof tried);
    const char *env = getenv(DATAPATH_RECORDS_ENV);
    if (got == 0 && env && *env)
        got = try_folder(DATAPATH_RECORDS_ENV, env, name, path, size, tried, sizeof tried);
    char code[DATAPATH_MAX], up[DATAPATH_MAX], marker[DATAPATH_MAX + 32];
    const int have_code = code_folder(code, sizeof code) == RFBI_OK;
    if (got == 0 && have_code) {
        snprintf(up, sizeof up, "%s", code);
        for (int k = 0; k <= DATAPATH_UP; k++) {
            snprintf(marker, sizeof marker, "%s/src/api/rfbi.h", up);
            if (is_file(marker)) {
                char d[DATAPATH_MAX + 32];
                snprintf(d, sizeof d, "%s/../shared/data/records", up);
                got = try_folder("the source tree's", d, name, path, size, tried, sizeof tried);
                break;
            }
            char *slash = strrchr(up, '/');
            if (!slash || slash == up)
                break;
            *slash = '\0';
        }
    }
    if (got == 0 && have_code) {
        char d[DATAPATH_MAX + 32];
        snprintf(d, sizeof d, "%s/../share/rfbi/records", code);
        got = try_folder("the installed", d, name, path, size, tried, sizeof tried);
    }
    if (got < 0)
        return RFBI_EINVAL;
    if (got == 0) {
        if (err && errlen)
            snprintf(err, errlen,
                     "record %s: not found (tried %s%s); set records= or %s to the folder that "
                     "holds it",
                     name, tried, have_code ? "" : "; the program's own folder is unknown",
                     DATAPATH_RECORDS_ENV);
        return RFBI_EIO;
    }
    return RFBI_OK;
}
