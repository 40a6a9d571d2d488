/*
 * datapath.h — where rfbi finds its data (recorded ground motions) from any
 * working folder: one documented search, the same for every command, for
 * `make report`, for the library and for the Python binding (issue #27
 * item 7, issue #28 item 1).
 *
 * THE SEARCH for a record named NAME (a name without '/'; a name with one is
 * a path, relative to the working folder, used as it is):
 *   1. the folder the key records= names, when it is given;
 *   2. the folder the environment variable RFBI_RECORDS names, when set;
 *   3. beside the running code, with D the folder of librfbi.so, or of the
 *      program when the library is linked into it: S/../shared/data/records,
 *      S the source tree D was built in (the nearest of D and its first
 *      three parents that holds src/api/rfbi.h: a clone with ../shared
 *      beside it), then D/../share/rfbi/records (an installed prefix, which
 *      `make install RECORDS=DIR` fills from the user's own folder).
 * The first folder holding a regular file NAME wins; when none does, the
 * error names every place tried.  The working folder itself is never
 * searched.
 */
#ifndef RFBI_DATAPATH_H
#define RFBI_DATAPATH_H

#include <stddef.h>

/* The environment variable of step 2. */
#define DATAPATH_RECORDS_ENV "RFBI_RECORDS"

/*
 * The file of the record `name` by THE SEARCH above.  dir: the key
 * records= (NULL or "" when not given).  On success path (size bytes) holds
 * the file's path and RFBI_OK is returned.  Errors: RFBI_EIO (no folder of
 * the search holds it: err names each place tried, in order), RFBI_EINVAL
 * (NULL arguments, an empty name, or a path longer than size).  Reads the
 * environment and the file system; allocates nothing.
 */
int datapath_record(const char *dir, const char *name, char *path, size_t size, char *err,
                    size_t errlen);

#endif
