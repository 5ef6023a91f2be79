/*
 * SYNC producer and consumer (CiA 301 7.2.5, objects 0x1005, 0x1006, 0x1019) in virtual time.
 * Behaviour in irb140/canopen/sync.h.
 */
#include <stddef.h>
#include <string.h>
#include "irb140/canopen/sync.h"
#include "irb140/canopen/nmt.h"

#define FAIL(code, why) do { if (reason) *reason = (why); return (code); } while (0)
#define NS_PER_US 1000ll

static int overflow_valid(uint8_t overflow)
{
    return overflow == 0 || (overflow >= 2 && overflow <= IRB140_CO_SYNC_OVERFLOW_MAX);
}

static uint32_t id_bits(uint32_t cob_id) { return cob_id & (IRB140_CO_COBID_ID_MASK | IRB140_CO_COBID_FRAME); }

int irb140_co_sync_init(irb140_co_sync *s, uint32_t cob_id, uint32_t period_us, uint8_t overflow, const char **reason)
{
    if (!s) FAIL(IRB140_E_INVAL, "SYNC: object is NULL");
    if (irb140_co_cob_id_check(cob_id)) FAIL(IRB140_E_INVAL, "SYNC: 0x1005 holds a restricted or malformed CAN-ID");
    if (!overflow_valid(overflow)) FAIL(IRB140_E_INVAL, "SYNC: 0x1019 is neither 0 nor 2..240");
    s->cob_id = cob_id;
    s->period_us = period_us;
    s->overflow = overflow;
    s->counter = 0;
    s->restart = 1;
    s->next_ns = 0;
    s->monitoring = 0;
    s->timeout_reported = 0;
    s->last_ns = 0;
    s->timeout_us = 0;
    return 0;
}

int irb140_co_sync_is_producer(const irb140_co_sync *s) { return s && (s->cob_id & IRB140_CO_COBID_NO_RTR) != 0; }

uint32_t irb140_co_sync_check_cob_id(const irb140_co_sync *s, uint32_t cob_id)
{
    const uint32_t bad = irb140_co_cob_id_check(cob_id);
    if (bad) return bad;
    /* CiA 301 7.5.2.5: the CAN-ID does not change while the node produces SYNC */
    if (irb140_co_sync_is_producer(s) && (cob_id & IRB140_CO_COBID_NO_RTR) && id_bits(cob_id) != id_bits(s->cob_id))
        return IRB140_CO_ABORT_INVALID_VALUE;
    return 0;
}

uint32_t irb140_co_sync_check_overflow(const irb140_co_sync *s, uint8_t overflow)
{
    if (!overflow_valid(overflow)) return IRB140_CO_ABORT_INVALID_VALUE;
    if (s && s->period_us != 0) return IRB140_CO_ABORT_DATA_STORE_STATE; /* CiA 301 7.5.2.22 */
    return 0;
}

void irb140_co_sync_restart(irb140_co_sync *s)
{
    s->restart = 1;
    s->counter = 0;
}

void irb140_co_sync_set_cob_id(irb140_co_sync *s, uint32_t cob_id)
{
    s->cob_id = cob_id;
    irb140_co_sync_restart(s);
}

void irb140_co_sync_set_period(irb140_co_sync *s, uint32_t period_us)
{
    s->period_us = period_us;
    s->timeout_reported = 0;
    irb140_co_sync_restart(s);
}

void irb140_co_sync_set_overflow(irb140_co_sync *s, uint8_t overflow)
{
    s->overflow = overflow;
    irb140_co_sync_restart(s);
}

