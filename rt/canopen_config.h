/*
 * The SDO side of the master's boot (setup code only: every call blocks up to the SDO
 * timeout). One expedited transfer per object; every failure names the node, the object, the
 * abort code with its CiA 301 text and what was expected.
 */
#ifndef RT_CANOPEN_CONFIG_H
#define RT_CANOPEN_CONFIG_H

#include <stddef.h>
#include <stdint.h>
#include "irb140/can/can.h"
#include "canopen_master.h"

typedef struct rt_co_sdo_ctx {
    irb140_can_bus *bus;
    uint8_t node;
    int64_t timeout_ns;
    int verbose;                /* print each write */
    char *why;
    size_t size;
} rt_co_sdo_ctx;

/* Read (index, sub) of `bytes` (1, 2, 4) bytes, zero-extended into *value. */
int rt_co_sdo_read(rt_co_sdo_ctx *c, uint16_t index, uint8_t sub, int bytes, uint32_t *value);
/* Write it, then read it back and compare. */
int rt_co_sdo_write_checked(rt_co_sdo_ctx *c, uint16_t index, uint8_t sub, int bytes, uint32_t value);
/* The whole configuration of one node in CiA 301 order (docs/can-protocol.md). */
int rt_co_config_node(const rt_co_master *m, const rt_co_node *n, rt_co_sdo_ctx *c);
/* 0x60C2 for the rate: value · 10^index s exactly, value 1..255, index -3 or -6 (-1: none). */
int rt_co_interpolation_period(double rate_hz, uint8_t *value, int8_t *index);

#endif
