/* The plant's drives as CiA 301 / CiA 402 slaves (drive_node402.h). */
#include <stdio.h>
#include <string.h>
#include "irb140/drive/drive_protocol.h"
#include "drive_node402.h"

/* 0x6060: only the modes of 0x6502 (CiA 402: others are refused with 0x06090030). */
static uint32_t mode_check(void *user, irb140_co_od *od, const irb140_co_entry *e, const void *value, uint32_t len)
{
    (void)user, (void)od, (void)len;
    if (e->index != IRB140_402_MODES_OF_OPERATION) return 0;
    const int8_t m = *(const int8_t *)value;
    return m == IRB140_402_MODE_CSP || m == IRB140_402_MODE_CSV || m == IRB140_402_MODE_CST
               ? 0 : IRB140_CO_ABORT_INVALID_VALUE;
}

#define COMM_CYCLE_PERIOD 0x1006u

/* 0x1006: the simulation steps one plant period per SYNC, so a drive takes only that cycle
   (or 0, no SYNC period); another is refused with 0x06090030 and the reason printed. */
static uint32_t cycle_check(void *user, irb140_co_od *od, const irb140_co_entry *e, const void *value, uint32_t len)
{
    (void)od, (void)len;
    const plant402_drive *d = user;
    if (e->index != COMM_CYCLE_PERIOD) return 0;
    const uint32_t us = *(const uint32_t *)value, own = (uint32_t)(d->axis.period * 1e6 + 0.5);
    if (us == 0 || us == own) return 0;
    fprintf(stderr, "irb140-plant: node %u: refused 0x1006 = %u us: the plant steps %u us per SYNC (--rate %.0f)\n",
            d->node.cfg.node_id, us, own, 1.0 / d->axis.period);
    return IRB140_CO_ABORT_INVALID_VALUE;
}

static void pdo_default(struct irb140_co_node_pdo_default *d, const irb140_bus_pdo *p, int position)
{
    d->transmission = p->transmission;
    d->sync_start = p->sync_start_position ? (uint8_t)position : 0;
    d->count = (uint8_t)p->count;
    for (int k = 0; k < p->count; ++k) d->map[k] = IRB140_CO_PDO_MAP(p->index[k], p->subindex[k], p->bits[k]);
}

static void config_of(const plant402 *n, const plant402_drive *d, int joint, irb140_co_node_config *c)
{
    const irb140_bus_drives *b = &n->cfg.drives;
    memset(c, 0, sizeof *c);
    c->node_id = (uint8_t)(joint + 1);
    c->device_type = b->device_type;
    c->device_name = PLANT402_DEVICE_NAME;
    c->vendor_id = b->vendor_id, c->product_code = b->product_code;
    c->revision = (uint32_t)b->revision_major << 16;
    c->serial = (uint32_t)(joint + 1);
    c->heartbeat_ms = b->heartbeat_ms;
    c->sync_period_us = 0; /* the master's --rate sets the cycle; no SYNC timeout here */
    c->sync_overflow = n->cfg.sync_counter_overflow;
    c->sync_timeout_us = n->sync_timeout_us;
    for (int k = 0; k < n->cfg.drives.rpdo_count[b->mode] && k < IRB140_CO_NODE_PDOS; ++k)
        pdo_default(&c->rpdo[k], &b->rpdo[b->mode][k], d->position);
    for (int k = 0; k < b->tpdo_count && k < IRB140_CO_NODE_PDOS; ++k) pdo_default(&c->tpdo[k], &b->tpdo[k], d->position);
    c->app = d->app;
    c->app_count = IRB140_402_ENTRY_COUNT;
    c->info = (irb140_co_device_info){.vendor_name = "irb140 project", .product_name = "IRB 140 joint drive",
                                      .order_code = "IRB140-JD-402", .vendor_number = b->vendor_id,
                                      .product_number = b->product_code, .revision_number = c->revision,
                                      .granularity = 8, .nr_rpdo = 4, .nr_tpdo = 4, .baudrates_kbit = {1000}};
}

/* The 402 objects' power-on values from the bus file. */
static void axis_defaults(plant402 *n, plant_axis *a)
{
    const irb140_bus_drives *b = &n->cfg.drives;
    a->o.mode = a->o.mode_display = (int8_t)irb140_bus_mode_cia402(b->mode);
    a->o.abort_connection_option = b->abort_connection_option;
    a->o.quick_stop_option = b->quick_stop_option;
    a->o.fault_reaction_option = b->fault_reaction_option;
    a->o.following_error_window = b->following_error_window;
    a->o.following_error_timeout = b->following_error_timeout_ms;
}

