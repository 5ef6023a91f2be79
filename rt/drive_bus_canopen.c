/* The master's cycle: SYNC, TPDOs, heartbeats, EMCY, TIME in; RPDOs out (drive_bus_canopen.h). */
#define _GNU_SOURCE
#include <errno.h>
#include <math.h>
#include <poll.h>
#include <stdio.h>
#include <string.h>
#include "irb140/canopen/canopen.h"
#include "irb140/canopen/emcy.h"
#include "irb140/canopen/nmt.h"
#include "irb140/canopen/sync.h"
#include "irb140/drive/cia402.h"
#include "irb140/drive/drive_protocol.h"
#include "drive_bus_canopen.h"

void rt_co_bus_attach(rt_drive_bus *db, rt_co_master *m, int dof, int lockstep, double rate_hz)
{
    memset(db, 0, sizeof *db);
    db->canopen = m;
    db->dof = dof;
    db->lockstep = lockstep;
    db->period_ns = llround(1e9 / rate_hz);
    db->csp_targets = m->mode == IRB140_BUS_CSP;
    for (int i = 0; i < dof; ++i) {
        rt_co_node *n = &m->node[i];
        for (int k = 0; k < n->tpdo_count; ++k) n->tpdo_countdown[k] = n->tpdo[k].sync_start ? -1 : n->tpdo[k].transmission;
    }
}

/* The heartbeats' clock: simulated in lockstep, so that a loss falls on the same cycle anywhere. */
static int64_t cycle_now(const rt_co_master *m)
{
    return m->lockstep ? (int64_t)m->cycles * m->period_ns : rt_co_now_ns();
}

static void set_fault(rt_drive_bus *db, const char *text)
{
    if (!db->comm_fault[0]) snprintf(db->comm_fault, sizeof db->comm_fault, "%s", text);
}

/* Which TPDOs this SYNC makes due (CiA 301 7.5.2.35: type n sends every n-th SYNC; with a
   sync start value the first at the SYNC whose counter equals it). */
static void mark_due(rt_co_master *m)
{
    for (int i = 0; i < m->node_count; ++i) {
        rt_co_node *n = &m->node[i];
        for (int k = 0; k < n->tpdo_count; ++k) {
            const rt_pdo_map *p = &n->tpdo[k];
            n->tpdo_got[k] = 0;
            n->tpdo_due[k] = 0;
            if (p->transmission < 1 || p->transmission > 240) continue;
            if (n->tpdo_countdown[k] < 0) {
                if (m->counter != p->sync_start) continue;
                n->tpdo_countdown[k] = 0;
            } else if (--n->tpdo_countdown[k] > 0) {
                continue;
            }
            n->tpdo_due[k] = 1;
            n->tpdo_countdown[k] = p->transmission;
        }
    }
}

/* SYNC (and the master's heartbeat when due) on every bus. */
static int send_sync(rt_drive_bus *db, rt_co_master *m)
{
    irb140_can_frame sync, hb;
    const char *reason = NULL;
    irb140_co_sync_encode(IRB140_CO_COB_SYNC, m->cfg.sync_counter_overflow, m->counter, &sync, &reason);
    const int hb_due = irb140_co_hb_producer_process(&m->hb, IRB140_CO_STATE_OPERATIONAL, cycle_now(m), &hb, &reason) == 1;
    int result = 0;
    for (int b = 0; b < m->cfg.bus_count; ++b) {
        int rc = irb140_can_send(m->bus[b], &sync);
        if (rc) {
            db->count.send_errors++;
            result = rc;
        }
        if (hb_due && irb140_can_send(m->bus[b], &hb) != 0) db->count.send_errors++;
    }
    return result;
}

/* A TPDO's values into the joint state (joint side, SI). */
static void take_tpdo(rt_drive_bus *db, const rt_co_node *n, const rt_pdo_map *p, const int64_t *v)
{
    rt_drive_bus_joint *j = &db->joint[n->id - 1];
    for (int k = 0; k < p->count; ++k) {
        switch (p->entry[k].index) {
        case IRB140_402_STATUSWORD: j->statusword = (uint16_t)v[k]; break;
        case IRB140_402_POSITION_ACTUAL: j->q = (double)v[k] * n->rad_per_increment; break;
        case IRB140_402_VELOCITY_ACTUAL: j->qd = (double)v[k] * n->rad_per_increment; break;
        case IRB140_402_TORQUE_ACTUAL: j->torque = (double)v[k] * n->nm_per_permille; break;
        case IRB140_402_CURRENT_ACTUAL: j->current = (double)v[k] * (double)n->rated_current_mA * 1e-6; break;
        default: break;
        }
    }
    j->ever = 1;
}

