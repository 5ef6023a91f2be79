/*
 * fault_lcm: hostile commands for the executive (rt/tests/fault_lcm_commands.sh).
 *
 *   fault_lcm encode KIND CONTROLLER OMEGA [PROGRAM]   print a command_t (seq -1) as hex,
 *                                                      for irb140-cmd --raw (to be cut, padded
 *                                                      or corrupted by the script)
 *   fault_lcm flood URL N HZ                           publish N SWITCH_CONTROLLER ctc commands
 *                                                      at HZ, collect the replies, then for
 *                                                      1.5 s and print what came back
 */
#define _GNU_SOURCE
#include <lcm/lcm.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include "irb140_msg_command_t.h"
#include "irb140_msg_command_reply_t.h"

static double now_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

typedef struct counts {
    long accepted, rate_limited, other;
    int32_t first_seq, last_seq;
} counts;

static void on_reply(const lcm_recv_buf_t *rbuf, const char *channel, const irb140_msg_command_reply_t *msg, void *user)
{
    (void)rbuf;
    (void)channel;
    counts *c = user;
    if (msg->accepted) {
        ++c->accepted;
        if (!c->first_seq) c->first_seq = msg->seq;
        c->last_seq = msg->seq;
    } else if (strstr(msg->reason, "rate limit")) {
        ++c->rate_limited;
    } else {
        ++c->other;
    }
}

static int encode(int argc, char **argv)
{
    irb140_msg_command_t m;
    memset(&m, 0, sizeof m);
    m.seq = -1; /* irb140-cmd --raw takes the reply of seq -1 as its own */
    m.kind = (int8_t)atoi(argv[2]);
    m.controller = (int8_t)atoi(argv[3]);
    const double w = strtod(argv[4], NULL);
    for (int i = 0; i < 6; ++i) {
        m.omega[i] = w;
        m.kp[i] = w;
        m.kd[i] = w;
        m.ki[i] = w;
        m.n[i] = w;
    }
    m.program = argc > 5 ? argv[5] : "";
    static unsigned char buf[8192];
    int n = irb140_msg_command_t_encode(buf, 0, sizeof buf, &m);
    if (n <= 0) return 1;
    for (int i = 0; i < n; ++i) printf("%02x", buf[i]);
    printf("\n");
    return 0;
}

static int flood(const char *url, long n, double hz)
{
    lcm_t *lcm = lcm_create(url);
    if (!lcm) return 1;
    counts c;
    memset(&c, 0, sizeof c);
    irb140_msg_command_reply_t_subscription_t *sub =
        irb140_msg_command_reply_t_subscribe(lcm, "IRB140_COMMAND_REPLY", on_reply, &c);
    irb140_msg_command_t m;
    memset(&m, 0, sizeof m);
    m.kind = IRB140_MSG_COMMAND_T_SWITCH_CONTROLLER;
    m.controller = IRB140_MSG_COMMAND_T_CTC;
    m.program = "";
    const double t0 = now_s();
    for (long k = 0; k < n; ++k) {
        m.seq = (int32_t)(k + 1);
        irb140_msg_command_t_publish(lcm, "IRB140_COMMAND", &m);
        /* paced: collect replies until the next send is due */
        const double next = t0 + (double)(k + 1) / hz;
        while (now_s() < next) lcm_handle_timeout(lcm, 1);
    }
    const double t_sent = now_s() - t0;
    const double end = now_s() + 1.5;
    while (now_s() < end) lcm_handle_timeout(lcm, 50);
    printf("flood sent %ld in %.3f s: accepted %ld rate_limited %ld other %ld (no reply %ld)\n", n, t_sent,
           c.accepted, c.rate_limited, c.other, n - c.accepted - c.rate_limited - c.other);
    irb140_msg_command_reply_t_unsubscribe(lcm, sub);
    lcm_destroy(lcm);
    return 0;
}

int main(int argc, char **argv)
{
    if (argc >= 5 && !strcmp(argv[1], "encode")) return encode(argc, argv);
    if (argc == 5 && !strcmp(argv[1], "flood")) return flood(argv[2], atol(argv[3]), atof(argv[4]));
    fprintf(stderr, "usage: fault_lcm encode KIND CONTROLLER OMEGA [PROGRAM] | flood URL N HZ\n");
    return 2;
}