int plant402_drive_init(plant402 *n, int joint)
{
    plant402_drive *d = &n->drive[joint];
    const char *why = NULL;
    d->bus = irb140_bus_config_bus_of(&n->cfg, joint + 1, &d->position);
    if (d->bus < 0) return fprintf(stderr, "irb140-plant: node %d is on no bus of the bus file\n", joint + 1), 1;
    plant_axis_init(&d->axis, &n->sim->drives, joint, &n->sim->model.link[joint], n->period);
    axis_defaults(n, &d->axis);
    irb140_cia402_entries(&d->axis.o, d->app, IRB140_402_ENTRY_COUNT);
    irb140_co_node_config c;
    config_of(n, d, joint, &c);
    if (irb140_co_node_init(&d->node, &c, &why))
        return fprintf(stderr, "irb140-plant: drive %d: %s\n", joint + 1, why ? why : "node setup failed"), 1;
    const irb140_co_hook hook = {IRB140_402_MODES_OF_OPERATION, IRB140_402_MODES_OF_OPERATION, mode_check, NULL, NULL};
    irb140_co_od_add_hook(&d->node.od, &hook);
    const irb140_co_hook cycle = {COMM_CYCLE_PERIOD, COMM_CYCLE_PERIOD, cycle_check, NULL, d};
    irb140_co_od_add_hook(&d->node.od, &cycle);
    if (n->lockstep) d->node.monitor_floor_ms = n->monitor_floor_ms;
    return 0;
}

int plant402_init(plant402 *n, plant_sim *sim, const irb140_bus_config *cfg, int lockstep, double period, int verbose,
                  double sync_timeout_s, int monitor_floor_ms)
{
    memset(n, 0, sizeof *n);
    n->sim = sim, n->cfg = *cfg, n->lockstep = lockstep, n->period = period, n->verbose = verbose;
    n->sync_timeout_us = (uint32_t)(sync_timeout_s * 1e6 + 0.5);
    n->monitor_floor_ms = (uint16_t)monitor_floor_ms;
    n->dof = sim->model.dof;
    n->out = (irb140_co_node_out){n->frames, (int)(sizeof n->frames / sizeof n->frames[0]), 0, 0};
    for (int i = 0; i < n->dof; ++i)
        if (plant402_drive_init(n, i)) return 1;
    return 0;
}

int plant402_open(plant402 *n)
{
    for (int b = 0; b < n->cfg.bus_count; ++b) {
        irb140_can_options co = {0};
        const int rc = irb140_can_open(&n->bus[b], n->cfg.bus[b].spec, &co);
        if (rc == IRB140_E_SYSTEM) { perror("irb140-plant: open CAN bus"); return 1; }
        if (rc) {
            fprintf(stderr, "irb140-plant: bus %s '%s': %s\n", n->cfg.bus[b].name, n->cfg.bus[b].spec, irb140_strerror(rc));
            return 1;
        }
    }
    return 0;
}

void plant402_close(plant402 *n)
{
    for (int b = 0; b < IRB140_BUS_MAX; ++b) irb140_can_close(n->bus[b]), n->bus[b] = NULL;
}

/* The output's frames onto bus b. */
static void flush(plant402 *n, int b)
{
    for (int k = 0; k < n->out.count; ++k) {
        const int rc = irb140_can_send(n->bus[b], &n->frames[k]);
        if (rc && n->verbose) fprintf(stderr, "irb140-plant: send: %s\n", irb140_strerror(rc));
    }
    n->dropped += n->out.dropped;
    n->out.count = 0, n->out.dropped = 0;
}

void plant402_boot(plant402 *n, int64_t sim_ns)
{
    for (int i = 0; i < n->dof; ++i) {
        irb140_co_node_boot(&n->drive[i].node, sim_ns, &n->out);
        flush(n, n->drive[i].bus);
    }
}

/* After a reset node: the application's objects back to their power-on values. */
static void reset_application(plant402 *n, plant402_drive *d)
{
    plant_drives *dr = &n->sim->drives;
    const int j = d->axis.joint;
    irb140_drive_sm_init(&dr->sm[j]); /* the drive initialises: SWITCH ON DISABLED, no fault */
    irb140_drive_sm_boot(&dr->sm[j]);
    dr->i_cmd[j] = 0;
    plant_drives_update(dr);
    plant_axis_init(&d->axis, &n->sim->drives, d->axis.joint, &n->sim->model.link[d->axis.joint], n->period);
    axis_defaults(n, &d->axis);
    d->reported = 0;
}

