/*
 * The bus file loader (lib/src/drive/bus_file.c) on models/irb140-bus.yaml, whose values are
 * written out here, and on broken files: each error names the key
 * and the line, and says why.
 */
#include <stdio.h>
#include <string.h>
#include "testutil.h"
#include "irb140/drive/bus_file.h"

static void test_shipped_file(void **state)
{
    (void)state;
    irb140_bus_config c;
    irb140_error err;
    int rc = irb140_bus_config_load(IRB140_MODELS_DIR "/irb140-bus.yaml", &c, &err);
    if (rc) fail_msg("%s:%d: %s: %s", err.file, err.line, err.key, err.message);
    assert_int_equal(c.master_node_id, 127);
    assert_int_equal(c.bus_count, 3);
    assert_string_equal(c.bus[0].spec, "udp://239.255.40.1:47000");
    assert_string_equal(c.bus[2].spec, "udp://239.255.40.1:47002");
    assert_int_equal(c.bus[1].node_count, 2);
    assert_int_equal(c.bus[1].nodes[0], 3);
    assert_int_equal(c.bus[0].bitrate, 1000000);
    assert_int_equal(c.sync_period_us, 1000);
    assert_int_equal(c.sync_counter_overflow, 12);
    assert_int_equal(c.drives.device_type, 0x00020192u);
    assert_int_equal(c.drives.product_code, 0x140);
    assert_int_equal(c.drives.mode, IRB140_BUS_CST);
    assert_int_equal(c.drives.following_error_window, 0xFFFFFFFFu);
    /* CSP: 0x6040 (16) + 0x607A (32) + 0x60B2 (16), applied on receipt */
    const irb140_bus_pdo *csp = &c.drives.rpdo[IRB140_BUS_CSP][0];
    assert_int_equal(csp->cob_base, 0x200);
    assert_int_equal(csp->transmission, 255);
    assert_int_equal(csp->count, 3);
    assert_int_equal(csp->index[1], 0x607A);
    assert_int_equal(csp->bits[1], 32);
    assert_int_equal(c.drives.tpdo_count, 2);
    assert_int_equal(c.drives.tpdo[1].transmission, 1);
    assert_int_equal(c.drives.tpdo[1].sync_start_position, 0);
    int pos = 0;
    assert_int_equal(irb140_bus_config_bus_of(&c, 4, &pos), 1);
    assert_int_equal(pos, 2);
    assert_int_equal(irb140_bus_config_bus_of(&c, 5, &pos), 2);
    assert_int_equal(pos, 1);
    assert_int_equal(irb140_bus_config_bus_of(&c, 7, &pos), -1);
    assert_int_equal(irb140_bus_mode_cia402(IRB140_BUS_CSP), 8);
}

/* The built-in network is the shipped file, value for value. */
static void test_builtin_is_the_file(void **state)
{
    (void)state;
    irb140_bus_config file, builtin;
    irb140_error err;
    memset(&file, 0xA5, sizeof file);
    memset(&builtin, 0x5A, sizeof builtin);
    if (irb140_bus_config_load(IRB140_MODELS_DIR "/irb140-bus.yaml", &file, &err)) fail_msg("%s", err.message);
    if (irb140_bus_config_builtin(&builtin, &err)) fail_msg("%s:%d: %s", err.file, err.line, err.message);
    assert_memory_equal(&file, &builtin, sizeof file);
}

static void test_set_specs(void **state)
{
    (void)state;
    irb140_bus_config c;
    assert_int_equal(irb140_bus_config_load(IRB140_MODELS_DIR "/irb140-bus.yaml", &c, NULL), 0);
    irb140_bus_config three = c, one = c, four = c;
    irb140_error err;
    assert_int_equal(irb140_bus_config_set_specs(&three, "vcan0,vcan1,vcan2", &err), 0);
    assert_string_equal(three.bus[1].spec, "vcan1");
    assert_string_equal(three.bus[2].spec, "vcan2");
    assert_int_equal(three.bus[2].nodes[1], 6);
    assert_int_equal(irb140_bus_config_set_specs(&one, "udp://239.255.40.1:47404", &err), 0);
    assert_int_equal(one.bus_count, 1);
    assert_int_equal(one.bus[0].node_count, 6);
    assert_int_equal(one.bus[0].nodes[5], 6);
    assert_int_equal(irb140_bus_config_set_specs(&four, "a,b,c,d", &err), IRB140_E_INVAL);
    assert_non_null(strstr(err.message, "4 specs for 3 buses"));
    assert_string_equal(four.bus[0].spec, c.bus[0].spec); /* nothing changed */
    assert_int_equal(irb140_bus_config_set_specs(&four, "a,,", &err), IRB140_E_INVAL);
}