int irb140_co_sync_encode(uint32_t cob_id, uint8_t overflow, uint8_t counter, irb140_can_frame *frame,
                          const char **reason)
{
    if (!frame) FAIL(IRB140_E_INVAL, "SYNC: frame is NULL");
    if (!overflow_valid(overflow)) FAIL(IRB140_E_INVAL, "SYNC: 0x1019 is neither 0 nor 2..240");
    if (overflow && (counter < 1 || counter > overflow)) FAIL(IRB140_E_INVAL, "SYNC: counter outside 1..0x1019");
    frame->id = irb140_co_cob_frame_id(cob_id);
    frame->len = overflow ? 1 : 0;
    frame->flags = 0;
    frame->reserved[0] = frame->reserved[1] = 0;
    frame->timestamp_ns = 0;
    frame->data[0] = overflow ? counter : 0;
    return 0;
}

int irb140_co_sync_decode(const irb140_can_frame *frame, uint8_t overflow, uint8_t *counter, const char **reason)
{
    if (!frame) FAIL(IRB140_E_INVAL, "SYNC: frame is NULL");
    if (frame->flags & IRB140_CAN_FLAG_FD) FAIL(IRB140_E_INVAL, "SYNC: a CAN FD frame");
    if (overflow == 0 && frame->len != 0) FAIL(IRB140_E_INVAL, "SYNC: has data but 0x1019 is 0 (length 0 expected)");
    if (overflow != 0 && frame->len != 1) FAIL(IRB140_E_INVAL, "SYNC: length is not 1 with a counter (0x1019 > 0)");
    if (counter) *counter = overflow ? frame->data[0] : 0;
    return 0;
}

static void event_init(irb140_co_sync_event *ev, irb140_co_sync_event_kind kind, int64_t now_ns)
{
    ev->kind = kind;
    ev->counter = 0;
    ev->len = 0;
    ev->emcy_code = 0;
    ev->elapsed_ns = 0;
    ev->t_ns = now_ns;
}

int irb140_co_sync_produce(irb140_co_sync *s, uint8_t nmt_state, int64_t now_ns, irb140_can_frame *out,
                           irb140_co_sync_event *ev, const char **reason)
{
    if (!s || !out) FAIL(IRB140_E_INVAL, "SYNC: object or frame is NULL");
    if (!irb140_co_sync_is_producer(s) || s->period_us == 0) return 0;
    if (!irb140_co_nmt_allows(nmt_state, IRB140_CO_SERVICE_SYNC)) {
        irb140_co_sync_restart(s); /* no SYNC in STOPPED (CiA 301); after it, from counter 1 */
        return 0;
    }
    const int64_t period = (int64_t)s->period_us * NS_PER_US;
    if (s->restart) {
        s->restart = 0;
        s->next_ns = now_ns + period;
        return 0;
    }
    if (now_ns < s->next_ns) return 0;
    const uint8_t counter = s->overflow == 0 ? 0 : (uint8_t)(s->counter >= s->overflow ? 1 : s->counter + 1);
    const int rc = irb140_co_sync_encode(s->cob_id, s->overflow, counter, out, reason);
    if (rc) return rc;
    s->counter = counter;
    s->next_ns = now_ns - s->next_ns >= period ? now_ns + period : s->next_ns + period;
    if (ev) {
        event_init(ev, IRB140_CO_SYNC_EV_SYNC, now_ns);
        ev->counter = counter;
    }
    return 1;
}

int irb140_co_sync_receive(irb140_co_sync *s, const irb140_can_frame *frame, uint8_t nmt_state, int64_t now_ns,
                           irb140_co_sync_event *ev, const char **reason)
{
    if (!s || !frame || !ev) FAIL(IRB140_E_INVAL, "SYNC: object, frame or event is NULL");
    if (frame->id != irb140_co_cob_frame_id(s->cob_id)) return 0;
    if (!irb140_co_nmt_allows(nmt_state, IRB140_CO_SERVICE_SYNC)) return 0;
    uint8_t counter;
    const int rc = irb140_co_sync_decode(frame, s->overflow, &counter, reason);
    if (rc) {
        event_init(ev, IRB140_CO_SYNC_EV_LENGTH, now_ns);
        ev->len = frame->len;
        ev->emcy_code = IRB140_CO_EMCY_SYNC_LENGTH;
        return rc;
    }
    s->counter = counter;
    s->monitoring = 1;
    s->timeout_reported = 0;
    s->last_ns = now_ns;
    event_init(ev, IRB140_CO_SYNC_EV_SYNC, now_ns);
    ev->counter = counter;
    return 1;
}

