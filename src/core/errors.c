/*
 * errors.c — the messages for the status codes of errors.h.
 */
#include "core/errors.h"

const char *rfbi_strerror(int status)
{
    static const char *const msg[RFBI_NSTATUS] = {
        [RFBI_OK] = "success",
        [RFBI_EINVAL] = "invalid argument",
        [RFBI_ENOMEM] = "out of memory",
        [RFBI_ESING] = "singular system",
        [RFBI_EUNSTABLE] = "system not asymptotically stable (an undamped or unstable mode)",
        [RFBI_ENOCONV] = "no convergence",
        [RFBI_ELAPACK] = "LAPACK failure",
        [RFBI_EIO] = "input/output error",
        [RFBI_EFORMAT] = "malformed input",
        [RFBI_EILLCOND] = ("ill-conditioned: the exact routes' error estimates exceed their "
                           "tolerance"),
        [RFBI_EOVERFLOW] = "overflow: a result is not finite",
        [RFBI_ELIMIT] = "the computation asked for exceeds its documented work limit",
    };
    if (status < 0 || status >= RFBI_NSTATUS)
        return "unknown status";
    return msg[status];
}
