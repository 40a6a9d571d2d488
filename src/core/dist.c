/*
 * dist.c — items across the processes of an MPI run; see dist.h.  Without
 * RFBI_MPI every function is the identity of one process.
 */
#include "core/dist.h"
#include "core/errors.h"

#include <limits.h>
#include <stdint.h>
#include <stdlib.h>

#ifdef RFBI_MPI
#include <mpi.h>

static int started, alone;

int dist_start(int *argc, char ***argv)
{
    if (started)
        return RFBI_OK;
    if (MPI_Init(argc, argv) != MPI_SUCCESS)
        return RFBI_EINVAL;
    started = 1;
    return RFBI_OK;
}

void dist_stop(void)
{
    int fin = 0;
    if (started && MPI_Finalized(&fin) == MPI_SUCCESS && !fin)
        MPI_Finalize();
}

void dist_local(void) { alone = 1; }

int dist_rank(void)
{
    int r = 0;
    if (started && !alone)
        MPI_Comm_rank(MPI_COMM_WORLD, &r);
    return r;
}

int dist_size(void)
{
    int s = 1;
    if (started && !alone)
        MPI_Comm_size(MPI_COMM_WORLD, &s);
    return s;
}
#else
int dist_start(int *argc, char ***argv)
{
    (void)argc;
    (void)argv;
    return RFBI_OK;
}
void dist_stop(void) {}
void dist_local(void) {}
int dist_rank(void) { return 0; }
int dist_size(void) { return 1; }
#endif

static size_t block_start(size_t n, int r, int p)
{
    return (size_t)(((unsigned long long)n * (unsigned long long)r) / (unsigned long long)p);
}

void dist_block(size_t n, size_t *first, size_t *count)
{
    const int r = dist_rank(), p = dist_size();
    *first = block_start(n, r, p);
    *count = block_start(n, r + 1, p) - *first;
}

int dist_gather(void *v, size_t size, size_t n)
{
    const int p = dist_size();
    if (p == 1)
        return RFBI_OK;
#ifdef RFBI_MPI
    if (n * size > (size_t)INT_MAX)
        return RFBI_EINVAL;
    int *counts = malloc((size_t)p * sizeof *counts), *displs = malloc((size_t)p * sizeof *displs);
    if (!counts || !displs) {
        free(counts);
        free(displs);
        return RFBI_ENOMEM;
    }
    for (int r = 0; r < p; r++) {
        displs[r] = (int)(block_start(n, r, p) * size);
        counts[r] = (int)(block_start(n, r + 1, p) * size) - displs[r];
    }
    const int ok = MPI_Allgatherv(MPI_IN_PLACE, 0, MPI_DATATYPE_NULL, v, counts, displs, MPI_BYTE,
                                  MPI_COMM_WORLD) == MPI_SUCCESS;
    free(counts);
    free(displs);
    return ok ? RFBI_OK : RFBI_EINVAL;
#else
    (void)v;
    (void)size;
    (void)n;
    return RFBI_OK;
#endif
}

int dist_outcome(int status, size_t bad_item, size_t *bad)
{
    if (dist_size() == 1) {
        if (status != RFBI_OK && bad)
            *bad = bad_item;
        return status;
    }
#ifdef RFBI_MPI
    unsigned long long mine = status != RFBI_OK ? (unsigned long long)bad_item : ULLONG_MAX, low;
    if (MPI_Allreduce(&mine, &low, 1, MPI_UNSIGNED_LONG_LONG, MPI_MIN, MPI_COMM_WORLD) !=
        MPI_SUCCESS)
        return RFBI_EINVAL;
    if (low == ULLONG_MAX)
        return RFBI_OK;
    /* the status of the process that failed lowest (the lowest rank when
       several failed at the same item, which the blocks never allow) */
    int st = mine == low ? status : 0, out = 0;
    if (MPI_Allreduce(&st, &out, 1, MPI_INT, MPI_MAX, MPI_COMM_WORLD) != MPI_SUCCESS)
        return RFBI_EINVAL;
    if (bad)
        *bad = (size_t)low;
    return out;
#else
    return status;
#endif
}
