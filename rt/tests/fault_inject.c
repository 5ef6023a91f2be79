/*
 * fault_inject: hostile traffic on the CANopen network of a bus file for the fault-injection
 * runs (rt/tests/faults.cmake), and a listener that records what the master commands.
 * The PDO COB-IDs, lengths and the control word's place come from the bus file's mapping
 * (irb140_bus_config_load), never from a table of our own.
 *
 *   fault_inject FILE BUSES unknown N HZ     frames the master must ignore, spread over the
 *                                            buses: TPDO1/TPDO2 of nodes 0 and 7, EMCY and
 *                                            heartbeat of nodes 0 and 7, an unmapped TPDO3
 *                                            COB-ID, an extended id, a remote frame
 *   fault_inject FILE BUSES baddlc N HZ      the TPDOs of nodes 1..6 on their buses with a length
 *                                            one byte short or long of the mapping's
 *   fault_inject FILE BUSES badvalue N HZ    TPDO1 of nodes 1..6, the mapping's length, a status
 *                                            word that is no CiA 402 state
 *   fault_inject FILE BUSES errpassive N HZ  error frames on bus A: N-1 error warnings, then one
 *                                            error-passive
 *   fault_inject FILE BUSES busoff [sync]    one bus-off error frame on the last bus
 *   fault_inject FILE BUSES emcy NODE [sync] one EMCY 0x4000 (temperature, error register
 *                                            0x09) of NODE on its bus (CiA 301 7.2.7)
 *   fault_inject FILE BUSES listen S         for S s (or until SIGTERM/SIGINT), all buses: per node
 *                                            the distinct control words (6040h) of its RPDO1, the
 *                                            first EMCY (CiA 301), how long after the drives'
 *                                            last TPDO1 the first quick stop came, and the SYNC count
 * FILE: an irb140-bus/1 file; BUSES: its buses' specs, comma-separated (as irb140-rt --bus).
 * HZ "sync" instead of a rate: one frame after each SYNC seen on bus A, starting with the
 * 10th, for a lockstep run (busoff: after the 100th); "ready" is printed once listening.
 * Exit status 0, 2 for usage, 1 when the bus fails.
 */
#define _GNU_SOURCE
#include <poll.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include "irb140/can/can.h"
#include "irb140/canopen/canopen.h"
#include "irb140/canopen/emcy.h"
#include "irb140/drive/bus_file.h"
#include "irb140/drive/cia402.h"
#include "irb140/drive/drive_protocol.h"

#define NODES 6
#define MAXSEQ 32

static volatile sig_atomic_t g_stop;
static void on_signal(int sig)
{
    (void)sig;
    g_stop = 1;
}

static double now_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static void sleep_s(double s)
{
    if (s <= 0) return;
    struct timespec ts = {(time_t)s, (long)((s - (double)(time_t)s) * 1e9)};
    nanosleep(&ts, NULL);
}

typedef struct net {
    irb140_bus_config cfg;
    irb140_can_bus *bus[IRB140_BUS_MAX];
} net;

/* Bytes a PDO maps (its frame's length). */
static int pdo_bytes(const irb140_bus_pdo *p)
{
    int bits = 0;
    for (int k = 0; k < p->count; ++k) bits += p->bits[k];
    return (bits + 7) / 8;
}

/* Bit offset and width of `index` in a PDO; -1 when not mapped. */
static int pdo_offset(const irb140_bus_pdo *p, uint16_t index, int *bits)
{
    int off = 0;
    for (int k = 0; k < p->count; ++k) {
        if (p->index[k] == index) {
            *bits = p->bits[k];
            return off;
        }
        off += p->bits[k];
    }
    return -1;
}

static uint32_t get_bits(const uint8_t *d, int off, int bits)
{
    uint32_t v = 0;
    for (int b = 0; b < bits; ++b) v |= (uint32_t)((d[(off + b) / 8] >> ((off + b) % 8)) & 1u) << b;
    return v;
}

