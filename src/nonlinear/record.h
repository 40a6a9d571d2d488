/*
 * record.h — recorded ground accelerations: PEER AT2 files and plain
 * columns (time, then one or more acceleration columns), read into m/s^2 at
 * a uniform time step.  The records of ../shared/data/records are read where
 * they are (the path is the caller's), never copied.
 *
 * PEER AT2: four header lines, the fourth "NPTS= n, DT= dt SEC" (the third
 * names the units; g is assumed unless told), then n values in rows.
 * Columns: whitespace-separated numbers, '#' comments; column 1 is time (s),
 * the acceleration column is chosen by number (2 = the first after time);
 * the time step must be uniform: every time within 1% of a step of the grid
 * from the first time to the last (records print float-rounded times such
 * as 64.43999 for 64.44).
 */
#ifndef RECORD_H
#define RECORD_H

#include <stddef.h>

typedef enum { RECORD_AUTO = 0, RECORD_AT2, RECORD_COLUMNS } record_format;

typedef struct {
    size_t n;          /* samples */
    double dt;         /* s */
    double t0;         /* time of the first sample, s */
    double *acc;       /* [n] ground acceleration, m/s^2 (owned) */
    double pga;        /* max |acc|, m/s^2 */
    double t_pga;      /* its time, s */
} record;

/* The factor from a units name to m/s^2: "g", "m/s2" (or "m/s^2"),
   "cm/s2" (or "cm/s^2", "gal").  Errors: RFBI_EINVAL. */
int record_units(const char *name, double *to_si);

/* The limits of a record file: characters of a line, and points. */
#define RECORD_LINE_MAX 4095
#define RECORD_POINTS_MAX 1000000

/* The limits of a record's values (issue #27: every number finite).  An
   acceleration above RECORD_ACC_MAX m/s^2 (about 102 g; the largest ever
   recorded is under 5 g) is a units error, and keeps every product of the
   integration far from overflow.  The step lies in RECORD_DT_MIN..
   RECORD_DT_MAX s: accelerographs sample at 0.001-0.05 s; 1 s is coarser than
   any, 1e-5 s finer than any. */
#define RECORD_ACC_MAX 1000.0
#define RECORD_DT_MIN 1e-5
#define RECORD_DT_MAX 1.0

/*
 * Read path.  fmt RECORD_AUTO: AT2 when the name ends in .AT2/.at2, else
 * columns.  column: the acceleration column (columns format; 0 = 2).
 * to_si: units factor (0 = g).  On error *line is the offending line (0 for
 * the file as a whole) and err says what.  Errors: RFBI_EIO (missing or
 * unreadable, or a folder), RFBI_EFORMAT (no header, a bad NPTS/DT line, a
 * non-number, a value above RECORD_ACC_MAX once scaled to m/s^2, a step
 * outside RECORD_DT_MIN..RECORD_DT_MAX, wrong counts, too
 * few columns, a line whose time step differs by more than 1 % from that of
 * the first two lines, a line longer than RECORD_LINE_MAX characters or
 * holding a NUL byte, more than RECORD_POINTS_MAX points), RFBI_ENOMEM.
 * Memory: 8 bytes a point, and as much again for a columns file's times
 * while it is read.
 */
int record_read(const char *path, record_format fmt, size_t column, double to_si, record **out,
                int *line, char *err, size_t errlen);

/* NULL-safe. */
void record_free(record *r);

/*
 * The significant duration of a record: the time over which the Arias
 * intensity int a^2 dt (trapezoidal) grows from the fraction lo to hi of its
 * total (Trifunac & Brady 1975: lo = 0.05, hi = 0.95), interpolated
 * linearly within a step.  Errors: RFBI_EINVAL (0 <= lo < hi <= 1 violated,
 * or a record of zero intensity).
 */
int record_significant_duration(const record *r, double lo, double hi, double *out);


#endif
