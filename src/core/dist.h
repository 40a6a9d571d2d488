/*
 * dist.h — items split across the processes of an MPI run, for the
 * ensembles and sweeps that outgrow one machine.  In build/rfbi-mpi (the
 * sources compiled with RFBI_MPI and OpenMPI) each process computes one
 * contiguous block of the items of a sweep (sweep.h) or of a Monte Carlo
 * ensemble (montecarlo.h), each block on its own thread pool, and the
 * blocks are gathered so that every process holds every item: each item is
 * computed exactly as one process alone computes it, so the output is
 * byte-identical for any number of processes.  In build/rfbi, or once
 * dist_local has been called, there is one process and every function here
 * is the identity.
 *
 * The calls that gather are collective: every process of the run makes them
 * in the same order (the CLI runs the same command on every process).
 */
#ifndef RFBI_DIST_H
#define RFBI_DIST_H

#include <stddef.h>

/* Start (MPI_Init) in an MPI build; nothing otherwise.  Call once, first.
   Errors: RFBI_EINVAL (MPI would not start). */
int dist_start(int *argc, char ***argv);

/* Stop (MPI_Finalize) if started; idempotent (an atexit handler may call it). */
void dist_stop(void);

/* From here on this process works alone (a command that is not split). */
void dist_local(void);

/* This process's index and the number of processes (0 and 1 when alone). */
int dist_rank(void);
int dist_size(void);

/* The block of items [*first, *first + *count) of n that this process
   computes: process r takes items r n / P .. (r + 1) n / P - 1. */
void dist_block(size_t n, size_t *first, size_t *count);

/*
 * Every block of v, an array of n items of size bytes each whose own block
 * this process has filled, into every process's v.  Errors: RFBI_ENOMEM,
 * RFBI_EINVAL (MPI failed, or a block beyond MPI's int counts).
 */
int dist_gather(void *v, size_t size, size_t n);

/*
 * The outcome of a split run: every process gives its status and, on
 * failure, its lowest failing item (global index); all receive the lowest
 * failing item of the run in *bad (untouched when none failed) and its
 * status is returned (RFBI_OK when none failed).
 */
int dist_outcome(int status, size_t bad_item, size_t *bad);

#endif