static int bus_of(const net *n, int node)
{
    int pos;
    return irb140_bus_config_bus_of(&n->cfg, node, &pos);
}

/* A status word that is none of the CiA 402 states (checked with the library's decoder). */
static uint16_t no_state_statusword(long k)
{
    static const uint16_t cand[] = {0x0002, 0x0003, 0x0005, 0x0067, 0x0004, 0x0025};
    for (int t = 0; t < 6; ++t) {
        const uint16_t sw = cand[(k + t) % 6];
        if (irb140_drive_state_of_statusword(sw) == IRB140_DS_COUNT) return sw;
    }
    return 0x0002;
}

/* The k-th hostile frame of a mode and the bus it goes on. */
static int make_frame(const net *n, const char *mode, long k, irb140_can_frame *f)
{
    memset(f, 0, sizeof *f);
    const int node = 1 + (int)(k % NODES);
    const irb140_bus_drives *d = &n->cfg.drives;
    if (!strcmp(mode, "unknown")) {
        const uint32_t t1 = d->tpdo[0].cob_base, t2 = d->tpdo_count > 1 ? d->tpdo[1].cob_base : t1;
        const uint32_t ids[] = {t1 + 7, t1, t2 + 7, IRB140_CO_COB_EMCY + 7, 0x700 + 7, 0x700, 0x380 + 1,
                                (t1 + 1) | IRB140_CAN_EFF_FLAG, (t1 + 1) | IRB140_CAN_RTR_FLAG};
        f->id = ids[k % 9];
        f->len = (f->id & IRB140_CAN_RTR_FLAG) ? 0 : (f->id & 0x7F0u) == 0x700 ? 1 : 8;
        f->data[0] = f->len == 1 ? IRB140_CO_STATE_OPERATIONAL : 0x10;
        return (int)(k % n->cfg.bus_count);
    }
    if (!strcmp(mode, "baddlc")) {
        const irb140_bus_pdo *p = &d->tpdo[(k / NODES) % d->tpdo_count];
        const int len = pdo_bytes(p);
        f->id = p->cob_base + (uint32_t)node;
        f->len = (uint8_t)(((k / (NODES * d->tpdo_count)) & 1) && len < 8 ? len + 1 : len - 1);
        return bus_of(n, node);
    }
    /* badvalue */
    const irb140_bus_pdo *p = &d->tpdo[0];
    int bits = 0;
    const int off = pdo_offset(p, IRB140_402_STATUSWORD, &bits);
    f->id = p->cob_base + (uint32_t)node;
    f->len = (uint8_t)pdo_bytes(p);
    const uint16_t sw = no_state_statusword(k);
    if (off >= 0 && off % 8 == 0) {
        f->data[off / 8] = (uint8_t)sw;
        f->data[off / 8 + 1] = (uint8_t)(sw >> 8);
    }
    return bus_of(n, node);
}

/* hz > 0: pace the k-th frame; hz == 0 (lockstep): wait for the next SYNC, 10 before the first. */
static int pace(irb140_can_bus *bus, double t0, long k, double hz)
{
    if (hz > 0) {
        sleep_s(t0 + (double)k / hz - now_s());
        return 0;
    }
    for (int seen = 0; seen < (k == 0 ? 10 : 1) && !g_stop;) {
        irb140_can_frame f;
        int rc = irb140_can_receive(bus, &f, 10000000);
        if (rc == IRB140_E_TIMEOUT) return 1;
        if (rc == 0 && f.id == IRB140_CO_COB_SYNC) ++seen;
    }
    return 0;
}

/* Receive only SYNC on every bus (bus A paces), no error frames. */
static void listen_sync_only(net *n)
{
    irb140_can_filter sync = {IRB140_CO_COB_SYNC, IRB140_CAN_EFF_FLAG | IRB140_CAN_RTR_FLAG | IRB140_CAN_SFF_MASK};
    for (int b = 0; b < n->cfg.bus_count; ++b) {
        irb140_can_set_filters(n->bus[b], &sync, 1);
        irb140_can_set_error_mask(n->bus[b], 0);
    }
    printf("ready\n");
    fflush(stdout);
}

