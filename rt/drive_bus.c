#define _GNU_SOURCE
#include <errno.h>
#include <math.h>
#include <string.h>
#include <time.h>
#include "drive_bus.h"
#include "drive_bus_canopen.h"

int64_t rt_drive_bus_now_ns(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (int64_t)ts.tv_sec * 1000000000LL + ts.tv_nsec;
}

int rt_drive_bus_open(rt_drive_bus *db, const char *spec, const irb140_drive_profile *profile, int lockstep,
                   double rate_hz)
{
    memset(db, 0, sizeof *db);
    db->profile = profile;
    db->dof = profile->dof;
    db->lockstep = lockstep;
    db->period_ns = llround(1e9 / rate_hz);
    irb140_can_options opt;
    memset(&opt, 0, sizeof opt);
    opt.fd_frames = 1;
    int rc = irb140_can_open(&db->bus, spec, &opt);
    if (rc) return rc;
    irb140_can_filter filters[4];
    int n = irb140_drive_filters_executive(filters);
    if (lockstep) {
        filters[n].id = IRB140_COB_TIME;
        filters[n++].mask = IRB140_CAN_EFF_FLAG | IRB140_CAN_RTR_FLAG | IRB140_CAN_SFF_MASK;
    }
    rc = irb140_can_set_filters(db->bus, filters, n);
    if (!rc) rc = irb140_can_set_error_mask(db->bus, IRB140_CAN_ERR_DEFAULT_MASK);
    if (rc) {
        irb140_can_close(db->bus);
        db->bus = NULL;
    }
    return rc;
}

void rt_drive_bus_close(rt_drive_bus *db)
{
    if (db->canopen) rt_co_master_close(db->canopen);
    irb140_can_close(db->bus);
    db->bus = NULL;
}

static void take_feedback(rt_drive_bus *db, int node, const irb140_drive_feedback *fb)
{
    rt_drive_bus_joint *j = &db->joint[node - 1];
    const irb140_drive_params *p = &db->profile->joint[node - 1];
    j->q = irb140_drive_position_of_encoder(p, fb->position);
    j->qd = irb140_drive_velocity_of_encoder(p, fb->velocity);
    j->current = fb->current;
    j->torque = irb140_drive_torque_of_current(p, fb->current);
    j->statusword = fb->statusword;
    j->error_register = fb->error_register;
    j->fresh = 1;
    j->ever = 1;
}

/* Dispatch one received frame. */
static void handle_frame(rt_drive_bus *db, const irb140_can_frame *f)
{
    if (f->id & IRB140_CAN_ERR_FLAG) {
        irb140_can_error_info info;
        db->count.error_frames++;
        if (irb140_can_error_decode(f, &info) == 0 && info.bus_off) db->count.bus_off = 1;
        return;
    }
    const char *reason = NULL;
    int node = 0;
    if (irb140_drive_node_of(f->id, IRB140_COB_FEEDBACK)) {
        irb140_drive_feedback fb;
        if (irb140_drive_decode_feedback(f, &node, &fb, &reason) != 0) {
            db->count.frames_bad++;
            db->last_decode_error = reason;
            return;
        }
        if (node > db->dof) {
            db->count.frames_unknown++;
            return;
        }
        if (fb.sync_counter != db->counter) {
            db->count.frames_late++;
            return;
        }
        if (db->joint[node - 1].fresh) db->count.frames_duplicate++;
        take_feedback(db, node, &fb);
    } else if (irb140_drive_node_of(f->id, IRB140_COB_EMCY)) {
        irb140_drive_emcy e;
        if (irb140_drive_decode_emcy(f, &node, &e, &reason) != 0) {
            db->count.frames_bad++;
            db->last_decode_error = reason;
            return;
        }
        if (node <= db->dof) {
            db->joint[node - 1].emcy_code = e.code;
            db->joint[node - 1].emcy_new = e.code != IRB140_EMCY_NO_ERROR;
        }
    } else if (irb140_drive_node_of(f->id, IRB140_COB_HEARTBEAT)) {
        uint8_t state;
        if (irb140_drive_decode_heartbeat(f, &node, &state, &reason) != 0) {
            db->count.frames_bad++;
            db->last_decode_error = reason;
            return;
        }
        if (node <= db->dof) db->joint[node - 1].nmt_state = state;
    } else if (f->id == IRB140_COB_TIME && db->lockstep) {
        if (irb140_drive_decode_time(f, NULL, &reason) != 0) {
            db->count.frames_bad++;
            db->last_decode_error = reason;
            return;
        }
        db->time_seen = 1;
    } else {
        db->count.frames_unknown++;
    }
}

static int all_fresh(const rt_drive_bus *db)
{
    for (int i = 0; i < db->dof; ++i)
        if (!db->joint[i].fresh) return 0;
    return 1;
}

