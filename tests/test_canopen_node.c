/*
 * The CiA 301 slave node (lib/src/canopen/node.c, node_cycle.c) with the library's SDO client
 * as its master, in lockstep virtual time: expected frames and values from CiA 301 (boot-up
 * 0x700 + node carrying 0x00; heartbeat states 0x7F/0x05/0x04; NMT commands 0x01, 0x02,
 * 0x80, 0x82; SDO expedited for <= 4 bytes and segmented beyond; the PDO remapping order of
 * CiA 301 7.5.2.35 with abort 0x08000022 out of order; transmission type N every N-th SYNC
 * from the SYNC start value; heartbeat consumer loss once "more than" the consumer time after
 * the last heartbeat, EMCY 0x8130) and the node's own configuration.
 */
#include <string.h>
#include "testutil.h"
#include "irb140/canopen/node.h"

#define MS 1000000ll
#define NODE 3
#define NAME "IRB 140 joint drive (test node)"

static struct {
    int16_t target;   /* 0x2000, RPDO-mappable */
    int32_t position; /* 0x2001, TPDO-mappable */
    uint16_t status;  /* 0x2002, TPDO-mappable */
} app;

static irb140_co_node node;
static irb140_can_frame frames[32];
static irb140_co_node_out out;
static int64_t now;

static void setup_node(void)
{
    static const irb140_co_entry entries[] = {
        {.index = 0x2002, .object_type = IRB140_CO_OBJ_VAR, .type = IRB140_CO_UNSIGNED16,
         .access = IRB140_CO_READ | IRB140_CO_TPDO, .name = "Status", .data = &app.status, .size = 2},
        {.index = 0x2000, .object_type = IRB140_CO_OBJ_VAR, .type = IRB140_CO_INTEGER16,
         .access = IRB140_CO_RW | IRB140_CO_RPDO, .name = "Target", .data = &app.target, .size = 2},
        {.index = 0x2001, .object_type = IRB140_CO_OBJ_VAR, .type = IRB140_CO_INTEGER32,
         .access = IRB140_CO_READ | IRB140_CO_TPDO, .name = "Position", .data = &app.position, .size = 4},
    };
    irb140_co_node_config c = {.node_id = NODE, .device_type = 0x00020192u, .device_name = NAME,
                               .vendor_id = 0, .product_code = 0x140, .revision = 0x00010000u, .serial = 7,
                               .heartbeat_ms = 100, .sync_overflow = 12, .app = entries, .app_count = 3};
    c.rpdo[0] = (struct irb140_co_node_pdo_default){255, 0, 1, {IRB140_CO_PDO_MAP(0x2000, 0, 16)}};
    c.tpdo[0] = (struct irb140_co_node_pdo_default){1, 0, 2, {IRB140_CO_PDO_MAP(0x2002, 0, 16),
                                                              IRB140_CO_PDO_MAP(0x2001, 0, 32)}};
    c.tpdo[1] = (struct irb140_co_node_pdo_default){4, 2, 1, {IRB140_CO_PDO_MAP(0x2001, 0, 32)}};
    memset(&app, 0, sizeof app);
    const char *why = NULL;
    assert_int_equal(irb140_co_node_init(&node, &c, &why), 0);
    out = (irb140_co_node_out){frames, 32, 0, 0};
    now = 0;
}

static int setup(void **s) { (void)s; setup_node(); return 0; }

static irb140_can_frame frame_of(uint32_t id, int len, const uint8_t *data)
{
    irb140_can_frame f;
    memset(&f, 0, sizeof f);
    f.id = id, f.len = (uint8_t)len;
    if (len) memcpy(f.data, data, (size_t)len);
    return f;
}

static void nmt(uint8_t cs)
{
    const uint8_t d[2] = {cs, NODE};
    const irb140_can_frame f = frame_of(0, 2, d);
    irb140_co_node_receive(&node, &f, now, &out);
}

/* One SDO transfer to the end: each request through the node, each answer to the client. */
static int sdo(irb140_co_sdo_direction dir, uint16_t index, uint8_t sub, uint8_t *buf, uint32_t len,
               uint32_t *abort, int *frames_used)
{
    irb140_co_sdo_client c;
    irb140_can_frame tx;
    irb140_co_sdo_client_init(&c, NODE, 0);
    if (dir == IRB140_CO_SDO_UPLOAD) irb140_co_sdo_client_start_upload(&c, index, sub, buf, len, now, &tx);
    else irb140_co_sdo_client_start_download(&c, index, sub, buf, len, now, &tx);
    int rc = IRB140_E_AGAIN, n = 0;
    for (int guard = 0; rc == IRB140_E_AGAIN && guard < 100; ++guard) {
        out.count = 0;
        irb140_co_node_receive(&node, &tx, now, &out);
        ++n;
        if (out.count != 1) return -1000 - out.count;
        int have = 0;
        rc = irb140_co_sdo_client_process(&c, &frames[0], now, &tx, &have);
    }
    out.count = 0;
    *abort = c.abort_code;
    if (frames_used) *frames_used = n;
    return dir == IRB140_CO_SDO_UPLOAD && rc == 0 ? (int)c.length : rc;
}

