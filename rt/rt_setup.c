#define _GNU_SOURCE
#include <errno.h>
#include <pthread.h>
#include <sched.h>
#include <stdio.h>
#include <string.h>
#include <sys/mman.h>
#include "rt_setup.h"

/* Touch the stack so that later page faults cannot happen inside the loop. */
static void __attribute__((noinline)) prefault_stack(long bytes)
{
    volatile unsigned char buf[64 * 1024];
    long chunk = bytes < (long)sizeof buf ? bytes : (long)sizeof buf;
    for (long i = 0; i < chunk; i += 4096) buf[i] = 0;
    if (bytes > (long)sizeof buf) prefault_stack(bytes - (long)sizeof buf);
    buf[0] = buf[0];
}

void rt_setup_apply(const rt_setup_request *req, rt_setup_result *res)
{
    memset(res, 0, sizeof *res);
    if (req->lock_memory) {
        if (mlockall(MCL_CURRENT | MCL_FUTURE) == 0)
            res->mlock_ok = 1;
        else
            res->mlock_errno = errno;
    }
    if (req->cpu >= 0) {
        cpu_set_t set;
        CPU_ZERO(&set);
        CPU_SET(req->cpu, &set);
        int rc = pthread_setaffinity_np(pthread_self(), sizeof set, &set);
        if (rc == 0)
            res->affinity_ok = 1;
        else
            res->affinity_errno = rc;
    }
    if (req->priority > 0) {
        struct sched_param sp;
        memset(&sp, 0, sizeof sp);
        sp.sched_priority = req->priority;
        int rc = pthread_setschedparam(pthread_self(), SCHED_FIFO, &sp);
        if (rc == 0)
            res->fifo_ok = 1;
        else
            res->fifo_errno = rc;
    }
    if (req->stack_bytes > 0) {
        prefault_stack(req->stack_bytes);
        res->stack_ok = 1;
    }
}

int rt_setup_report(const rt_setup_request *req, const rt_setup_result *res, void *stream)
{
    FILE *out = stream;
    int n = 0;
    if (req->lock_memory && !res->mlock_ok) {
        fprintf(out, "warning: mlockall(MCL_CURRENT|MCL_FUTURE) refused: %s; page faults may delay cycles\n",
                strerror(res->mlock_errno));
        ++n;
    }
    if (req->cpu >= 0 && !res->affinity_ok) {
        fprintf(out, "warning: pthread_setaffinity_np(cpu %d) refused: %s; the loop may migrate\n", req->cpu,
                strerror(res->affinity_errno));
        ++n;
    }
    if (req->priority > 0 && !res->fifo_ok) {
        fprintf(out, "warning: pthread_setschedparam(SCHED_FIFO, %d) refused: %s; running with the default "
                     "scheduler (give CAP_SYS_NICE or an rtprio limit)\n",
                req->priority, strerror(res->fifo_errno));
        ++n;
    }
    return n;
}