int plant402_take(plant402 *n, int b, const irb140_can_frame *f, int64_t sim_ns, int64_t wall_ns)
{
    int sync = 0;
    for (int i = 0; i < n->dof; ++i) {
        plant402_drive *d = &n->drive[i];
        if (d->bus != b) continue;
        d->node.monitor_ns = wall_ns;
        const unsigned ev = irb140_co_node_receive(&d->node, f, sim_ns, &n->out);
        if (ev & IRB140_CO_NODE_EV_RESET_APP) reset_application(n, d);
        if (ev & IRB140_CO_NODE_EV_RPDO) plant_axis_controlword(&d->axis);
        if (ev & IRB140_CO_NODE_EV_SYNC) sync = 1;
        flush(n, b);
    }
    if (sync) n->synced[b] = 1, ++n->syncs;
    return sync;
}

int plant402_cycle_complete(plant402 *n)
{
    for (int b = 0; b < n->cfg.bus_count; ++b)
        if (!n->synced[b]) return 0;
    for (int b = 0; b < n->cfg.bus_count; ++b) n->synced[b] = 0;
    ++n->cycles;
    return 1;
}

void plant402_command(plant402 *n)
{
    for (int i = 0; i < n->dof; ++i) {
        plant402_drive *d = &n->drive[i];
        plant_axis_controlword(&d->axis); /* an SDO write of 0x6040 takes effect here */
        const uint16_t code = plant_axis_command(&d->axis, n->sim->q[i], n->sim->qd[i]);
        (void)code; /* reported by plant402_feedback with the fault code */
    }
}

static uint8_t register_bits(uint16_t code)
{
    if ((code & 0xF000u) == 0x2000u) return IRB140_CO_ER_CURRENT;
    if ((code & 0xFF00u) == 0x8100u) return IRB140_CO_ER_COMMUNICATION;
    if ((code & 0xF000u) == 0x8000u) return IRB140_CO_ER_PROFILE;
    return 0;
}

/* EMCY when a drive's fault code changed: the fault (info: the position in increments), or
   the error reset after a fault reset. */
static void report_faults(plant402 *n, plant402_drive *d)
{
    const uint16_t code = n->sim->drives.sm[d->axis.joint].fault_code;
    if (code == d->reported) return;
    if (code) {
        const int32_t p = d->axis.o.position_actual;
        const uint8_t info[5] = {(uint8_t)p, (uint8_t)(p >> 8), (uint8_t)(p >> 16), (uint8_t)(p >> 24), 0};
        irb140_co_node_emcy(&d->node, code, register_bits(code), info);
    } else {
        irb140_co_node_emcy_clear(&d->node, 0xFF);
    }
    if (n->verbose)
        fprintf(stderr, "irb140-plant: drive %d: EMCY 0x%04x %s\n", d->axis.joint + 1, code, irb140_co_emcy_name(code));
    d->reported = code;
}

void plant402_feedback(plant402 *n, int64_t sim_ns)
{
    (void)sim_ns;
    for (int i = 0; i < n->dof; ++i) {
        plant402_drive *d = &n->drive[i];
        plant_axis_feedback(&d->axis, n->sim->q[i], n->sim->qd[i]);
        report_faults(n, d);
    }
}

void plant402_answer(plant402 *n, int b, int64_t sim_ns)
{
    for (int i = 0; i < n->dof; ++i) {
        plant402_drive *d = &n->drive[i];
        if (d->bus != b) continue;
        irb140_co_node_process(&d->node, sim_ns, &n->out); /* EMCY of this period first */
        irb140_co_node_sync_tpdos(&d->node, sim_ns, &n->out);
        flush(n, b);
    }
    irb140_can_frame f;
    if (n->lockstep && irb140_drive_encode_time(n->sim->t, &f, NULL) == 0) {
        const int rc = irb140_can_send(n->bus[b], &f);
        if (rc && n->verbose) fprintf(stderr, "irb140-plant: send TIME: %s\n", irb140_strerror(rc));
    }
}

void plant402_process(plant402 *n, int64_t sim_ns, int64_t wall_ns)
{
    for (int i = 0; i < n->dof; ++i) {
        plant402_drive *d = &n->drive[i];
        d->node.monitor_ns = wall_ns;
        const unsigned ev = irb140_co_node_process(&d->node, sim_ns, &n->out);
        if (ev & IRB140_CO_NODE_EV_HB_LOST) {
            /* the node sent EMCY 0x8130; a fault reaction's fault code is that one */
            if (plant_axis_connection_lost(&d->axis) == IRB140_CO_EMCY_HEARTBEAT) d->reported = IRB140_CO_EMCY_HEARTBEAT;
            if (n->verbose) fprintf(stderr, "irb140-plant: drive %d: master heartbeat lost\n", i + 1);
        }
        flush(n, d->bus);
    }
}