static uint32_t write_u32(uint16_t index, uint8_t sub, uint32_t v, int size)
{
    uint8_t b[4] = {(uint8_t)v, (uint8_t)(v >> 8), (uint8_t)(v >> 16), (uint8_t)(v >> 24)};
    uint32_t abort = 0;
    const int rc = sdo(IRB140_CO_SDO_DOWNLOAD, index, sub, b, (uint32_t)size, &abort, NULL);
    return rc == 0 ? 0 : abort ? abort : 0xFFFFFFFFu;
}

static uint32_t read_u32(uint16_t index, uint8_t sub)
{
    uint8_t b[4] = {0};
    uint32_t abort = 0;
    const int n = sdo(IRB140_CO_SDO_UPLOAD, index, sub, b, 4, &abort, NULL);
    assert_true(n > 0);
    return (uint32_t)b[0] | (uint32_t)b[1] << 8 | (uint32_t)b[2] << 16 | (uint32_t)b[3] << 24;
}

static void boot(void)
{
    assert_int_equal(irb140_co_node_boot(&node, now, &out), 0);
}

static void test_bootup_and_nmt(void **s)
{
    (void)s;
    boot();
    assert_int_equal(out.count, 1);
    assert_int_equal(frames[0].id, 0x700 + NODE);
    assert_int_equal(frames[0].len, 1);
    assert_int_equal(frames[0].data[0], 0x00);
    assert_int_equal(irb140_co_node_state(&node), 0x7F);
    out.count = 0;
    /* heartbeat every 0x1017 = 100 ms from the boot-up, carrying PRE-OPERATIONAL */
    irb140_co_node_process(&node, now, &out);
    now = 100 * MS;
    irb140_co_node_process(&node, now, &out);
    assert_int_equal(out.count, 1);
    assert_int_equal(frames[0].id, 0x700 + NODE);
    assert_int_equal(frames[0].data[0], 0x7F);
    out.count = 0;
    /* start: OPERATIONAL, announced at once by the heartbeat */
    nmt(0x01);
    assert_int_equal(irb140_co_node_state(&node), 0x05);
    irb140_co_node_process(&node, now, &out);
    assert_int_equal(out.count, 1);
    assert_int_equal(frames[0].data[0], 0x05);
    out.count = 0;
    nmt(0x02);
    assert_int_equal(irb140_co_node_state(&node), 0x04);
    /* STOPPED: no SDO answer */
    uint8_t cmd[8] = {0x40, 0x00, 0x10, 0x00};
    const irb140_can_frame req = frame_of(0x600 + NODE, 8, cmd);
    irb140_co_node_receive(&node, &req, now, &out);
    assert_int_equal(out.count, 0);
    nmt(0x80);
    assert_int_equal(irb140_co_node_state(&node), 0x7F);
    /* reset communication: 0x1017 back to its power-on value, boot-up again */
    assert_int_equal(write_u32(0x1017, 0, 250, 2), 0);
    assert_int_equal(read_u32(0x1017, 0), 250);
    nmt(0x82);
    assert_int_equal(out.count, 1);
    assert_int_equal(frames[0].id, 0x700 + NODE);
    assert_int_equal(frames[0].data[0], 0x00);
    out.count = 0;
    assert_int_equal(irb140_co_node_state(&node), 0x7F);
    assert_int_equal(read_u32(0x1017, 0), 100);
    /* reset node: boot-up again, and the application is told to reset its objects */
    const uint8_t d[2] = {0x81, 0}; /* node 0: every node */
    const irb140_can_frame f = frame_of(0, 2, d);
    const unsigned ev = irb140_co_node_receive(&node, &f, now, &out);
    assert_true(ev & IRB140_CO_NODE_EV_RESET_APP);
    assert_int_equal(out.count, 1);
    assert_int_equal(frames[0].data[0], 0x00);
    out.count = 0;
    /* another node's command is not this node's */
    const uint8_t other[2] = {0x01, NODE + 1};
    const irb140_can_frame g = frame_of(0, 2, other);
    assert_int_equal(irb140_co_node_receive(&node, &g, now, &out), 0);
    assert_int_equal(irb140_co_node_state(&node), 0x7F);
}