static int send_mode(net *n, const char *mode, long count, double hz)
{
    const double t0 = now_s();
    if (hz == 0) listen_sync_only(n);
    long sent = 0, refused = 0;
    for (long k = 0; k < count && !g_stop; ++k) {
        irb140_can_frame f;
        const int b = make_frame(n, mode, k, &f);
        if (b < 0) return 1;
        if (pace(n->bus[0], t0, k, hz)) return 1;
        int rc = irb140_can_send(n->bus[b], &f);
        if (rc == IRB140_E_SYSTEM) return 1;
        if (rc) ++refused;
        else ++sent;
    }
    /* the master takes every frame (no filters): all that were sent pass */
    printf("fault_inject %s: sent %ld refused %ld, of them %ld pass the executive's filters\n", mode, sent, refused, sent);
    return 0;
}

static int send_error(net *n, int busoff, long count, double hz)
{
    const double t0 = now_s();
    if (hz == 0) listen_sync_only(n);
    irb140_can_bus *bus = n->bus[busoff ? n->cfg.bus_count - 1 : 0];
    for (long k = 0; k < count && !g_stop; ++k) {
        if (busoff && hz == 0)
            for (int j = 0; j < 10; ++j)
                if (pace(n->bus[0], t0, 0, 0)) return 1;
        if (pace(n->bus[0], t0, k, hz)) return 1;
        irb140_can_frame f;
        memset(&f, 0, sizeof f);
        f.len = 8;
        if (busoff) {
            f.id = IRB140_CAN_ERR_FLAG | IRB140_CAN_ERR_BUSOFF;
        } else {
            const int last = k == count - 1;
            f.id = IRB140_CAN_ERR_FLAG | IRB140_CAN_ERR_CRTL;
            f.data[1] = last ? IRB140_CAN_ERR_CRTL_RX_PASSIVE
                             : (k & 1) ? IRB140_CAN_ERR_CRTL_RX_WARNING : IRB140_CAN_ERR_CRTL_TX_WARNING;
            f.data[6] = last ? 0 : 97;
            f.data[7] = last ? 130 : 96;
        }
        if (irb140_can_send(bus, &f) != 0) return 1;
    }
    printf("fault_inject %s: sent %ld\n", busoff ? "busoff" : "errpassive", count);
    return 0;
}

/* One EMCY of `node` on its bus, after the 100th SYNC (lockstep) or at once. */
static int send_emcy(net *n, int node, int sync)
{
    const int b = bus_of(n, node);
    irb140_can_frame f;
    if (b < 0 || irb140_co_emcy_encode(IRB140_CO_COB_EMCY + (uint32_t)node, IRB140_CO_EMCY_TEMPERATURE,
                                       IRB140_CO_ER_GENERIC | IRB140_CO_ER_TEMPERATURE, NULL, &f, NULL))
        return 2;
    if (sync) {
        listen_sync_only(n);
        for (int j = 0; j < 10; ++j)
            if (pace(n->bus[0], 0, 0, 0)) return 1;
    }
    if (irb140_can_send(n->bus[b], &f) != 0) return 1;
    printf("fault_inject emcy: sent 1 (node %d, 0x%04X)\n", node, IRB140_CO_EMCY_TEMPERATURE);
    return 0;
}

typedef struct listen_state {
    uint16_t seq[NODES][MAXSEQ];
    int nseq[NODES];
    long commands[NODES], syncs, bad, nonzero_target_in_quick_stop;
    uint16_t emcy[NODES];
    double emcy_after_sync_ms[NODES], last_sync;
    double last_tpdo, qs_after_tpdo_ms[NODES]; /* the drives' last TPDO1; the first quick stop after it */
    int cw_off, cw_bits, tq_off, tq_bits, rpdo_len;
    uint32_t rpdo_base, tpdo_base;
} listen_state;