/* A TPDO's frame and values as the mapping and CiA 402 allow them: exactly the mapped length
   (CiA 301 7.2.2.2: shorter and longer are both errors, EMCY 0x8210 / 0x8220 on a slave), a
   classical frame, and a status word that is one of the states (CiA 402 table 30). */
static int tpdo_valid(const rt_pdo_map *p, const irb140_can_frame *f, int64_t *v, const char **reason)
{
    if (f->len != p->length || (f->flags & IRB140_CAN_FLAG_FD)) {
        *reason = "TPDO length or format is not the mapping's";
        return 0;
    }
    if (irb140_co_pdo_unpack(p->entry, p->count, f->data, f->len, v, reason) != 0) return 0;
    const int sw = rt_pdo_map_slot(p, IRB140_402_STATUSWORD);
    if (sw >= 0 && irb140_drive_state_of_statusword((uint16_t)v[sw]) == IRB140_DS_COUNT) {
        *reason = "TPDO status word matches no CiA 402 state";
        return 0;
    }
    return 1;
}

/* A TPDO of node n on its own bus. Before this cycle's SYNC went out it answers an earlier
   one: late, counted and dropped, never used (synchronous TPDOs carry no SYNC counter). */
static int handle_tpdo(rt_drive_bus *db, rt_co_master *m, int b, const irb140_can_frame *f)
{
    for (int i = 0; i < m->node_count; ++i) {
        rt_co_node *n = &m->node[i];
        for (int k = 0; k < n->tpdo_count; ++k) {
            if (n->tpdo[k].cob_id != f->id || n->bus != b) continue;
            int64_t v[IRB140_BUS_MAX_MAP];
            const char *reason = NULL;
            if (!tpdo_valid(&n->tpdo[k], f, v, &reason)) {
                db->count.frames_bad++;
                db->last_decode_error = reason;
            } else if (m->before_sync) {
                db->count.frames_late++; /* the answer to an earlier SYNC: superseded, never used */
            } else {
                if (n->tpdo_got[k]) db->count.frames_duplicate++;
                n->tpdo_got[k] = 1;
                take_tpdo(db, n, &n->tpdo[k], v);
            }
            return 1;
        }
    }
    return 0;
}

static void handle_emcy(rt_drive_bus *db, const rt_co_master *m, const irb140_can_frame *f)
{
    irb140_co_emcy_msg e;
    const char *reason = NULL;
    if (irb140_co_emcy_decode(f, &e, &reason) != 0) {
        db->count.frames_bad++;
        db->last_decode_error = reason;
        return;
    }
    if (e.node_id < 1 || e.node_id > m->node_count) {
        db->count.frames_unknown++;
        return;
    }
    rt_drive_bus_joint *j = &db->joint[e.node_id - 1];
    j->emcy_code = e.code;
    j->error_register = e.error_register;
    if (e.code == IRB140_CO_EMCY_NO_ERROR) return; /* an error reset */
    j->emcy_new = 1;
    char text[160];
    snprintf(text, sizeof text, "node %u: EMCY 0x%04X (%s), error register 0x%02X", e.node_id, e.code,
             irb140_co_emcy_name(e.code), e.error_register);
    set_fault(db, text);
}

static void handle_heartbeat(rt_drive_bus *db, rt_co_master *m, const irb140_can_frame *f)
{
    irb140_co_hb_event ev;
    const char *reason = NULL;
    int rc = irb140_co_hb_consumer_receive(&m->hbc, f, cycle_now(m), &ev, &reason);
    if (rc < 0) {
        db->count.frames_bad++;
        db->last_decode_error = reason;
        return;
    }
    uint8_t node = 0, state = 0;
    if (irb140_co_heartbeat_decode(f, &node, &state, NULL) == 0) {
        if (node < 1 || node > m->node_count) {
            db->count.frames_unknown++; /* a node not on this network */
            return;
        }
        db->joint[node - 1].nmt_state = state;
    }
    if (rc == 1 && (ev.kind == IRB140_CO_HB_EV_BOOTUP || (ev.kind == IRB140_CO_HB_EV_STATE && ev.state != IRB140_CO_STATE_OPERATIONAL))) {
        char text[160];
        irb140_co_hb_event_format(&ev, text, sizeof text);
        set_fault(db, text);
    }
}