static void test_sdo_expedited_and_segmented(void **s)
{
    (void)s;
    boot();
    out.count = 0;
    assert_int_equal(read_u32(0x1000, 0), 0x00020192u);
    assert_int_equal(read_u32(0x1018, 2), 0x140u);
    assert_int_equal(read_u32(0x1018, 4), 7u);
    uint8_t name[64] = {0};
    uint32_t abort = 0;
    int used = 0;
    const int n = sdo(IRB140_CO_SDO_UPLOAD, 0x1008, 0, name, sizeof name, &abort, &used);
    assert_int_equal(n, (int)strlen(NAME));
    assert_memory_equal(name, NAME, strlen(NAME));
    /* segmented: the initiate, then ceil(len / 7) segments */
    assert_int_equal(used, 1 + ((int)strlen(NAME) + 6) / 7);
    /* 0x1000 is const: abort 0x06010002 */
    assert_int_equal(write_u32(0x1000, 0, 1, 4), 0x06010002u);
    /* an object the node does not have */
    uint8_t b[4];
    assert_true(sdo(IRB140_CO_SDO_UPLOAD, 0x2100, 0, b, 4, &abort, NULL) < 0);
    assert_int_equal(abort, 0x06020000u);
}

static void test_pdo_remap_order(void **s)
{
    (void)s;
    boot();
    out.count = 0;
    /* out of order: mapping while the PDO is valid */
    assert_int_equal(write_u32(0x1A00, 0, 0, 1), 0x08000022u);
    /* CiA 301 order: invalidate, count 0, entries, count, validate */
    const uint32_t cob = read_u32(0x1800, 1);
    assert_int_equal(cob, 0x180 + NODE);
    assert_int_equal(write_u32(0x1800, 1, cob | 0x80000000u, 4), 0);
    assert_int_equal(write_u32(0x1A00, 1, IRB140_CO_PDO_MAP(0x2001, 0, 32), 4), 0x08000022u); /* sub 0 still 2 */
    assert_int_equal(write_u32(0x1A00, 0, 0, 1), 0);
    assert_int_equal(write_u32(0x1A00, 1, IRB140_CO_PDO_MAP(0x2001, 0, 32), 4), 0);
    assert_int_equal(write_u32(0x1A00, 2, IRB140_CO_PDO_MAP(0x2000, 0, 16), 4), 0); /* stored, checked at sub 0 */
    assert_int_equal(write_u32(0x1A00, 0, 2, 1), 0x06040041u); /* 0x2000 is not TPDO-mappable */
    assert_int_equal(write_u32(0x1A00, 2, IRB140_CO_PDO_MAP(0x2002, 0, 16), 4), 0);
    assert_int_equal(write_u32(0x1A00, 0, 2, 1), 0);
    assert_int_equal(write_u32(0x1800, 1, cob, 4), 0);
    /* the new mapping on the wire: position then status */
    nmt(0x01);
    app.position = -2, app.status = 0x1237;
    const uint8_t c1 = 1;
    const irb140_can_frame sync = frame_of(0x080, 1, &c1);
    assert_true(irb140_co_node_receive(&node, &sync, now, &out) & IRB140_CO_NODE_EV_SYNC);
    out.count = 0;
    irb140_co_node_sync_tpdos(&node, now, &out);
    assert_int_equal(out.count, 1);
    const uint8_t want[6] = {0xFE, 0xFF, 0xFF, 0xFF, 0x37, 0x12};
    assert_int_equal(frames[0].id, 0x180 + NODE);
    assert_int_equal(frames[0].len, 6);
    assert_memory_equal(frames[0].data, want, 6);
}

