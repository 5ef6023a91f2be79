/*
 * A CiA 301 slave node's run time (irb140/canopen/node.h): each received frame to the object
 * it belongs to, the timers, the synchronous TPDOs, and the frames they make into the
 * caller's fixed output. The dictionary's assembly is node.c.
 */
#include "irb140/canopen/node.h"

static void emit(irb140_co_node_out *out, const irb140_can_frame *f)
{
    if (out->count < out->capacity) out->frames[out->count++] = *f;
    else ++out->dropped;
}

static int64_t monitor_time(const irb140_co_node *n, int64_t now_ns) { return n->monitor_ns >= 0 ? n->monitor_ns : now_ns; }

int irb140_co_node_boot(irb140_co_node *n, int64_t now_ns, irb140_co_node_out *out)
{
    (void)now_ns;
    irb140_can_frame f;
    if (irb140_co_nmt_boot(&n->nmt, &f, NULL)) return IRB140_E_STATE;
    emit(out, &f);
    irb140_co_hb_producer_init(&n->hb, n->cfg.node_id, n->hb.time_ms, NULL);
    return 0;
}

int irb140_co_node_emcy(irb140_co_node *n, uint16_t code, uint8_t register_bits, const uint8_t info[5])
{
    return irb140_co_emcy_report(&n->emcy, code, register_bits, info, NULL);
}

int irb140_co_node_emcy_clear(irb140_co_node *n, uint8_t register_bits)
{
    return irb140_co_emcy_clear(&n->emcy, register_bits, NULL, NULL);
}

/* An NMT command: carried out, and after a reset the node initialises and boots again. */
static unsigned on_nmt(irb140_co_node *n, const irb140_can_frame *f, int64_t now_ns, irb140_co_node_out *out)
{
    irb140_co_nmt_reset reset = IRB140_CO_NMT_NO_RESET;
    const int rc = irb140_co_nmt_receive(&n->nmt, f, &reset, NULL);
    if (rc < 0) ++n->bad_frames;
    if (rc != 1) return 0;
    if (reset == IRB140_CO_NMT_NO_RESET) return IRB140_CO_NODE_EV_NMT;
    irb140_co_node_reset_comm(n);
    irb140_co_node_boot(n, now_ns, out);
    return IRB140_CO_NODE_EV_NMT | (reset == IRB140_CO_NMT_RESET_APP ? IRB140_CO_NODE_EV_RESET_APP : 0u);
}

/* A SYNC: the synchronous RPDOs' data take effect; the TPDOs wait for the application. */
static unsigned on_sync(irb140_co_node *n, const irb140_can_frame *f, int64_t now_ns)
{
    irb140_co_sync_event ev;
    const int rc = irb140_co_sync_receive(&n->sync, f, n->nmt.state, now_ns, &ev, NULL);
    if (rc < 0) {
        n->last_emcy_code = ev.emcy_code;
        irb140_co_emcy_report(&n->emcy, ev.emcy_code, IRB140_CO_ER_COMMUNICATION, NULL, NULL);
        return 0;
    }
    if (rc != 1) return 0;
    n->sync_counter = ev.counter;
    for (int i = 0; i < IRB140_CO_NODE_PDOS; ++i) irb140_co_rpdo_sync(&n->rpdo[i], n->nmt.state, now_ns);
    return IRB140_CO_NODE_EV_SYNC;
}

static unsigned on_rpdo(irb140_co_node *n, const irb140_can_frame *f, int64_t now_ns)
{
    for (int i = 0; i < IRB140_CO_NODE_PDOS; ++i) {
        uint16_t emcy = 0;
        const int rc = irb140_co_rpdo_receive(&n->rpdo[i], f, n->nmt.state, now_ns, &emcy, NULL);
        if (emcy) {
            n->last_emcy_code = emcy;
            irb140_co_emcy_report(&n->emcy, emcy, IRB140_CO_ER_COMMUNICATION, NULL, NULL);
        }
        if (rc == 1) return IRB140_CO_NODE_EV_RPDO;
        if (rc < 0) return 0;
    }
    return 0;
}

static unsigned on_sdo(irb140_co_node *n, const irb140_can_frame *f, int64_t now_ns, irb140_co_node_out *out)
{
    if (!irb140_co_nmt_allows(n->nmt.state, IRB140_CO_SERVICE_SDO)) return 0;
    irb140_can_frame tx;
    int have = 0;
    irb140_co_sdo_server_process(&n->sdo, f, now_ns, &tx, &have);
    if (!have) return 0;
    emit(out, &tx);
    return IRB140_CO_NODE_EV_SDO;
}

