/*
 * pool.h — the one thread pool of rfbi: items 0..n-1 of a job run on a few
 * threads, each thread with its own workspace, the items handed out in
 * increasing order.  Used by the sweeps (sweep.h), the Monte Carlo
 * ensemble (montecarlo.h) and the report's verification.
 *
 * DETERMINISM.  A task writes only its own item's slot of the caller's
 * output, and must give the same result whichever thread (workspace) runs
 * it: then the output does not depend on the number of threads.  After a
 * failure no new item is started; the items below the failing one were all
 * started before it, so the lowest failing item, and its status, are the
 * same for any number of threads.
 */
#ifndef RFBI_POOL_H
#define RFBI_POOL_H

#include <stddef.h>

#define POOL_THREADS_MAX 64

typedef struct {
    size_t threads;  /* as resolved by pool_threads (>= 1) */
    size_t items;    /* n */
    /* run one item with the thread's workspace; returns a status */
    int (*task)(void *ctx, void *workspace, size_t item);
    void *ctx;
    void **workspaces; /* [threads] (NULL: every task gets NULL) */
    /* after each item that succeeded, with the count so far; called one at
       a time (under the pool's lock); NULL: none */
    void (*progress)(void *ctx, size_t done, size_t total);
} pool_job;

/* The threads for a job of items: requested, or one per online processor
   when 0; at most POOL_THREADS_MAX and at most items; at least 1. */
size_t pool_threads(size_t requested, size_t items);

/*
 * Run every item of job (this thread works too, and alone when no thread
 * can be started).  On failure *bad (may be NULL) receives the lowest failing
 * item and its status is returned.  Errors: RFBI_EINVAL (no task, threads
 * 0), and the tasks' own.
 */
int pool_run(const pool_job *job, size_t *bad);

#endif
