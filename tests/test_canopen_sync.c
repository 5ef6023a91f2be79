/*
 * SYNC producer and consumer (lib/src/canopen/sync.c) in virtual time, against CiA 301 7.2.5
 * and 7.5.2.22: 0x1019 = 0 gives SYNC frames of length 0; 2..240 one byte counting
 * 1, 2, ..., N, 1, ...; 1 and 241..255 are reserved; 0x1019 may change only while 0x1006 is 0
 * (abort 0x08000022); a SYNC of the wrong length is EMCY 0x8240. The timeout is CANopenNode's
 * 1.5 × 0x1006: not at 1.5 periods exactly, a nanosecond later.
 */
#include <string.h>
#include "testutil.h"
#include "irb140/canopen/sync.h"

#define US 1000ll

static void test_init_checks(void **state)
{
    (void)state;
    irb140_co_sync s;
    assert_int_equal(irb140_co_sync_init(&s, 0x80, 1000, 0, NULL), 0);
    assert_int_equal(irb140_co_sync_init(&s, 0x80, 1000, 2, NULL), 0);
    assert_int_equal(irb140_co_sync_init(&s, 0x80, 1000, 240, NULL), 0);
    assert_int_equal(irb140_co_sync_init(&s, 0x80, 1000, 1, NULL), IRB140_E_INVAL);
    assert_int_equal(irb140_co_sync_init(&s, 0x80, 1000, 241, NULL), IRB140_E_INVAL);
    assert_int_equal(irb140_co_sync_init(&s, 0x000, 1000, 0, NULL), IRB140_E_INVAL); /* NMT's id */
    assert_int_equal(irb140_co_sync_init(&s, 0x701, 1000, 0, NULL), IRB140_E_INVAL); /* heartbeat */
    assert_int_equal(irb140_co_sync_init(&s, 0x20000123u, 1000, 0, NULL), 0);        /* 29-bit */
    assert_false(irb140_co_sync_is_producer(&s));
    assert_int_equal(irb140_co_sync_init(&s, 0x40000080u, 1000, 0, NULL), 0);
    assert_true(irb140_co_sync_is_producer(&s));
}

/* Run a producer for n SYNCs; counters[i] of each, the frame checked against the layout. */
static void produce(irb140_co_sync *s, int n, uint8_t *counters)
{
    irb140_can_frame f;
    irb140_co_sync_event ev;
    const int64_t period = (int64_t)s->period_us * US;
    assert_int_equal(irb140_co_sync_produce(s, 0x05, 0, &f, &ev, NULL), 0); /* starts the period */
    for (int i = 0; i < n; ++i) {
        assert_int_equal(irb140_co_sync_produce(s, 0x05, (i + 1) * period - 1, &f, &ev, NULL), 0);
        assert_int_equal(irb140_co_sync_produce(s, 0x05, (i + 1) * period, &f, &ev, NULL), 1);
        assert_int_equal(f.id, 0x080);
        assert_int_equal(f.len, s->overflow ? 1 : 0);
        counters[i] = s->overflow ? f.data[0] : 0;
        assert_int_equal(ev.counter, counters[i]);
    }
}

static void test_producer_counter(void **state)
{
    (void)state;
    irb140_co_sync s;
    uint8_t got[481];
    static const uint8_t want5[12] = {1, 2, 3, 4, 5, 1, 2, 3, 4, 5, 1, 2};
    irb140_co_sync_init(&s, 0x40000080u, 1000, 5, NULL);
    produce(&s, 12, got);
    assert_memory_equal(got, want5, 12);
    irb140_co_sync_init(&s, 0x40000080u, 250, 240, NULL);
    produce(&s, 481, got);
    for (int i = 0; i < 481; ++i) assert_int_equal(got[i], i % 240 + 1);
    irb140_co_sync_init(&s, 0x40000080u, 4000, 0, NULL);
    produce(&s, 3, got); /* length 0 */
}

static void test_producer_states(void **state)
{
    (void)state;
    irb140_co_sync s;
    irb140_can_frame f;
    irb140_co_sync_event ev;
    irb140_co_sync_init(&s, 0x40000080u, 1000, 3, NULL);
    assert_int_equal(irb140_co_sync_produce(&s, 0x7F, 0, &f, &ev, NULL), 0);
    assert_int_equal(irb140_co_sync_produce(&s, 0x7F, 1000 * US, &f, &ev, NULL), 1); /* PRE-OP: yes */
    assert_int_equal(irb140_co_sync_produce(&s, 0x7F, 2000 * US, &f, &ev, NULL), 1);
    assert_int_equal(f.data[0], 2);
    assert_int_equal(irb140_co_sync_produce(&s, 0x04, 3000 * US, &f, &ev, NULL), 0); /* STOPPED: none */
    /* back from STOPPED: the period and the counter start again */
    assert_int_equal(irb140_co_sync_produce(&s, 0x05, 3500 * US, &f, &ev, NULL), 0);
    assert_int_equal(irb140_co_sync_produce(&s, 0x05, 4500 * US, &f, &ev, NULL), 1);
    assert_int_equal(f.data[0], 1);
    /* a consumer does not produce; period 0 produces nothing */
    irb140_co_sync_init(&s, 0x80, 1000, 3, NULL);
    for (int64_t t = 0; t < 10000 * US; t += 100 * US)
        assert_int_equal(irb140_co_sync_produce(&s, 0x05, t, &f, &ev, NULL), 0);
    irb140_co_sync_init(&s, 0x40000080u, 0, 3, NULL);
    for (int64_t t = 0; t < 10000 * US; t += 100 * US)
        assert_int_equal(irb140_co_sync_produce(&s, 0x05, t, &f, &ev, NULL), 0);
}

