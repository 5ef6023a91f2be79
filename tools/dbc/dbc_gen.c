/*
 * irb140-dbc-gen BUSFILE [--mode CST|CSP|CSV]: the DBC of the arm's CANopen network (bus file
 * irb140-bus/1) on stdout: NMT, SYNC (counter 1..0x1019), TIME, the master's heartbeat, and per
 * node its EMCY, heartbeat, RPDOs (of the mode: the file's unless --mode) and TPDOs with one
 * signal per mapped object (little-endian, signed as the CiA 402 object, in the object's bus
 * unit: increments, increments/s, per-mille of the rated torque 0x6076 or current 0x6075). The
 * mapping goes through rt/pdo_map.c, the executive's own, so the DBC is the network it runs.
 */
#include <stdio.h>
#include <string.h>
#include "irb140/drive/bus_file.h"
#include "pdo_map.h"

static void signal_line(const char *name, int start, int bits, int is_signed, const char *unit, const char *rx)
{
    const long long lo = is_signed ? -(1LL << (bits - 1)) : 0;
    const long long hi = is_signed ? (1LL << (bits - 1)) - 1 : (bits >= 63 ? 0x7FFFFFFFFFFFFFFFLL : (1LL << bits) - 1);
    printf(" SG_ %s : %d|%d@1%c (1,0) [%lld|%lld] \"%s\" %s\n", name, start, bits, is_signed ? '-' : '+', lo, hi, unit,
           rx);
}

static void pdo_message(const rt_pdo_map *p, const char *kind, int number, int node, const char *tx, const char *rx)
{
    printf("\nBO_ %u %s%d_Node%d: %u %s\n", p->cob_id, kind, number, node, p->length, tx);
    int bit = 0;
    for (int k = 0; k < p->count; ++k) {
        char name[64];
        rt_pdo_map_signal_name(p->entry[k].index, p->entry[k].subindex, name, sizeof name);
        signal_line(name, bit, p->entry[k].bits, p->entry[k].is_signed, rt_pdo_map_unit(p->entry[k].index), rx);
        bit += p->entry[k].bits;
    }
}

static void header(const irb140_bus_config *c)
{
    printf("VERSION \"\"\n\nNS_ :\n    CM_\n    BA_DEF_\n    BA_\n    VAL_\n\nBS_:\n\nBU_: Master");
    for (int b = 0; b < c->bus_count; ++b)
        for (int i = 0; i < c->bus[b].node_count; ++i) printf(" Drive%u", c->bus[b].nodes[i]);
    printf("\n\nBO_ 0 NMT: 2 Master\n");
    signal_line("Command", 0, 8, 0, "", "Vector__XXX");
    signal_line("Node", 8, 8, 0, "", "Vector__XXX");
    printf("\nBO_ 128 SYNC: 1 Master\n");
    printf(" SG_ Counter : 0|8@1+ (1,0) [1|%u] \"\" Vector__XXX\n", c->sync_counter_overflow);
    printf("\nBO_ 256 TIME: 6 Vector__XXX\n");
    printf(" SG_ Milliseconds : 0|28@1+ (1,0) [0|86399999] \"ms\" Vector__XXX\n");
    signal_line("Days", 32, 16, 0, "days", "Vector__XXX");
    printf("\nBO_ %u Heartbeat_Master: 1 Master\n", 0x700u + c->master_node_id);
    signal_line("State", 0, 7, 0, "", "Vector__XXX");
}

static int node_messages(const irb140_bus_config *c, irb140_bus_mode mode, int node, int position)
{
    char tx[16], why[200];
    snprintf(tx, sizeof tx, "Drive%d", node);
    printf("\nBO_ %u EMCY_Node%d: 8 %s\n", 0x80u + (unsigned)node, node, tx);
    signal_line("ErrorCode", 0, 16, 0, "", "Master");
    signal_line("ErrorRegister", 16, 8, 0, "", "Master");
    signal_line("ManufacturerError", 24, 40, 0, "", "Master");
    printf("\nBO_ %u Heartbeat_Node%d: 1 %s\n", 0x700u + (unsigned)node, node, tx);
    signal_line("State", 0, 7, 0, "", "Master");
    for (int k = 0; k < c->drives.rpdo_count[mode]; ++k) {
        rt_pdo_map p;
        if (rt_pdo_map_build(&c->drives.rpdo[mode][k], 0, node, position, &p, why, sizeof why)) {
            fprintf(stderr, "irb140-dbc-gen: node %d RPDO%d: %s\n", node, k + 1, why);
            return -1;
        }
        pdo_message(&p, "RPDO", k + 1, node, "Master", tx);
    }
    for (int k = 0; k < c->drives.tpdo_count; ++k) {
        rt_pdo_map p;
        if (rt_pdo_map_build(&c->drives.tpdo[k], 1, node, position, &p, why, sizeof why)) {
            fprintf(stderr, "irb140-dbc-gen: node %d TPDO%d: %s\n", node, k + 1, why);
            return -1;
        }
        pdo_message(&p, "TPDO", k + 1, node, tx, "Master");
    }
    return 0;
}

int main(int argc, char **argv)
{
    if (argc != 2 && !(argc == 4 && !strcmp(argv[2], "--mode"))) {
        fprintf(stderr, "Usage: irb140-dbc-gen BUSFILE [--mode CST|CSP|CSV]  (the DBC on stdout)\n");
        return 2;
    }
    static irb140_bus_config c;
    irb140_error err;
    memset(&err, 0, sizeof err);
    if (irb140_bus_config_load(argv[1], &c, &err)) {
        char msg[800];
        irb140_error_format(&err, msg, sizeof msg);
        fprintf(stderr, "irb140-dbc-gen: %s\n", msg);
        return 1;
    }
    irb140_bus_mode mode = c.drives.mode;
    if (argc == 4) {
        int found = 0;
        for (int k = 0; k < IRB140_BUS_MODES; ++k)
            if (!strcmp(argv[3], irb140_bus_mode_name((irb140_bus_mode)k))) mode = (irb140_bus_mode)k, found = 1;
        if (!found) {
            fprintf(stderr, "irb140-dbc-gen: --mode: '%s' is not CST, CSP or CSV\n", argv[3]);
            return 2;
        }
    }
    header(&c);
    for (int b = 0; b < c.bus_count; ++b)
        for (int i = 0; i < c.bus[b].node_count; ++i)
            if (node_messages(&c, mode, c.bus[b].nodes[i], i + 1)) return 1;
    return 0;
}
