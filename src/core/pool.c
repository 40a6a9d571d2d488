/*
 * pool.c — the thread pool; see pool.h.  POSIX threads, one mutex guarding
 * the next item, the lowest failure and the progress count.
 *
 * WHERE A THREAD STARTS.  Linux puts a new thread on the processor of the
 * thread that made it, and while that one is busy (here: at once, with the
 * first item) the new thread waits for the load balancer to move it: on the
 * two-processor machines of BENCHMARKS.md, 1 to 4 ms, most of a 2000-point
 * sweep's share for the second thread.  So each thread is made with the
 * processors the process may use less the maker's, and takes them all back
 * as its first act: it starts on another processor at once (0.3 ms
 * measured) and is as free to move as before.  Best effort (GNU
 * extensions): where any step fails the thread starts as it would have.
 */
#define _GNU_SOURCE /* pthread_attr_setaffinity_np, sched_getcpu */
#include "core/pool.h"
#include "core/errors.h"

#include <pthread.h>
#include <sched.h>
#include <stdlib.h>
#include <unistd.h>

typedef struct {
    const pool_job *job;
    pthread_mutex_t lock;
    size_t next, done;
    size_t bad;      /* lowest failing item; job->items when none */
    int bad_status;
} pool_state;

typedef struct {
    pool_state *s;
    void *ws;
    pthread_t th;
    int started;
    const cpu_set_t *all; /* the processors to take back on starting; NULL: none */
} pool_thread;

size_t pool_threads(size_t requested, size_t items)
{
    size_t nt = requested;
    if (nt == 0) {
        const long ncpu = sysconf(_SC_NPROCESSORS_ONLN);
        nt = ncpu < 1 ? 1 : (size_t)ncpu;
    }
    if (nt > POOL_THREADS_MAX)
        nt = POOL_THREADS_MAX;
    if (nt > items)
        nt = items;
    return nt ? nt : 1;
}

static void *pool_work(void *arg)
{
    pool_thread *t = arg;
    if (t->all)
        (void)pthread_setaffinity_np(pthread_self(), sizeof *t->all, t->all);
    pool_state *s = t->s;
    const pool_job *j = s->job;
    for (;;) {
        pthread_mutex_lock(&s->lock);
        const size_t i = s->bad == j->items && s->next < j->items ? s->next++ : j->items;
        pthread_mutex_unlock(&s->lock);
        if (i >= j->items)
            break;
        const int st = j->task(j->ctx, t->ws, i);
        pthread_mutex_lock(&s->lock);
        if (st != RFBI_OK) {
            if (s->bad == j->items || i < s->bad) {
                s->bad = i;
                s->bad_status = st;
            }
        } else if (j->progress) {
            j->progress(j->ctx, ++s->done, j->items);
        }
        pthread_mutex_unlock(&s->lock);
    }
    return NULL;
}

int pool_run(const pool_job *job, size_t *bad)
{
    if (!job || !job->task || job->threads < 1)
        return RFBI_EINVAL;
    if (job->items == 0)
        return RFBI_OK;
    pool_state s = {job, PTHREAD_MUTEX_INITIALIZER, 0, 0, job->items, RFBI_OK};
    const size_t nt = job->threads;
    pool_thread *t = calloc(nt, sizeof *t);
    if (!t)
        return RFBI_ENOMEM;
    for (size_t k = 0; k < nt; k++) {
        t[k].s = &s;
        t[k].ws = job->workspaces ? job->workspaces[k] : NULL;
    }
    /* the threads' first processors: every one but this thread's */
    cpu_set_t all, others;
    pthread_attr_t attr;
    const int cpu = sched_getcpu();
    int spread = nt > 1 && cpu >= 0 && cpu < CPU_SETSIZE &&
                 sched_getaffinity(0, sizeof all, &all) == 0 && CPU_ISSET(cpu, &all);
    if (spread) {
        others = all;
        CPU_CLR(cpu, &others);
        spread = CPU_COUNT(&others) > 0 && pthread_attr_init(&attr) == 0;
        if (spread && pthread_attr_setaffinity_np(&attr, sizeof others, &others) != 0) {
            pthread_attr_destroy(&attr);
            spread = 0;
        }
    }
    for (size_t k = 1; k < nt; k++) {
        t[k].all = spread ? &all : NULL;
        t[k].started = pthread_create(&t[k].th, spread ? &attr : NULL, pool_work, &t[k]) == 0;
        if (!t[k].started && spread) { /* as it would have started */
            t[k].all = NULL;
            t[k].started = pthread_create(&t[k].th, NULL, pool_work, &t[k]) == 0;
        }
    }
    if (spread)
        pthread_attr_destroy(&attr);
    pool_work(&t[0]);
    for (size_t k = 1; k < nt; k++)
        if (t[k].started)
            pthread_join(t[k].th, NULL);
    free(t);
    pthread_mutex_destroy(&s.lock);
    if (s.bad < job->items) {
        if (bad)
            *bad = s.bad;
        return s.bad_status;
    }
    return RFBI_OK;
}