int rt_drive_bus_exchange(rt_drive_bus *db, int64_t deadline_ns, int64_t *io_ns)
{
    if (db->canopen) return rt_co_bus_exchange(db, deadline_ns, io_ns);
    db->counter++;
    db->count.cycles++;
    for (int i = 0; i < db->dof; ++i) {
        db->joint[i].fresh = 0;
        db->joint[i].emcy_new = 0;
    }
    db->time_seen = 0;
    if (db->lockstep) irb140_can_set_injection_time(db->bus, (int64_t)db->count.cycles * db->period_ns);
    irb140_can_frame sync;
    irb140_drive_encode_sync(db->counter, &sync);
    const int64_t t0 = rt_drive_bus_now_ns();
    int rc = irb140_can_send(db->bus, &sync);
    if (rc) {
        db->count.send_errors++;
        return rc;
    }
    int64_t last = t0;
    irb140_can_frame frames[IRB140_CAN_MAX_BATCH];
    /* real time: until every drive answered; lockstep: until the answer's end (TIME) */
    while (db->lockstep ? !db->time_seen : !all_fresh(db)) {
        const int64_t now = rt_drive_bus_now_ns();
        if (now >= deadline_ns) {
            if (db->lockstep) db->count.lockstep_timeouts++;
            break;
        }
        long timeout_us = (long)((deadline_ns - now + 999) / 1000);
        int got = irb140_can_receive_batch(db->bus, frames, IRB140_CAN_MAX_BATCH, timeout_us);
        if (got == IRB140_E_TIMEOUT || got == IRB140_E_AGAIN) break;
        if (got == IRB140_E_SYSTEM && errno == EINTR) continue; /* a signal: the deadline still bounds the wait */
        if (got < 0) break; /* a socket error: the missing drives are counted below */
        for (int k = 0; k < got; ++k) handle_frame(db, &frames[k]);
        last = rt_drive_bus_now_ns();
    }
    /* frames already queued (EMCY, heartbeats) without waiting */
    for (;;) {
        int got = irb140_can_receive_batch(db->bus, frames, IRB140_CAN_MAX_BATCH, 0);
        if (got <= 0) break;
        for (int k = 0; k < got; ++k) handle_frame(db, &frames[k]);
    }
    int fresh = 0;
    for (int i = 0; i < db->dof; ++i) {
        rt_drive_bus_joint *j = &db->joint[i];
        if (j->fresh) {
            j->missing = 0;
            ++fresh;
        } else {
            j->missing++;
            db->count.frames_lost++;
        }
        j->position_age = j->missing; /* one frame carries the whole state */
    }
    if (io_ns) *io_ns = (fresh == db->dof ? last : rt_drive_bus_now_ns()) - t0;
    return fresh;
}

int rt_drive_bus_command(rt_drive_bus *db, const uint16_t controlword[], const double tau[])
{
    if (db->canopen) return rt_co_bus_command(db, controlword, tau);
    int result = 0;
    for (int i = 0; i < db->dof; ++i) {
        irb140_drive_command cmd;
        cmd.controlword = controlword[i];
        cmd.sync_counter = db->counter;
        cmd.current = irb140_drive_current_of_torque(&db->profile->joint[i], tau[i]);
        irb140_can_frame f;
        const char *reason = NULL;
        if (irb140_drive_encode_command(i + 1, &cmd, &f, &reason) != 0) {
            /* never send what cannot be represented: stop this drive instead */
            cmd.controlword = IRB140_CW_CMD_QUICK_STOP;
            cmd.current = 0.0;
            irb140_drive_encode_command(i + 1, &cmd, &f, &reason);
            result = IRB140_E_RANGE;
        }
        if (irb140_can_send(db->bus, &f) != 0) db->count.send_errors++;
    }
    return result;
}

int rt_drive_bus_all_enabled(const rt_drive_bus *db)
{
    for (int i = 0; i < db->dof; ++i)
        if (irb140_drive_state_of_statusword(db->joint[i].statusword) != IRB140_DS_OPERATION_ENABLED) return 0;
    return 1;
}

/* One step of the CiA 402 enable sequence from the drive's state. */
static uint16_t enable_step(irb140_drive_state s)
{
    switch (s) {
    case IRB140_DS_SWITCH_ON_DISABLED: return IRB140_CW_CMD_SHUTDOWN;
    case IRB140_DS_READY_TO_SWITCH_ON: return IRB140_CW_CMD_SWITCH_ON;
    case IRB140_DS_SWITCHED_ON: return IRB140_CW_CMD_ENABLE_OPERATION;
    case IRB140_DS_OPERATION_ENABLED: return IRB140_CW_CMD_ENABLE_OPERATION;
    case IRB140_DS_QUICK_STOP_ACTIVE: return IRB140_CW_CMD_DISABLE_VOLTAGE;
    default: return IRB140_CW_CMD_SHUTDOWN;
    }
}

static uint16_t controlword_for(rt_drive_bus_request request, irb140_drive_state s, int64_t cycle)
{
    switch (request) {
    case RT_DRIVE_BUS_ENABLE: return enable_step(s);
    case RT_DRIVE_BUS_OPERATE: return IRB140_CW_CMD_ENABLE_OPERATION;
    case RT_DRIVE_BUS_QUICK_STOP: return IRB140_CW_CMD_QUICK_STOP;
    default: /* a drive in fault needs a rising edge of bit 7 to leave it */
        return s == IRB140_DS_FAULT && !(cycle & 1) ? IRB140_CW_CMD_FAULT_RESET : IRB140_CW_CMD_SHUTDOWN;
    }
}

int rt_drive_bus_write(rt_drive_bus *db, rt_drive_bus_request request, int64_t cycle, const double tau[])
{
    uint16_t controlword[IRB140_DRIVES];
    for (int i = 0; i < db->dof; ++i)
        controlword[i] = controlword_for(request, irb140_drive_state_of_statusword(db->joint[i].statusword), cycle);
    return rt_drive_bus_command(db, controlword, tau);
}