/* The shipped file with one line replaced (`from` must occur). */
static int load_edited(const char *from, const char *to, irb140_error *err)
{
    static char text[8192], edited[8192];
    FILE *f = fopen(IRB140_MODELS_DIR "/irb140-bus.yaml", "r");
    assert_non_null(f);
    const size_t n = fread(text, 1, sizeof text - 1, f);
    fclose(f);
    text[n] = 0;
    const char *at = strstr(text, from);
    assert_non_null(at);
    snprintf(edited, sizeof edited, "%.*s%s%s", (int)(at - text), text, to, at + strlen(from));
    irb140_bus_config c;
    return irb140_bus_config_load_string(edited, strlen(edited), "edited.yaml", &c, err);
}

static void expect_error(const char *from, const char *to, const char *key, const char *why)
{
    irb140_error err;
    if (load_edited(from, to, &err) == 0) fail_msg("'%s' -> '%s' was accepted", from, to);
    if (!strstr(err.key, key) || !strstr(err.message, why))
        fail_msg("'%s' -> '%s': got key '%s' message '%s'", from, to, err.key, err.message);
    assert_true(err.line > 0);
}

/* A TPDO every 4th SYNC staggered by the node's place on its bus (0x1800.6 = position). */
static void test_staggered_tpdo(void **state)
{
    (void)state;
    irb140_error err;
    const char *from = "{cob: 0x280, transmission: 1, map:";
    assert_int_equal(load_edited(from, "{cob: 0x280, transmission: 4, sync_start: position, map:", &err), 0);
    assert_int_not_equal(load_edited(from, "{cob: 0x280, transmission: 4, sync_start: first, map:", &err), 0);
    assert_non_null(strstr(err.key, "sync_start"));
}

static void test_broken_files(void **state)
{
    (void)state;
    expect_error("nodes: [3, 4]", "nodes: [2, 4]", "buses", "node 2 is listed twice");
    expect_error("nodes: [3, 4]", "nodes: [4]", "buses", "node 3 is missing");
    expect_error("counter_overflow: 12", "counter_overflow: 1", "sync.counter_overflow", "reserved");
    expect_error("counter_overflow: 12", "counter_overflow: 241", "sync.counter_overflow", "not an integer in [0, 240]");
    expect_error("\"6071:0:16\"", "\"6071:0:12\"", "drives.rpdo.CST[0].map[1]", "INDEX:SUB:BITS");
    expect_error("\"6041:0:16\", \"6064:0:32\", \"6077:0:16\"", "\"6041:0:16\", \"6064:0:32\", \"6077:0:32\"",
                 "drives.tpdo[0].map", "80 bits mapped");
    expect_error("mode: CST", "mode: PP", "drives.mode", "expected CST, CSP or CSV");
    expect_error("transmission: 1, map: [\"606C", "transmission: 250, map: [\"606C", "drives.tpdo[1].transmission", "reserved");
    expect_error("heartbeat_ms: 20", "heartbeat_ms: 20\n  heartbeat_period: 5", "master", "heartbeat_period");
    expect_error("cob: 0x280", "cob: 0x281", "drives.tpdo[1].cob", "not a COB-ID base");
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_shipped_file),
        cmocka_unit_test(test_builtin_is_the_file),
        cmocka_unit_test(test_set_specs),
        cmocka_unit_test(test_staggered_tpdo),
        cmocka_unit_test(test_broken_files),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