static void sync_frame(irb140_can_frame *f, uint8_t len, uint8_t counter)
{
    memset(f, 0, sizeof *f);
    f->id = 0x080;
    f->len = len;
    f->data[0] = counter;
}

static void test_consumer_length(void **state)
{
    (void)state;
    irb140_co_sync s;
    irb140_can_frame f;
    irb140_co_sync_event ev;
    irb140_co_sync_init(&s, 0x80, 1000, 5, NULL);
    sync_frame(&f, 1, 3);
    assert_int_equal(irb140_co_sync_receive(&s, &f, 0x05, 0, &ev, NULL), 1);
    assert_int_equal(ev.kind, IRB140_CO_SYNC_EV_SYNC);
    assert_int_equal(ev.counter, 3);
    sync_frame(&f, 0, 0);
    assert_int_equal(irb140_co_sync_receive(&s, &f, 0x05, 0, &ev, NULL), IRB140_E_INVAL);
    assert_int_equal(ev.kind, IRB140_CO_SYNC_EV_LENGTH);
    assert_int_equal(ev.emcy_code, 0x8240);
    assert_int_equal(ev.len, 0);
    irb140_co_sync_init(&s, 0x80, 1000, 0, NULL);
    assert_int_equal(irb140_co_sync_receive(&s, &f, 0x05, 0, &ev, NULL), 1);
    assert_int_equal(ev.counter, 0);
    sync_frame(&f, 1, 1);
    assert_int_equal(irb140_co_sync_receive(&s, &f, 0x05, 0, &ev, NULL), IRB140_E_INVAL);
    assert_int_equal(ev.emcy_code, 0x8240);
    assert_int_equal(ev.len, 1);
    /* another id is no SYNC; STOPPED takes none */
    f.id = 0x081;
    assert_int_equal(irb140_co_sync_receive(&s, &f, 0x05, 0, &ev, NULL), 0);
    sync_frame(&f, 0, 0);
    assert_int_equal(irb140_co_sync_receive(&s, &f, 0x04, 0, &ev, NULL), 0);
}

static void test_consumer_timeout(void **state)
{
    (void)state;
    irb140_co_sync s;
    irb140_can_frame f;
    irb140_co_sync_event ev;
    irb140_co_sync_init(&s, 0x80, 1000, 0, NULL);
    assert_int_equal(irb140_co_sync_process(&s, 0x05, 100000 * US, &ev), 0); /* no SYNC seen yet */
    sync_frame(&f, 0, 0);
    assert_int_equal(irb140_co_sync_receive(&s, &f, 0x05, 200000 * US, &ev, NULL), 1);
    assert_int_equal(irb140_co_sync_process(&s, 0x05, 201500 * US, &ev), 0);
    assert_int_equal(irb140_co_sync_process(&s, 0x05, 201500 * US + 1, &ev), 1);
    assert_int_equal(ev.kind, IRB140_CO_SYNC_EV_TIMEOUT);
    assert_int_equal(ev.elapsed_ns, 1500 * US + 1);
    assert_int_equal(irb140_co_sync_process(&s, 0x05, 300000 * US, &ev), 0); /* once */
    assert_int_equal(irb140_co_sync_receive(&s, &f, 0x05, 300000 * US, &ev, NULL), 1);
    assert_int_equal(irb140_co_sync_process(&s, 0x05, 301500 * US + 1, &ev), 1); /* re-armed */
}

/* A longer consumer timeout (a simulated drive on a machine that is not real time). */
static void test_consumer_timeout_set(void **state)
{
    (void)state;
    irb140_co_sync s;
    irb140_can_frame f;
    irb140_co_sync_event ev;
    irb140_co_sync_init(&s, 0x80, 1000, 0, NULL);
    s.timeout_us = 250000;
    sync_frame(&f, 0, 0);
    assert_int_equal(irb140_co_sync_receive(&s, &f, 0x05, 0, &ev, NULL), 1);
    assert_int_equal(irb140_co_sync_process(&s, 0x05, 1500 * US + 1, &ev), 0); /* 1.5 periods: not yet */
    assert_int_equal(irb140_co_sync_process(&s, 0x05, 250000 * US, &ev), 0);
    assert_int_equal(irb140_co_sync_process(&s, 0x05, 250000 * US + 1, &ev), 1);
    assert_int_equal(ev.elapsed_ns, 250000 * US + 1);
    irb140_co_sync_init(&s, 0x80, 1000, 0, NULL);
    assert_int_equal(s.timeout_us, 0); /* init: CiA 301's 1.5 periods again */
}

