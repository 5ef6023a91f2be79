#define _GNU_SOURCE
#include <errno.h>
#include <fcntl.h>
#include <stdint.h>
#include <pthread.h>
#include <sched.h>
#include <stdio.h>
#include <string.h>
#include <grp.h>
#include <pwd.h>
#include <sys/mman.h>
#include <sys/prctl.h>
#include <unistd.h>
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
        if (mlockall(req->lock_memory == 2 ? MCL_CURRENT : MCL_CURRENT | MCL_FUTURE) == 0)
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
    if (req->cpu_latency_us >= 0) {
        /* the kernel keeps the request while the file is open: the descriptor is left open on
           purpose and closed by the process's exit */
        const int fd = open("/dev/cpu_dma_latency", O_WRONLY | O_CLOEXEC);
        const int32_t value = req->cpu_latency_us;
        if (fd < 0) {
            res->cpu_latency_errno = errno;
        } else if (write(fd, &value, sizeof value) != (ssize_t)sizeof value) {
            res->cpu_latency_errno = errno;
            close(fd);
        } else {
            res->cpu_latency_ok = 1;
        }
    }
}

int rt_keep_off_cpu(int cpu)
{
    if (cpu < 0) return 0;
    cpu_set_t set;
    CPU_ZERO(&set);
    if (sched_getaffinity(0, sizeof set, &set) != 0) return -1;
    if (cpu >= CPU_SETSIZE || !CPU_ISSET(cpu, &set)) return 0; /* already off it */
    CPU_CLR(cpu, &set);
    if (CPU_COUNT(&set) == 0) return 1;
    return sched_setaffinity(0, sizeof set, &set) == 0 ? 0 : -1;
}

int rt_drop_root(const char *user, void *stream)
{
    FILE *out = stream;
    errno = 0;
    const struct passwd *pw = getpwnam(user);
    if (!pw) {
        fprintf(out, "irb140-rt: getpwnam(%s): %s\n", user, errno ? strerror(errno) : "no such user");
        return -1;
    }
    const uid_t uid = pw->pw_uid;
    const gid_t gid = pw->pw_gid;
    if (setgroups(0, NULL) != 0) {
        fprintf(out, "irb140-rt: setgroups: %s\n", strerror(errno));
        return -1;
    }
    if (setresgid(gid, gid, gid) != 0) {
        fprintf(out, "irb140-rt: setresgid(%u): %s\n", (unsigned)gid, strerror(errno));
        return -1;
    }
    if (setresuid(uid, uid, uid) != 0) {
        fprintf(out, "irb140-rt: setresuid(%u): %s\n", (unsigned)uid, strerror(errno));
        return -1;
    }
    if (prctl(PR_SET_NO_NEW_PRIVS, 1, 0, 0, 0) != 0) {
        fprintf(out, "irb140-rt: prctl(PR_SET_NO_NEW_PRIVS): %s\n", strerror(errno));
        return -1;
    }
    if (setuid(0) == 0) { /* must not be able to go back */
        fprintf(out, "irb140-rt: root could be regained after dropping it\n");
        return -1;
    }
    return 0;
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
    if (req->cpu_latency_us >= 0 && !res->cpu_latency_ok) {
        fprintf(out, "warning: /dev/cpu_dma_latency (%d us) refused: %s; the CPU may sleep in deep idle "
                     "states between cycles\n", req->cpu_latency_us, strerror(res->cpu_latency_errno));
        ++n;
    }
    return n;
}
