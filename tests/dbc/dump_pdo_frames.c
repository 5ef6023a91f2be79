/*
 * Frames of a bus file's network made by the library's encoders, as JSON lines for
 * tests/dbc/test_dbc.py: {"id", "fd", "data" (hex), "signals": {name: value}}. PDOs by the
 * master-side codec irb140_co_pdo_pack with values spread over each object's range (its
 * extremes included); NMT, SYNC (every counter), TIME, EMCY and heartbeats by their encoders.
 * Usage: dump_pdo_frames BUSFILE MODE
 */
#include <inttypes.h>
#include <stdio.h>
#include <string.h>
#include "irb140/canopen/emcy.h"
#include "irb140/canopen/nmt.h"
#include "irb140/canopen/sync.h"
#include "irb140/drive/bus_file.h"
#include "irb140/drive/drive_protocol.h"
#include "pdo_map.h"

static void emit(const irb140_can_frame *f, const char *signals)
{
    printf("{\"id\": %u, \"fd\": 0, \"data\": \"", (unsigned)f->id);
    for (int i = 0; i < f->len; ++i) printf("%02x", f->data[i]);
    printf("\", \"signals\": {%s}}\n", signals);
}

/* The k-th sample of an object's range: its minimum, maximum, then spread values. */
static int64_t sample(const irb140_co_pdo_map_entry *e, int k)
{
    const int b = e->bits;
    const int64_t lo = e->is_signed ? -(INT64_C(1) << (b - 1)) : 0;
    const int64_t hi = e->is_signed ? (INT64_C(1) << (b - 1)) - 1 : (INT64_C(1) << b) - 1;
    if (k == 0) return lo;
    if (k == 1) return hi;
    const uint64_t span = (uint64_t)(hi - lo);
    return lo + (int64_t)(((uint64_t)k * 2654435761u * 40503u) % (span + 1));
}

static void pdo_frames(const rt_pdo_map *p)
{
    for (int k = 0; k < 5; ++k) {
        int64_t v[IRB140_BUS_MAX_MAP];
        char sig[1024] = "", name[64];
        size_t n = 0;
        for (int i = 0; i < p->count; ++i) {
            v[i] = sample(&p->entry[i], k + i);
            rt_pdo_map_signal_name(p->entry[i].index, p->entry[i].subindex, name, sizeof name);
            n += (size_t)snprintf(sig + n, sizeof sig - n, "%s\"%s\": %" PRId64, i ? ", " : "", name, v[i]);
        }
        irb140_can_frame f;
        memset(&f, 0, sizeof f);
        f.id = p->cob_id;
        const char *reason = NULL;
        if (irb140_co_pdo_pack(p->entry, p->count, v, f.data, &f.len, &reason) == 0) emit(&f, sig);
        else fprintf(stderr, "pack %03X: %s\n", p->cob_id, reason);
    }
}

static void node_frames(const irb140_bus_config *c, irb140_bus_mode mode, int node, int position)
{
    irb140_can_frame f;
    char sig[256], why[200];
    const uint8_t info[5] = {0x01, 0x23, 0x45, 0x67, 0x89}; /* little-endian: 0x8967452301 */
    irb140_co_emcy_encode(0x80u + (unsigned)node, 0x2310, 0x03, info, &f, NULL);
    emit(&f, "\"ErrorCode\": 8976, \"ErrorRegister\": 3, \"ManufacturerError\": 590143103745");
    irb140_co_heartbeat_encode((uint8_t)node, 0x05, &f, NULL);
    emit(&f, "\"State\": 5");
    for (int k = 0; k < c->drives.rpdo_count[mode]; ++k) {
        rt_pdo_map p;
        if (rt_pdo_map_build(&c->drives.rpdo[mode][k], 0, node, position, &p, why, sizeof why) == 0) pdo_frames(&p);
    }
    for (int k = 0; k < c->drives.tpdo_count; ++k) {
        rt_pdo_map p;
        if (rt_pdo_map_build(&c->drives.tpdo[k], 1, node, position, &p, why, sizeof why) == 0) pdo_frames(&p);
    }
    (void)sig;
}

int main(int argc, char **argv)
{
    static irb140_bus_config c;
    if (argc != 3 || irb140_bus_config_load(argv[1], &c, NULL)) {
        fprintf(stderr, "usage: dump_pdo_frames BUSFILE MODE (a loadable bus file)\n");
        return 2;
    }
    irb140_bus_mode mode = c.drives.mode;
    for (int k = 0; k < IRB140_BUS_MODES; ++k)
        if (!strcmp(argv[2], irb140_bus_mode_name((irb140_bus_mode)k))) mode = (irb140_bus_mode)k;
    irb140_can_frame f;
    char sig[128];
    irb140_co_nmt_encode(0x82, 3, &f, NULL);
    emit(&f, "\"Command\": 130, \"Node\": 3");
    for (unsigned n = 1; n <= c.sync_counter_overflow; ++n) {
        irb140_co_sync_encode(0x80, c.sync_counter_overflow, (uint8_t)n, &f, NULL);
        snprintf(sig, sizeof sig, "\"Counter\": %u", n);
        emit(&f, sig);
    }
    irb140_drive_encode_time(3.0 * 86400.0 + 45296.789, &f, NULL); /* day 3, 12:34:56.789 */
    emit(&f, "\"Milliseconds\": 45296789, \"Days\": 3");
    irb140_co_heartbeat_encode(c.master_node_id, 0x05, &f, NULL);
    emit(&f, "\"State\": 5");
    for (int b = 0; b < c.bus_count; ++b)
        for (int i = 0; i < c.bus[b].node_count; ++i) node_frames(&c, mode, c.bus[b].nodes[i], i + 1);
    return 0;
}