static void handle_error_frame(rt_drive_bus *db, int b, const irb140_can_frame *f)
{
    irb140_can_error_info info;
    db->count.error_frames++;
    if (irb140_can_error_decode(f, &info) != 0) return;
    char text[160];
    const rt_co_master *m = db->canopen;
    if (info.bus_off) {
        db->count.bus_off = 1;
        snprintf(text, sizeof text, "bus %s: CAN bus-off", m->cfg.bus[b].name);
        set_fault(db, text);
    } else if (info.error_passive) {
        snprintf(text, sizeof text, "bus %s: CAN error-passive (tx errors %u, rx errors %u)", m->cfg.bus[b].name,
                 info.tx_errors, info.rx_errors);
        set_fault(db, text);
    }
}

static void handle_frame(rt_drive_bus *db, int b, const irb140_can_frame *f)
{
    rt_co_master *m = db->canopen;
    if (f->id & IRB140_CAN_ERR_FLAG) {
        handle_error_frame(db, b, f);
    } else if (handle_tpdo(db, m, b, f)) {
    } else if (f->id > IRB140_CO_COB_EMCY && f->id <= IRB140_CO_COB_EMCY + IRB140_CO_NODE_MAX) {
        handle_emcy(db, m, f);
    } else if (f->id > IRB140_CO_COB_HEARTBEAT && f->id <= IRB140_CO_COB_HEARTBEAT + IRB140_CO_NODE_MAX) {
        handle_heartbeat(db, m, f);
    } else if (f->id == IRB140_CO_COB_TIME) {
        if (irb140_drive_decode_time(f, NULL, &db->last_decode_error) != 0) db->count.frames_bad++;
        else if (!m->before_sync) m->time_seen[b] = 1; /* an earlier cycle's TIME ends nothing now */
    } else {
        db->count.frames_unknown++;
    }
}

/* Real time: every due TPDO came; lockstep: TIME came on every bus. */
static int answer_complete(const rt_co_master *m)
{
    if (m->lockstep) {
        for (int b = 0; b < m->cfg.bus_count; ++b)
            if (!m->time_seen[b]) return 0;
        return 1;
    }
    for (int i = 0; i < m->node_count; ++i)
        for (int k = 0; k < m->node[i].tpdo_count; ++k)
            if (m->node[i].tpdo_due[k] && !m->node[i].tpdo_got[k]) return 0;
    return 1;
}

/* Whatever is queued on every bus, without waiting. Returns the frames taken. */
static int drain(rt_drive_bus *db)
{
    rt_co_master *m = db->canopen;
    irb140_can_frame frames[IRB140_CAN_MAX_BATCH];
    int total = 0;
    for (int b = 0; b < m->cfg.bus_count; ++b)
        for (;;) {
            int got = irb140_can_receive_batch(m->bus[b], frames, IRB140_CAN_MAX_BATCH, 0);
            if (got <= 0) break;
            for (int k = 0; k < got; ++k) handle_frame(db, b, &frames[k]);
            total += got;
        }
    return total;
}

/* Wait on all buses until the answer is complete or the deadline; returns the last frame's time. */
static int64_t collect(rt_drive_bus *db, int64_t t0, int64_t deadline_ns)
{
    rt_co_master *m = db->canopen;
    struct pollfd fds[IRB140_BUS_MAX];
    for (int b = 0; b < m->cfg.bus_count; ++b) fds[b] = (struct pollfd){irb140_can_fd(m->bus[b]), POLLIN, 0};
    int64_t last = t0;
    while (!answer_complete(m)) {
        const int64_t now = rt_co_now_ns();
        if (now >= deadline_ns) {
            if (m->lockstep) db->count.lockstep_timeouts++;
            break;
        }
        /* at most 1 ms per poll: the user-space bus's injection may hold frames back */
        int64_t wait_ms = (deadline_ns - now + 999999) / 1000000;
        if (wait_ms > 1) wait_ms = 1;
        int rc = poll(fds, (nfds_t)m->cfg.bus_count, (int)wait_ms);
        if (rc < 0 && errno != EINTR) break;
        if (drain(db) > 0) last = rt_co_now_ns();
    }
    drain(db); /* EMCY and heartbeats already queued */
    return last;
}

/* A monitor starts at a drive's first heartbeat: one still waiting the consumer time after
   NMT start has never sent one, which is a loss as well (reported once). */