/* One frame seen by the listener: SYNC, an EMCY of a node, an RPDO1 of a node. */
static void listen_frame(listen_state *s, const irb140_can_frame *f)
{
    if (f->id == IRB140_CO_COB_SYNC) {
        ++s->syncs;
        s->last_sync = now_s();
        return;
    }
    irb140_co_emcy_msg e;
    if (f->id > IRB140_CO_COB_EMCY && f->id <= IRB140_CO_COB_EMCY + NODES) {
        if (irb140_co_emcy_decode(f, &e, NULL) != 0) { ++s->bad; return; }
        const int i = e.node_id - 1;
        if (e.code && !s->emcy[i]) s->emcy_after_sync_ms[i] = (now_s() - s->last_sync) * 1e3;
        if (e.code && !s->emcy[i]) s->emcy[i] = e.code;
        return;
    }
    if (f->id > s->tpdo_base && f->id <= s->tpdo_base + NODES) {
        s->last_tpdo = now_s();
        return;
    }
    if (f->id <= s->rpdo_base || f->id > s->rpdo_base + NODES) return;
    if (f->len != s->rpdo_len) { ++s->bad; return; }
    const int i = (int)(f->id - s->rpdo_base) - 1;
    const uint16_t cw = (uint16_t)get_bits(f->data, s->cw_off, s->cw_bits);
    ++s->commands[i];
    if ((cw & 0x0006u) == IRB140_CW_CMD_QUICK_STOP && s->tq_off >= 0 && get_bits(f->data, s->tq_off, s->tq_bits) != 0)
        ++s->nonzero_target_in_quick_stop;
    if (cw == IRB140_CW_CMD_QUICK_STOP && s->nseq[i] && s->seq[i][s->nseq[i] - 1] == IRB140_CW_CMD_ENABLE_OPERATION &&
        !s->qs_after_tpdo_ms[i] && s->last_tpdo > 0)
        s->qs_after_tpdo_ms[i] = (now_s() - s->last_tpdo) * 1e3;
    if (s->nseq[i] == 0 || s->seq[i][s->nseq[i] - 1] != cw) {
        if (s->nseq[i] < MAXSEQ) s->seq[i][s->nseq[i]++] = cw;
        else s->seq[i][MAXSEQ - 1] = cw;
    }
}

static int listen_bus(net *n, double seconds)
{
    static listen_state s;
    const irb140_bus_pdo *r = &n->cfg.drives.rpdo[n->cfg.drives.mode][0];
    s.rpdo_base = r->cob_base;
    s.tpdo_base = n->cfg.drives.tpdo[0].cob_base;
    s.rpdo_len = pdo_bytes(r);
    s.cw_off = pdo_offset(r, IRB140_402_CONTROLWORD, &s.cw_bits);
    s.tq_off = pdo_offset(r, IRB140_402_TARGET_TORQUE, &s.tq_bits);
    if (s.cw_off < 0) return 1;
    const double end = now_s() + seconds;
    printf("listening\n"); /* ready marker for the script */
    fflush(stdout);
    struct pollfd fds[IRB140_BUS_MAX];
    for (int b = 0; b < n->cfg.bus_count; ++b) fds[b] = (struct pollfd){irb140_can_fd(n->bus[b]), POLLIN, 0};
    while (!g_stop && now_s() < end) {
        poll(fds, (nfds_t)n->cfg.bus_count, 20); /* EINTR on a signal: the loop ends */
        for (int b = 0; b < n->cfg.bus_count; ++b)
            for (;;) {
                irb140_can_frame f[16];
                int got = irb140_can_receive_batch(n->bus[b], f, 16, 0);
                if (got <= 0) break;
                for (int k = 0; k < got; ++k) listen_frame(&s, &f[k]);
            }
    }
    printf("syncs %ld bad %ld nonzero_target_in_quick_stop %ld\n", s.syncs, s.bad, s.nonzero_target_in_quick_stop);
    for (int i = 0; i < NODES; ++i) {
        printf("node %d commands %ld cw", i + 1, s.commands[i]);
        for (int k = 0; k < s.nseq[i]; ++k) printf(" 0x%04x", s.seq[i][k]);
        printf(" last 0x%04x", s.nseq[i] ? s.seq[i][s.nseq[i] - 1] : 0xffff);
        if (s.emcy[i]) printf(" emcy 0x%04x after_last_sync_ms %.1f", s.emcy[i], s.emcy_after_sync_ms[i]);
        if (s.qs_after_tpdo_ms[i] > 0) printf(" quick_stop_after_last_tpdo_ms %.1f", s.qs_after_tpdo_ms[i]);
        printf("\n");
    }
    fflush(stdout);
    return 0;
}

