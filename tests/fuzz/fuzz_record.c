/*
 * fuzz_record.c — the record readers: AT2 when the first byte is odd,
 * columns otherwise (the rest of the input is the file); an accepted record
 * holds only finite values.
 */
#include "fuzzutil.h"
#include "core/errors.h"
#include "nonlinear/record.h"

#include <math.h>

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t n)
{
    if (n < 1)
        return 0;
    char err[512];
    int line, fd;
    const char *path = fuzz_file(data + 1, n - 1, &fd);
    record *r = NULL;
    if (record_read(path, data[0] & 1 ? RECORD_AT2 : RECORD_COLUMNS, 2 + (data[0] >> 5), 0.0,
                    &r, &line, err, sizeof err) == RFBI_OK) {
        for (size_t i = 0; i < r->n; i++)
            if (!isfinite(r->acc[i]))
                abort();
        double d;
        record_significant_duration(r, 0.05, 0.95, &d);
    }
    record_free(r);
    close(fd);
    return 0;
}