int irb140_co_sync_process(irb140_co_sync *s, uint8_t nmt_state, int64_t now_ns, irb140_co_sync_event *ev)
{
    if (!s || !ev) return IRB140_E_INVAL;
    if (!irb140_co_nmt_allows(nmt_state, IRB140_CO_SERVICE_SYNC)) {
        s->monitoring = 0; /* SYNCs were ignored: monitoring restarts at the next one */
        return 0;
    }
    if (!s->monitoring || s->timeout_reported || s->period_us == 0 || irb140_co_sync_is_producer(s)) return 0;
    const int64_t elapsed = now_ns - s->last_ns;
    /* 1.5 periods, as CANopenNode: one SYNC may be late by half a period, not missing */
    const int64_t twice_limit = s->timeout_us ? 2 * (int64_t)s->timeout_us * NS_PER_US : 3 * (int64_t)s->period_us * NS_PER_US;
    if (2 * elapsed <= twice_limit) return 0;
    s->timeout_reported = 1;
    event_init(ev, IRB140_CO_SYNC_EV_TIMEOUT, now_ns);
    ev->emcy_code = IRB140_CO_EMCY_COMMUNICATION;
    ev->elapsed_ns = elapsed;
    ev->counter = s->counter;
    return 1;
}

/* ---- in the object dictionary ----------------------------------------------------------- */
#define VAR(i, t, n, p)                                                                                  \
    (irb140_co_entry){.index = (i), .object_type = IRB140_CO_OBJ_VAR, .type = IRB140_CO_##t, .access = IRB140_CO_RW, \
                      .name = (n), .data = (p), .size = sizeof *(p)}

int irb140_co_sync_entries(irb140_co_sync *s, irb140_co_entry *entries, int cap)
{
    if (!s || !entries) return IRB140_E_INVAL;
    if (cap < 3) return IRB140_E_RANGE;
    entries[0] = VAR(0x1005, UNSIGNED32, "COB-ID SYNC message", &s->cob_id);
    entries[1] = VAR(0x1006, UNSIGNED32, "Communication cycle period", &s->period_us);
    entries[2] = VAR(0x1019, UNSIGNED8, "Synchronous counter overflow value", &s->overflow);
    return 3;
}

static uint32_t sync_check(void *user, irb140_co_od *od, const irb140_co_entry *e, const void *value, uint32_t len)
{
    (void)od, (void)len;
    uint32_t u32 = 0;
    uint8_t u8 = 0;
    if (e->index == 0x1005) {
        memcpy(&u32, value, 4);
        return irb140_co_sync_check_cob_id(user, u32);
    }
    if (e->index == 0x1019) {
        memcpy(&u8, value, 1);
        return irb140_co_sync_check_overflow(user, u8);
    }
    return 0;
}

static void sync_done(void *user, irb140_co_od *od, const irb140_co_entry *e)
{
    (void)od;
    irb140_co_sync *s = user;
    if (e->index == 0x1005) irb140_co_sync_set_cob_id(s, s->cob_id);
    else if (e->index == 0x1006) irb140_co_sync_set_period(s, s->period_us);
    else if (e->index == 0x1019) irb140_co_sync_set_overflow(s, s->overflow);
}

int irb140_co_sync_attach(irb140_co_sync *s, irb140_co_od *od)
{
    if (!s || !od) return IRB140_E_INVAL;
    const irb140_co_hook hook = {0x1005, 0x1019, sync_check, sync_done, s};
    return irb140_co_od_add_hook(od, &hook);
}
