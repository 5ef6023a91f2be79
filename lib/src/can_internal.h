/* The bus handle shared by the CAN backends (not part of the public API). */
#ifndef IRB140_CAN_INTERNAL_H
#define IRB140_CAN_INTERNAL_H

#include <sys/socket.h>
#include <sys/uio.h>
#include <netinet/in.h>
#include "irb140/can.h"

/* Largest datagram or kernel frame read: the user-space bus header plus 64 data bytes. */
#define CAN_RX_BUF 128
/* Control buffer: a timespec timestamp and a drop counter, generously. */
#define CAN_CMSG_BUF 128

struct irb140_can_bus {
    irb140_can_backend backend;
    int fd;
    irb140_can_options opt;
    char spec[160];
    irb140_can_stats stats;
    /* user-space bus */
    struct sockaddr_in group;
    uint32_t tx_seq;
    uint32_t err_mask;
    int nfilters;
    irb140_can_filter filters[IRB140_CAN_MAX_FILTERS];
    /* user-space bus: fault injection on receive (spec "udp://G:P?drop=..&dup=..&delay=..") */
    struct {
        int on;
        double drop, dup, delay;    /* probabilities per received frame */
        long delay_us;              /* how long a delayed frame is held (at least) */
        uint64_t rng;               /* xorshift64*, from seed */
        int head, count;            /* FIFO of frames held back (delayed, duplicated) */
        irb140_can_frame held[16];
        int64_t due_ns[16];         /* CLOCK_MONOTONIC release time of each */
        uint64_t dropped, duplicated, delayed;
    } inject;
    /* receive buffers, one set per batch slot: no allocation per frame */
    struct mmsghdr msgs[IRB140_CAN_MAX_BATCH];
    struct iovec iov[IRB140_CAN_MAX_BATCH];
    unsigned char buf[IRB140_CAN_MAX_BATCH][CAN_RX_BUF];
    unsigned char cmsg[IRB140_CAN_MAX_BATCH][CAN_CMSG_BUF];
};

/* Backends */
int irb140_can_socketcan_open(struct irb140_can_bus *bus, const char *ifname);
int irb140_can_socketcan_send(struct irb140_can_bus *bus, const irb140_can_frame *f);
/* Convert received message k (n bytes) into *f; 0, or IRB140_E_PARSE (size) / IRB140_E_AGAIN (skip) */
int irb140_can_socketcan_convert(struct irb140_can_bus *bus, int k, int n, irb140_can_frame *f);
int irb140_can_socketcan_set_filters(struct irb140_can_bus *bus, const irb140_can_filter *f, int n);
int irb140_can_socketcan_set_error_mask(struct irb140_can_bus *bus, uint32_t mask);

int irb140_can_udp_open(struct irb140_can_bus *bus, const char *spec);
int irb140_can_udp_send(struct irb140_can_bus *bus, const irb140_can_frame *f);
int irb140_can_udp_convert(struct irb140_can_bus *bus, int k, int n, irb140_can_frame *f);

/* Shared receive path (can_receive.c): set up message slots, ancillary data. */
void irb140_can_rx_prepare(struct irb140_can_bus *bus);
void irb140_can_rx_ancillary(struct irb140_can_bus *bus, int k, irb140_can_frame *f);
/* Socket options common to both backends: non-blocking, timestamps, drop counter, rcvbuf. */
int irb140_can_common_sockopts(struct irb140_can_bus *bus);

#endif