static void test_write_checks(void **state)
{
    (void)state;
    irb140_co_sync s;
    irb140_co_sync_init(&s, 0x40000080u, 1000, 0, NULL);
    assert_int_equal(irb140_co_sync_check_overflow(&s, 10), 0x08000022u); /* 0x1006 != 0 */
    irb140_co_sync_set_period(&s, 0);
    assert_int_equal(irb140_co_sync_check_overflow(&s, 10), 0);
    assert_int_equal(irb140_co_sync_check_overflow(&s, 1), 0x06090030u);
    assert_int_equal(irb140_co_sync_check_overflow(&s, 241), 0x06090030u);
    /* a producer keeps its CAN-ID; it may stop producing and change it then */
    assert_int_equal(irb140_co_sync_check_cob_id(&s, 0x40000081u), 0x06090030u);
    assert_int_equal(irb140_co_sync_check_cob_id(&s, 0x00000081u), 0);
    assert_int_equal(irb140_co_sync_check_cob_id(&s, 0x40000080u), 0);
    assert_int_equal(irb140_co_sync_check_cob_id(&s, 0x00000701u), 0x06090030u);
    assert_int_equal(irb140_co_sync_check_cob_id(&s, 0x00000800u), 0x06090030u); /* 12 bits, no bit 29 */
    irb140_co_sync_set_cob_id(&s, 0x00000081u);
    assert_int_equal(irb140_co_sync_check_cob_id(&s, 0x40000090u), 0);
}

static void test_extended_id(void **state)
{
    (void)state;
    irb140_co_sync s;
    irb140_can_frame f;
    irb140_co_sync_event ev;
    irb140_co_sync_init(&s, 0x60012345u, 1000, 2, NULL);
    irb140_co_sync_produce(&s, 0x05, 0, &f, &ev, NULL);
    assert_int_equal(irb140_co_sync_produce(&s, 0x05, 1000 * US, &f, &ev, NULL), 1);
    assert_int_equal(f.id, 0x80012345u); /* EFF flag + 29-bit id */
}

static uint32_t sdo_write(irb140_co_od *od, uint16_t index, uint32_t v, int n)
{
    const uint8_t wire[4] = {(uint8_t)v, (uint8_t)(v >> 8), (uint8_t)(v >> 16), (uint8_t)(v >> 24)};
    uint32_t abort_code = 0;
    irb140_co_od_write(od, index, 0, wire, (uint32_t)n, &abort_code);
    return abort_code;
}

/* CiA 301's order for a new 0x1019 by SDO: 0x1006 = 0, 0x1019, 0x1006 = the period. */
static void test_od_writes(void **state)
{
    (void)state;
    irb140_co_sync s;
    irb140_co_entry t[3];
    irb140_co_od od;
    irb140_can_frame f;
    irb140_co_sync_event ev;
    memset(&od, 0, sizeof od);
    irb140_co_sync_init(&s, 0x80, 1000, 0, NULL);
    assert_int_equal(irb140_co_sync_entries(&s, t, 3), 3);
    assert_int_equal(irb140_co_od_init(&od, t, 3, NULL), 0);
    assert_int_equal(irb140_co_sync_attach(&s, &od), 0);
    assert_int_equal(sdo_write(&od, 0x1019, 12, 1), 0x08000022u);
    assert_int_equal(s.overflow, 0);
    assert_int_equal(sdo_write(&od, 0x1006, 0, 4), 0);
    assert_int_equal(sdo_write(&od, 0x1019, 1, 1), 0x06090030u);
    assert_int_equal(sdo_write(&od, 0x1019, 12, 1), 0);
    assert_int_equal(sdo_write(&od, 0x1006, 1000, 4), 0);
    assert_int_equal(sdo_write(&od, 0x1005, 0x40000080u, 4), 0);
    assert_int_equal(sdo_write(&od, 0x1005, 0x40000081u, 4), 0x06090030u);
    int k = 0;
    for (int64_t tt = 0; k < 13; tt += 250 * US)
        if (irb140_co_sync_produce(&s, 0x05, tt, &f, &ev, NULL) == 1) {
            assert_int_equal(f.len, 1);
            assert_int_equal(f.data[0], k % 12 + 1);
            ++k;
        }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_init_checks),      cmocka_unit_test(test_producer_counter),
        cmocka_unit_test(test_producer_states),  cmocka_unit_test(test_consumer_length),
        cmocka_unit_test(test_consumer_timeout),
        cmocka_unit_test(test_consumer_timeout_set), cmocka_unit_test(test_write_checks),
        cmocka_unit_test(test_extended_id),
        cmocka_unit_test(test_od_writes),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
