/*
 * threads.c -- the worker threads of one replica (POSIX threads).
 *
 * A workspace of threads > 1 starts threads - 1 workers at allocation; each
 * pass of a step (move, gathers, cells and collisions) calls
 * ew_dsmc_parallel_(w, fn), which runs fn(w, p, parts) for p = 0 .. parts-1,
 * part 0 on the calling thread, and returns when all are done.  The parts
 * split fixed units of work (blocks of particles, cells) by index alone,
 * and every floating-point sum is made per unit and added in unit order
 * afterwards, so that the result does not depend on the number of parts:
 * the same bits for any thread count (docs/dsmc.md, "Threads").
 *
 * A worker that cannot be started is not an error: its part runs on the
 * calling thread (the same bits), so only the memory of the pool can fail.
 */
#include "dsmc/dsmc_impl.h"

#include <pthread.h>
#include <stdlib.h>

struct dsmc_pool {
    pthread_mutex_t mu;
    pthread_cond_t start, done;
    ew_dsmc_workspace *w;
    dsmc_task_fn fn;
    unsigned long gen;             /* passes started                      */
    size_t parts, started, pending;
    int quit;
    pthread_t *tid;                /* started workers                     */
    struct dsmc_worker {
        dsmc_pool *pool;
        size_t part;
        double cpu;                /* its CPU time after its last pass    */
    } *arg;                        /* parts 1 .. parts - 1                */
};

static void *
worker_impl(void *varg)
{
    struct dsmc_worker *me = varg;
    dsmc_pool *p = me->pool;
    unsigned long seen = 0;        /* the pool starts before any pass     */
    pthread_mutex_lock(&p->mu);
    for (;;) {
        dsmc_task_fn fn;
        double cpu;
        while (p->gen == seen && !p->quit)
            pthread_cond_wait(&p->start, &p->mu);
        if (p->quit)
            break;
        seen = p->gen;
        fn = p->fn;
        pthread_mutex_unlock(&p->mu);
        fn(p->w, me->part, p->parts);
        cpu = dsmc_cpu_seconds();
        pthread_mutex_lock(&p->mu);
        me->cpu = cpu;
        if (--p->pending == 0)
            pthread_cond_signal(&p->done);
    }
    pthread_mutex_unlock(&p->mu);
    return NULL;
}

dsmc_pool *
ew_dsmc_pool_new_(ew_dsmc_workspace *w, size_t parts)
{
    dsmc_pool *p = calloc(1, sizeof *p);
    size_t k;
    if (p == NULL)
        return NULL;
    p->tid = malloc((parts - 1) * sizeof *p->tid);
    p->arg = malloc((parts - 1) * sizeof *p->arg);
    if (p->tid == NULL || p->arg == NULL) {
        free(p->tid);
        free(p->arg);
        free(p);
        return NULL;
    }
    p->w = w;
    p->parts = parts;
    pthread_mutex_init(&p->mu, NULL);
    pthread_cond_init(&p->start, NULL);
    pthread_cond_init(&p->done, NULL);
    for (k = 1; k < parts; k++) {
        p->arg[k - 1].pool = p;
        p->arg[k - 1].part = k;
        p->arg[k - 1].cpu = 0.0;
        if (pthread_create(&p->tid[k - 1], NULL, worker_impl, &p->arg[k - 1]) != 0)
            break;
        p->started++;
    }
    return p;
}

void
ew_dsmc_parallel_(ew_dsmc_workspace *w, dsmc_task_fn fn)
{
    dsmc_pool *p = w->pool;
    size_t k;
    if (p == NULL) {
        fn(w, 0, 1);
        return;
    }
    pthread_mutex_lock(&p->mu);
    p->fn = fn;
    p->pending = p->started;
    p->gen++;
    pthread_cond_broadcast(&p->start);
    pthread_mutex_unlock(&p->mu);
    fn(w, 0, p->parts);
    for (k = p->started + 1; k < p->parts; k++)  /* workers that did not start */
        fn(w, k, p->parts);
    pthread_mutex_lock(&p->mu);
    while (p->pending > 0)
        pthread_cond_wait(&p->done, &p->mu);
    pthread_mutex_unlock(&p->mu);
}

double
ew_dsmc_pool_cpu_(dsmc_pool *p)
{
    double sum = 0.0;
    size_t k;
    if (p == NULL)
        return 0.0;
    pthread_mutex_lock(&p->mu);
    for (k = 0; k < p->started; k++)
        sum += p->arg[k].cpu;
    pthread_mutex_unlock(&p->mu);
    return sum;
}

void
ew_dsmc_pool_free_(dsmc_pool *p)
{
    size_t k;
    if (p == NULL)
        return;
    pthread_mutex_lock(&p->mu);
    p->quit = 1;
    pthread_cond_broadcast(&p->start);
    pthread_mutex_unlock(&p->mu);
    for (k = 0; k < p->started; k++)
        pthread_join(p->tid[k], NULL);
    pthread_cond_destroy(&p->done);
    pthread_cond_destroy(&p->start);
    pthread_mutex_destroy(&p->mu);
    free(p->tid);
    free(p->arg);
    free(p);
}