static void check_silent(rt_drive_bus *db, rt_co_master *m, int64_t now)
{
    const int64_t limit = (int64_t)m->cfg.heartbeat_timeout_ms * 1000000;
    for (int i = 0; i < m->node_count; ++i) {
        if (m->monitors[i].status != IRB140_CO_HB_WAITING || m->silent_reported[i] || now - m->start_ns <= limit)
            continue;
        char text[160];
        snprintf(text, sizeof text, "node %u: no heartbeat within %u ms of NMT start", m->node[i].id,
                 m->cfg.heartbeat_timeout_ms);
        set_fault(db, text);
        m->silent_reported[i] = 1;
    }
}

static int maps(const rt_pdo_map *p, uint16_t index)
{
    for (int k = 0; k < p->count; ++k)
        if (p->entry[k].index == index) return 1;
    return 0;
}

/* q̇ in a cycle without its TPDO (one sent every n-th SYNC, staggered, or lost): the trapezoid
   rule on two consecutive measured positions, q_k − q_{k−1} = dt·(q̇_{k−1} + q̇_k)/2, exact at
   constant acceleration (the last q̇ used as is, up to n − 1 cycles old, costs CTC 70 µm of
   TCP error on the thesis program with q̇ every 2nd SYNC); without two positions, the last. */
static void estimate_velocity(rt_drive_bus_joint *j, rt_co_node *n, int q_fresh, int qd_fresh, double dt)
{
    if (!qd_fresh && q_fresh && n->q_prev_valid && j->ever) j->qd = 2.0 * (j->q - n->q_prev) / dt - j->qd;
    n->q_prev = j->q;
    n->q_prev_valid = q_fresh;
}

/* Heartbeat deadlines; then each joint's freshness as drive_bus.c counts it. */
static int account(rt_drive_bus *db)
{
    rt_co_master *m = db->canopen;
    irb140_co_hb_event ev;
    const int64_t now = cycle_now(m);
    while (irb140_co_hb_consumer_process(&m->hbc, now, &ev) == 1) {
        char text[160];
        irb140_co_hb_event_format(&ev, text, sizeof text);
        set_fault(db, text);
    }
    check_silent(db, m, now);
    int fresh = 0;
    for (int i = 0; i < db->dof; ++i) {
        const rt_co_node *n = &m->node[i];
        rt_drive_bus_joint *j = &db->joint[i];
        int complete = 1, q_fresh = 0, qd_fresh = 0;
        for (int k = 0; k < n->tpdo_count; ++k) {
            if (!n->tpdo_due[k]) continue;
            if (!n->tpdo_got[k]) {
                complete = 0;
                db->count.frames_lost++;
            }
            if (maps(&n->tpdo[k], IRB140_402_POSITION_ACTUAL)) q_fresh = n->tpdo_got[k];
            if (maps(&n->tpdo[k], IRB140_402_VELOCITY_ACTUAL)) qd_fresh = n->tpdo_got[k];
        }
        /* a lost velocity TPDO leaves a fresh position as measured */
        j->position_age = q_fresh ? 0 : j->position_age + 1;
        estimate_velocity(j, &m->node[i], q_fresh, qd_fresh, (double)m->period_ns * 1e-9);
        j->fresh = complete;
        if (complete) {
            j->missing = 0;
            ++fresh;
        } else {
            j->missing++;
        }
    }
    return fresh;
}

int rt_co_bus_exchange(rt_drive_bus *db, int64_t deadline_ns, int64_t *io_ns)
{
    rt_co_master *m = db->canopen;
    const uint8_t overflow = m->cfg.sync_counter_overflow;
    m->counter = overflow ? (uint8_t)(m->counter >= overflow ? 1 : m->counter + 1) : 0;
    db->counter = m->counter;
    m->cycles++;
    db->count.cycles++;
    db->comm_fault[0] = 0;
    for (int i = 0; i < db->dof; ++i) db->joint[i].emcy_new = 0;
    for (int b = 0; b < m->cfg.bus_count; ++b) m->time_seen[b] = 0;
    mark_due(m);
    /* what came after the last cycle's wait (frames held back by the injection are due now):
       answers to earlier SYNCs, heartbeats, EMCY. A synchronous TPDO carries no SYNC counter:
       one queued before this SYNC went out answers an earlier one, and taken now it would end
       the wait before the fresh one arrives (a stale state: 40-100 um at the TCP) */
    if (m->lockstep)
        for (int b = 0; b < m->cfg.bus_count; ++b) irb140_can_set_injection_time(m->bus[b], (int64_t)m->cycles * m->period_ns);
    m->before_sync = 1;
    drain(db);
    m->before_sync = 0;
    const int64_t t0 = rt_co_now_ns();
    int rc = send_sync(db, m);
    if (rc) return rc;
    const int64_t last = collect(db, t0, deadline_ns);
    const int fresh = account(db);
    if (io_ns) *io_ns = (fresh == db->dof ? last : rt_co_now_ns()) - t0;
    return fresh;
}

