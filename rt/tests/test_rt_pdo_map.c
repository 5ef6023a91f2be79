/* The bus file's PDO mappings as the master's codec (rt/pdo_map.c), against CiA 402's object
   types (IEC 61800-7-201 table: 6041h UNSIGNED16, 6064h INTEGER32, 6077h INTEGER16, ...) and
   the interpolation period 60C2h = value · 10^index s (CiA 402 6.8.3). */
#include <string.h>
#include "testutil.h"
#include "canopen_config.h"
#include "pdo_map.h"

static irb140_bus_pdo pdo_of(uint32_t base, uint8_t transmission, int n, const uint16_t *index, const uint8_t *bits)
{
    irb140_bus_pdo p;
    memset(&p, 0, sizeof p);
    p.cob_base = base;
    p.transmission = transmission;
    p.count = n;
    for (int k = 0; k < n; ++k) {
        p.index[k] = index[k];
        p.bits[k] = bits[k];
    }
    return p;
}

static void tpdo1_signedness_from_the_profile(void **state)
{
    (void)state;
    const uint16_t index[] = {0x6041, 0x6064, 0x6077};
    const uint8_t bits[] = {16, 32, 16};
    irb140_bus_pdo p = pdo_of(0x180, 1, 3, index, bits);
    rt_pdo_map m;
    char why[200];
    assert_int_equal(rt_pdo_map_build(&p, 1, 5, 2, &m, why, sizeof why), 0);
    assert_int_equal(m.cob_id, 0x185);
    assert_int_equal(m.length, 8);
    assert_int_equal(m.entry[0].is_signed, 0); /* statusword UNSIGNED16 */
    assert_int_equal(m.entry[1].is_signed, 1); /* position actual INTEGER32 */
    assert_int_equal(m.entry[2].is_signed, 1); /* torque actual INTEGER16 */
    assert_int_equal(rt_pdo_map_entry_value(&m, 1), 0x60640020u);
    assert_int_equal(m.sync_start, 0);
    p.sync_start_position = 1;
    assert_int_equal(rt_pdo_map_build(&p, 1, 5, 2, &m, why, sizeof why), 0);
    assert_int_equal(m.sync_start, 2); /* the node's position on its bus */
    /* a torque read back through the codec keeps its sign */
    int64_t v[3] = {0x0027, -123456, -500}, back[3];
    uint8_t data[8], len;
    assert_int_equal(irb140_co_pdo_pack(m.entry, 3, v, data, &len, NULL), 0);
    assert_int_equal(irb140_co_pdo_unpack(m.entry, 3, data, len, back, NULL), 0);
    assert_int_equal(back[1], -123456);
    assert_int_equal(back[2], -500);
}

static void bad_mappings_are_refused_with_the_reason(void **state)
{
    (void)state;
    rt_pdo_map m;
    char why[200];
    const uint16_t wrong_length[] = {0x6064};
    const uint8_t bits16[] = {16};
    irb140_bus_pdo p = pdo_of(0x180, 1, 1, wrong_length, bits16);
    assert_int_equal(rt_pdo_map_build(&p, 1, 1, 1, &m, why, sizeof why), -1);
    assert_non_null(strstr(why, "mapping 6064:0 ("));
    assert_non_null(strstr(why, "16 bits, the object's INTEGER32 has 32"));
    const uint16_t read_only_in_rpdo[] = {0x6041};
    p = pdo_of(0x200, 255, 1, read_only_in_rpdo, bits16);
    assert_int_equal(rt_pdo_map_build(&p, 0, 1, 1, &m, why, sizeof why), -1);
    assert_non_null(strstr(why, "not mappable into an RPDO"));
    const uint16_t unknown[] = {0x6123};
    p = pdo_of(0x200, 255, 1, unknown, bits16);
    assert_int_equal(rt_pdo_map_build(&p, 0, 1, 1, &m, why, sizeof why), -1);
    assert_non_null(strstr(why, "not an object of the CiA 402 profile"));
}

static void interpolation_period_of_the_rate(void **state)
{
    (void)state;
    uint8_t v;
    int8_t i;
    assert_int_equal(rt_co_interpolation_period(1000, &v, &i), 0);
    assert_int_equal(v, 1);
    assert_int_equal(i, -3);
    assert_int_equal(rt_co_interpolation_period(500, &v, &i), 0);
    assert_int_equal(v, 2);
    assert_int_equal(i, -3);
    assert_int_equal(rt_co_interpolation_period(4000, &v, &i), 0); /* 250 us */
    assert_int_equal(v, 250);
    assert_int_equal(i, -6);
    assert_int_equal(rt_co_interpolation_period(2500, &v, &i), 0); /* 400 us = 4 · 10^-4 */
    assert_int_equal(v, 4);
    assert_int_equal(i, -4);
    assert_int_equal(rt_co_interpolation_period(300, &v, &i), -1); /* 3333.3 us: none exact */
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(tpdo1_signedness_from_the_profile),
        cmocka_unit_test(bad_mappings_are_refused_with_the_reason),
        cmocka_unit_test(interpolation_period_of_the_rate),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
