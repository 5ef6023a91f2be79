/*
 * The user-space bus's fault injection (docs/can-bus.md), which the fault-injection runs rely
 * on: loss and duplication at the asked rate, the same faults for the same seed, delayed
 * frames released only after their delay, and bad queries refused. Bus ports 47550-47559.
 */
#define _GNU_SOURCE
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <string.h>
#include <time.h>
#include <cmocka.h>
#include "irb140/can.h"

static irb140_can_frame frame(uint32_t id, int k)
{
    irb140_can_frame f;
    memset(&f, 0, sizeof f);
    f.id = id;
    f.len = 2;
    f.data[0] = (uint8_t)k;
    f.data[1] = (uint8_t)(k >> 8);
    return f;
}

/* Send n frames of id 0x100, each followed by a filtered 0x200 one (a datagram without a frame
   for the receiver: it releases a held frame), then 20 more 0x200; return the 0x100 frames
   received, their payload indices in order into seq (if not NULL). */
static int run(const char *rx_spec, const char *tx_spec, int n, int *seq)
{
    irb140_can_bus *rx, *tx;
    irb140_can_options o;
    memset(&o, 0, sizeof o);
    o.rcvbuf_bytes = 1 << 20;
    assert_int_equal(irb140_can_open(&rx, rx_spec, &o), 0);
    assert_int_equal(irb140_can_open(&tx, tx_spec, NULL), 0);
    irb140_can_filter flt = {0x100, 0x7FF};
    assert_int_equal(irb140_can_set_filters(rx, &flt, 1), 0);
    int got = 0;
    for (int k = 0; k < 2 * n + 20; ++k) {
        irb140_can_frame f = k < 2 * n && k % 2 == 0 ? frame(0x100, k / 2) : frame(0x200, k);
        assert_int_equal(irb140_can_send(tx, &f), 0);
        irb140_can_frame r;
        while (irb140_can_receive(rx, &r, 2000) == 0) {
            if (seq) seq[got] = r.data[0] | r.data[1] << 8;
            ++got;
        }
    }
    irb140_can_close(tx);
    irb140_can_close(rx);
    return got;
}

static void test_loss_and_seed(void **state)
{
    (void)state;
    static int a[3000], b[3000];
    const int n1 = run("udp://239.255.40.1:47550?drop=0.1&seed=7", "udp://239.255.40.1:47550", 1000, a);
    const int n2 = run("udp://239.255.40.1:47550?drop=0.1&seed=7", "udp://239.255.40.1:47550", 1000, b);
    print_message("drop 0.1: %d of 1000 received\n", n1);
    assert_true(n1 >= 860 && n1 <= 940);
    assert_int_equal(n1, n2);
    assert_memory_equal(a, b, sizeof(int) * (size_t)n1); /* the same frames lost */
    const int n3 = run("udp://239.255.40.1:47550?drop=0.1&seed=8", "udp://239.255.40.1:47550", 1000, b);
    assert_true(n3 != n1 || memcmp(a, b, sizeof(int) * (size_t)n1) != 0);
    assert_int_equal(run("udp://239.255.40.1:47550", "udp://239.255.40.1:47550", 500, NULL), 500);
}

static void test_duplicates(void **state)
{
    (void)state;
    static int s[3000];
    const int n = run("udp://239.255.40.1:47551?dup=1&seed=1", "udp://239.255.40.1:47551", 200, s);
    assert_int_equal(n, 400);
    int dups = 0;
    for (int k = 1; k < n; ++k) dups += s[k] == s[k - 1] || (k > 1 && s[k] == s[k - 2]);
    assert_true(dups >= 150);
}

static void test_delay(void **state)
{
    (void)state;
    static int s[3000];
    /* every frame delayed 0.1 ms: all still arrive (released by the filtered ones), in order */
    const int n = run("udp://239.255.40.1:47552?delay=1&delay_us=100&seed=1", "udp://239.255.40.1:47552", 100, s);
    assert_true(n >= 84); /* at most 16 held; a release needs the delay to have passed */
    for (int k = 1; k < n; ++k) assert_true(s[k] > s[k - 1]); /* FIFO: order kept */
}

static void test_bad_queries(void **state)
{
    (void)state;
    static const char *bad[] = {"udp://239.255.40.1:47553?drop=2", "udp://239.255.40.1:47553?drop=-0.1",
                                "udp://239.255.40.1:47553?drop=x", "udp://239.255.40.1:47553?loss=0.1",
                                "udp://239.255.40.1:47553?delay_us=-5", "udp://239.255.40.1:47553?seed=",
                                "udp://239.255.40.1:47553?drop"};
    for (size_t k = 0; k < sizeof bad / sizeof bad[0]; ++k) {
        irb140_can_bus *b = (irb140_can_bus *)1;
        const int rc = irb140_can_open(&b, bad[k], NULL);
        if (rc != IRB140_E_INVAL) print_error("'%s' gave %d\n", bad[k], rc);
        assert_int_equal(rc, IRB140_E_INVAL);
        assert_null(b);
    }
    irb140_can_bus *b;
    assert_int_equal(irb140_can_open(&b, "udp://239.255.40.1:47553?drop=0.01&dup=0.01&delay=0.01&delay_us=2000&seed=7", NULL), 0);
    assert_string_equal(irb140_can_spec(b), "udp://239.255.40.1:47553?drop=0.01&dup=0.01&delay=0.01&delay_us=2000&seed=7");
    irb140_can_close(b);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_loss_and_seed),
        cmocka_unit_test(test_duplicates),
        cmocka_unit_test(test_delay),
        cmocka_unit_test(test_bad_queries),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