/* ‰ of 6076h for a joint torque; 0 when it cannot be represented. */
static int torque_permille(const rt_co_node *n, double tau, int64_t *out)
{
    const double v = tau / n->nm_per_permille;
    if (!isfinite(v) || fabs(v) > 32767.0) return -1;
    *out = llround(v);
    return 0;
}

/* The RPDO's values for one drive; -1 when a target cannot be represented. */
static int rpdo_values(const rt_drive_bus *db, const rt_co_node *n, const rt_pdo_map *p, uint16_t cw, double tau,
                       int64_t *v)
{
    const int i = n->id - 1;
    const int operating = cw == IRB140_CW_CMD_ENABLE_OPERATION && db->ref_q;
    const double q = operating ? db->ref_q[i] : db->joint[i].q;
    const double qd = operating && db->ref_qd ? db->ref_qd[i] : 0.0;
    int bad = 0;
    for (int k = 0; k < p->count; ++k) {
        double x;
        switch (p->entry[k].index) {
        case IRB140_402_CONTROLWORD: v[k] = cw; break;
        case IRB140_402_TARGET_TORQUE:
        case IRB140_402_TORQUE_OFFSET: bad |= torque_permille(n, tau, &v[k]); break;
        case IRB140_402_TARGET_POSITION:
        case IRB140_402_TARGET_VELOCITY:
            x = (p->entry[k].index == IRB140_402_TARGET_POSITION ? q : qd) / n->rad_per_increment;
            if (!isfinite(x) || fabs(x) > 2147483647.0) bad = -1;
            else v[k] = llround(x);
            break;
        default: v[k] = 0; break;
        }
    }
    return bad ? -1 : 0;
}

static int send_rpdo(rt_drive_bus *db, const rt_co_node *n, const rt_pdo_map *p, const int64_t *v)
{
    irb140_can_frame f;
    memset(&f, 0, sizeof f);
    f.id = p->cob_id;
    const char *reason = NULL;
    if (irb140_co_pdo_pack(p->entry, p->count, v, f.data, &f.len, &reason) != 0) return IRB140_E_RANGE;
    if (irb140_can_send(db->canopen->bus[n->bus], &f) != 0) db->count.send_errors++;
    return 0;
}

int rt_co_bus_command(rt_drive_bus *db, const uint16_t controlword[], const double tau[])
{
    rt_co_master *m = db->canopen;
    int result = 0;
    for (int i = 0; i < db->dof; ++i) {
        const rt_co_node *n = &m->node[i];
        for (int k = 0; k < n->rpdo_count; ++k) {
            int64_t v[IRB140_BUS_MAX_MAP];
            if (rpdo_values(db, n, &n->rpdo[k], controlword[i], tau[i], v) != 0) {
                /* never send what cannot be represented: stop this drive instead */
                rpdo_values(db, n, &n->rpdo[k], IRB140_CW_CMD_QUICK_STOP, 0.0, v);
                result = IRB140_E_RANGE;
            }
            if (send_rpdo(db, n, &n->rpdo[k], v) != 0) result = IRB140_E_RANGE;
        }
    }
    return result;
}

void rt_co_bus_stats(const rt_drive_bus *db, irb140_can_stats *sum)
{
    memset(sum, 0, sizeof *sum);
    const rt_co_master *m = db->canopen;
    for (int b = 0; b < m->cfg.bus_count; ++b) {
        irb140_can_stats s;
        irb140_can_get_stats(m->bus[b], &s);
        sum->inject_dropped += s.inject_dropped;
        sum->inject_delayed += s.inject_delayed;
        sum->inject_duplicated += s.inject_duplicated;
        sum->inject_held += s.inject_held;
        sum->rx_frames += s.rx_frames;
        sum->tx_frames += s.tx_frames;
    }
}