unsigned irb140_co_node_receive(irb140_co_node *n, const irb140_can_frame *f, int64_t now_ns,
                                irb140_co_node_out *out)
{
    if (!n || !f || !out) return 0;
    if (f->id & IRB140_CAN_RTR_FLAG) return 0;
    const uint32_t id = f->id;
    if (id == IRB140_CO_COB_NMT) return on_nmt(n, f, now_ns, out);
    if (n->nmt.state == IRB140_CO_STATE_INITIALISING) return 0;
    if (id == irb140_co_cob_frame_id(n->sync.cob_id)) return on_sync(n, f, now_ns);
    if (id == n->sdo.rx_cob_id) return on_sdo(n, f, now_ns, out);
    if (id > IRB140_CO_COB_HEARTBEAT && id <= IRB140_CO_COB_HEARTBEAT + IRB140_CO_NODE_MAX) {
        irb140_co_hb_event ev;
        if (irb140_co_hb_consumer_receive(&n->hbc, f, monitor_time(n, now_ns), &ev, NULL) < 0) ++n->bad_frames;
        return 0;
    }
    return on_rpdo(n, f, now_ns);
}

/* The heartbeat consumer's deadlines: each loss once, with EMCY 0x8130 (CiA 301 table 21). */
static unsigned check_heartbeats(irb140_co_node *n, int64_t now_ns)
{
    unsigned ev = 0;
    irb140_co_hb_event e;
    while (irb140_co_hb_consumer_process(&n->hbc, monitor_time(n, now_ns), &e) == 1) {
        n->hb_event = e;
        uint8_t info[5] = {e.node_id, 0, 0, 0, 0};
        irb140_co_emcy_report(&n->emcy, IRB140_CO_EMCY_HEARTBEAT, IRB140_CO_ER_COMMUNICATION, info, NULL);
        ev |= IRB140_CO_NODE_EV_HB_LOST;
    }
    return ev;
}

/* The event-driven TPDOs and the RPDOs' deadlines. */
static void pdo_timers(irb140_co_node *n, int64_t now_ns, irb140_co_node_out *out)
{
    for (int i = 0; i < IRB140_CO_NODE_PDOS; ++i) {
        irb140_can_frame f;
        if (irb140_co_tpdo_process(&n->tpdo[i], n->nmt.state, now_ns, &f, NULL) == 1) emit(out, &f);
        uint16_t emcy = 0;
        if (irb140_co_rpdo_process(&n->rpdo[i], n->nmt.state, now_ns, &emcy) == 1) {
            n->last_emcy_code = emcy;
            irb140_co_emcy_report(&n->emcy, emcy, IRB140_CO_ER_COMMUNICATION, NULL, NULL);
        }
    }
}

unsigned irb140_co_node_process(irb140_co_node *n, int64_t now_ns, irb140_co_node_out *out)
{
    if (!n || !out || n->nmt.state == IRB140_CO_STATE_INITIALISING) return 0;
    irb140_can_frame f;
    int have = 0;
    if (irb140_co_nmt_allows(n->nmt.state, IRB140_CO_SERVICE_SDO)) {
        irb140_co_sdo_server_process(&n->sdo, NULL, now_ns, &f, &have); /* a stalled transfer's timeout */
        if (have) emit(out, &f);
    }
    const unsigned ev = check_heartbeats(n, now_ns);
    irb140_co_sync_event se;
    if (irb140_co_sync_process(&n->sync, n->nmt.state, now_ns, &se) == 1)
        irb140_co_emcy_report(&n->emcy, se.emcy_code, IRB140_CO_ER_COMMUNICATION, NULL, NULL);
    pdo_timers(n, now_ns, out);
    while (irb140_co_emcy_process(&n->emcy, n->nmt.state, now_ns, &f, NULL) == 1) emit(out, &f);
    if (irb140_co_hb_producer_process(&n->hb, n->nmt.state, now_ns, &f, NULL) == 1) emit(out, &f);
    return ev;
}

int irb140_co_node_sync_tpdos(irb140_co_node *n, int64_t now_ns, irb140_co_node_out *out)
{
    int sent = 0;
    for (int i = 0; i < IRB140_CO_NODE_PDOS; ++i) {
        irb140_can_frame f;
        if (irb140_co_tpdo_sync(&n->tpdo[i], n->sync_counter, n->nmt.state, now_ns, &f, NULL) == 1) {
            emit(out, &f);
            ++sent;
        }
    }
    return sent;
}