static void test_sync_tpdos_and_rpdo(void **s)
{
    (void)s;
    boot();
    out.count = 0;
    /* PRE-OPERATIONAL: a SYNC sends no PDO, an RPDO is not taken */
    uint8_t c = 1;
    irb140_can_frame sync = frame_of(0x080, 1, &c);
    irb140_co_node_receive(&node, &sync, now, &out);
    assert_int_equal(irb140_co_node_sync_tpdos(&node, now, &out), 0);
    const uint8_t t[2] = {0x34, 0xF2}; /* -3532 */
    const irb140_can_frame rpdo = frame_of(0x200 + NODE, 2, t);
    assert_int_equal(irb140_co_node_receive(&node, &rpdo, now, &out), 0);
    assert_int_equal(app.target, 0);
    nmt(0x01);
    assert_int_equal(irb140_co_node_receive(&node, &rpdo, now, &out), IRB140_CO_NODE_EV_RPDO);
    assert_int_equal(app.target, -3532);
    /* TPDO1 every SYNC; TPDO2 (type 4, start 2) at counters 2, 6, 10, 2 (overflow 12) */
    int tpdo2_at[8], k2 = 0;
    for (int i = 0; i < 16; ++i) {
        c = (uint8_t)(i % 12 + 1);
        sync = frame_of(0x080, 1, &c);
        now += MS;
        app.position = 1000 + i;
        out.count = 0;
        assert_int_equal(irb140_co_node_receive(&node, &sync, now, &out), IRB140_CO_NODE_EV_SYNC);
        assert_int_equal(node.sync_counter, c);
        irb140_co_node_sync_tpdos(&node, now, &out);
        int seen1 = 0;
        for (int k = 0; k < out.count; ++k) {
            if (frames[k].id == 0x180 + NODE) {
                ++seen1;
                assert_int_equal(frames[k].data[2], (uint8_t)(1000 + i));
            }
            if (frames[k].id == 0x280 + NODE && k2 < 8) tpdo2_at[k2++] = c;
        }
        assert_int_equal(seen1, 1);
    }
    assert_int_equal(k2, 4);
    assert_int_equal(tpdo2_at[0], 2);
    assert_int_equal(tpdo2_at[1], 6);
    assert_int_equal(tpdo2_at[2], 10);
    assert_int_equal(tpdo2_at[3], 2);
}

static void test_heartbeat_consumer_deadline(void **s)
{
    (void)s;
    boot();
    out.count = 0;
    /* monitor the master (127) with 100 ms */
    assert_int_equal(write_u32(0x1016, 1, (127u << 16) | 100u, 4), 0);
    assert_int_equal(read_u32(0x1016, 1), (127u << 16) | 100u);
    now = 5 * MS;
    const uint8_t st = 0x05;
    const irb140_can_frame hb = frame_of(0x700 + 127, 1, &st);
    irb140_co_node_receive(&node, &hb, now, &out);
    const int64_t deadline = now + 100 * MS;
    now = deadline;
    out.count = 0;
    assert_int_equal(irb140_co_node_process(&node, now, &out) & IRB140_CO_NODE_EV_HB_LOST, 0);
    now = deadline + 1;
    out.count = 0;
    assert_int_equal(irb140_co_node_process(&node, now, &out) & IRB140_CO_NODE_EV_HB_LOST, IRB140_CO_NODE_EV_HB_LOST);
    assert_int_equal(node.hb_event.node_id, 127);
    int emcy = 0;
    for (int k = 0; k < out.count; ++k)
        if (frames[k].id == 0x080 + NODE) {
            ++emcy;
            assert_int_equal(frames[k].data[0] | frames[k].data[1] << 8, 0x8130);
            assert_int_equal(frames[k].data[2] & 0x11, 0x11); /* generic + communication */
        }
    assert_int_equal(emcy, 1);
    /* once */
    out.count = 0;
    now += 50 * MS;
    assert_int_equal(irb140_co_node_process(&node, now, &out) & IRB140_CO_NODE_EV_HB_LOST, 0);
    /* 0x1003 history has it */
    assert_int_equal(read_u32(0x1003, 0), 1);
    assert_int_equal(read_u32(0x1003, 1) & 0xFFFF, 0x8130);
}

static void test_monitor_floor_and_clock(void **s)
{
    (void)s;
    boot();
    node.monitor_floor_ms = 250;
    assert_int_equal(write_u32(0x1016, 1, (127u << 16) | 100u, 4), 0);
    node.monitor_ns = 1000 * MS; /* the consumer's own clock */
    const uint8_t st = 0x05;
    const irb140_can_frame hb = frame_of(0x700 + 127, 1, &st);
    irb140_co_node_receive(&node, &hb, 0, &out);
    node.monitor_ns = 1000 * MS + 250 * MS;
    assert_int_equal(irb140_co_node_process(&node, 999 * MS, &out) & IRB140_CO_NODE_EV_HB_LOST, 0);
    node.monitor_ns += 1;
    assert_true(irb140_co_node_process(&node, 0, &out) & IRB140_CO_NODE_EV_HB_LOST);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test_setup(test_bootup_and_nmt, setup),
        cmocka_unit_test_setup(test_sdo_expedited_and_segmented, setup),
        cmocka_unit_test_setup(test_pdo_remap_order, setup),
        cmocka_unit_test_setup(test_sync_tpdos_and_rpdo, setup),
        cmocka_unit_test_setup(test_heartbeat_consumer_deadline, setup),
        cmocka_unit_test_setup(test_monitor_floor_and_clock, setup),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