static int open_net(net *n, const char *file, const char *specs)
{
    irb140_error err;
    memset(n, 0, sizeof *n);
    if (irb140_bus_config_load(file, &n->cfg, &err) || irb140_bus_config_set_specs(&n->cfg, specs, &err)) {
        fprintf(stderr, "fault_inject: %s: %s\n", file, err.message);
        return -1;
    }
    for (int b = 0; b < n->cfg.bus_count; ++b) {
        irb140_can_options opt;
        memset(&opt, 0, sizeof opt);
        if (irb140_can_open(&n->bus[b], n->cfg.bus[b].spec, &opt)) {
            fprintf(stderr, "fault_inject: open %s failed\n", n->cfg.bus[b].spec);
            return -1;
        }
    }
    return 0;
}

int main(int argc, char **argv)
{
    if (argc < 5) {
        fprintf(stderr, "usage: fault_inject FILE BUSES unknown|baddlc|badvalue|errpassive N HZ|sync"
                        " | FILE BUSES busoff [sync] | FILE BUSES emcy NODE [sync] | FILE BUSES listen S\n");
        return 2;
    }
    struct sigaction sa;
    memset(&sa, 0, sizeof sa);
    sa.sa_handler = on_signal;
    sigaction(SIGINT, &sa, NULL);
    sigaction(SIGTERM, &sa, NULL);
    static net n;
    if (open_net(&n, argv[1], argv[2])) return 1;
    const char *mode = argv[3];
    int rc;
    const double hz = argc == 6 ? (!strcmp(argv[5], "sync") ? 0.0 : atof(argv[5])) : 0.0;
    if (argc == 6 && hz <= 0 && strcmp(argv[5], "sync")) {
        fprintf(stderr, "fault_inject: HZ must be > 0 or \"sync\"\n");
        return 2;
    }
    if (!strcmp(mode, "busoff")) {
        rc = send_error(&n, 1, 1, argc == 5 && !strcmp(argv[4], "sync") ? 0.0 : 1000);
    } else if (!strcmp(mode, "emcy") && (argc == 5 || argc == 6)) {
        rc = send_emcy(&n, atoi(argv[4]), argc == 6 && !strcmp(argv[5], "sync"));
    } else if (!strcmp(mode, "listen") && argc == 5) {
        rc = listen_bus(&n, atof(argv[4]));
    } else if (argc == 6 && (!strcmp(mode, "unknown") || !strcmp(mode, "baddlc") || !strcmp(mode, "badvalue"))) {
        rc = send_mode(&n, mode, atol(argv[4]), hz);
    } else if (argc == 6 && !strcmp(mode, "errpassive")) {
        rc = send_error(&n, 0, atol(argv[4]), hz);
    } else {
        fprintf(stderr, "fault_inject: bad arguments\n");
        rc = 2;
    }
    for (int b = 0; b < n.cfg.bus_count; ++b) irb140_can_close(n.bus[b]);
    return rc;
}
