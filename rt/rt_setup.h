/*
 * Real-time setup of the executive's loop thread: SCHED_FIFO, mlockall, CPU affinity, a
 * pre-faulted stack and a CPU wake-up latency request (PM QoS). Each step is tried; a refusal is
 * reported back (never fatal) so that the program can print one warning naming what was refused
 * and why.
 */
#ifndef IRB140_RT_SETUP_H
#define IRB140_RT_SETUP_H

typedef struct rt_setup_request {
    int priority;      /* SCHED_FIFO priority 1..99; 0: leave the scheduler alone */
    int cpu;           /* CPU to pin the calling thread to; < 0: no affinity      */
    int lock_memory;   /* 1: mlockall(MCL_CURRENT | MCL_FUTURE); 2: MCL_CURRENT only (when
                          root is dropped later: future locks would count against a user's limit) */
    long stack_bytes;  /* bytes of stack to touch now; 0: none                    */
    int cpu_latency_us; /* hold /dev/cpu_dma_latency at this many us for the life of the
                           process (0: no deep idle states, as cyclictest does); < 0: leave it */
} rt_setup_request;

typedef struct rt_setup_result {
    int fifo_ok, fifo_errno;
    int affinity_ok, affinity_errno;
    int mlock_ok, mlock_errno;
    int stack_ok;
    int cpu_latency_ok, cpu_latency_errno; /* the request stays open until the process exits */
} rt_setup_result;

/* Apply to the calling thread. Never fails; see the result. */
void rt_setup_apply(const rt_setup_request *req, rt_setup_result *res);

/*
 * Keep the calling thread (and the threads it creates from now on) off `cpu`, the loop's CPU:
 * under a non-preemptible kernel (PREEMPT_NONE/VOLUNTARY) a normal thread inside a system call
 * on the loop's CPU (e.g. an LCM send delivering on loopback) delays the loop's wake-up until it
 * leaves the kernel. Returns 0 (done, or nothing to do: cpu < 0), 1 when `cpu` is the only CPU
 * this thread may use (nothing changed), or -1 with errno from sched_getaffinity/sched_setaffinity.
 */
int rt_keep_off_cpu(int cpu);

/*
 * Leave root for `user` (process-wide: supplementary groups, gid, uid), then forbid regaining
 * privileges (PR_SET_NO_NEW_PRIVS). SCHED_FIFO and the locked pages stay. Returns 0, or -1 with
 * a perror-style line on `out` naming the call that failed.
 */
int rt_drop_root(const char *user, void *out);

/* Write one "warning: ..." line per refused step to `out` (a FILE *). Returns how many. */
int rt_setup_report(const rt_setup_request *req, const rt_setup_result *res, void *out);

#endif
