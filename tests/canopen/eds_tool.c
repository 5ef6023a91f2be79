/*
 * The C side of tests/canopen/eds_python_canopen.py, one JSON object per line:
 *   eds_tool export FILE        write the test dictionary's EDS to FILE (irb140_co_eds_export)
 *                               and print the dictionary's own table (not the file): the
 *                               values python-canopen must read back from FILE
 *   eds_tool import FILE NODE   read FILE (irb140_co_eds_import) and print what it parsed
 * Exit status 0, or 1 with the library's error (file:line: why) on stderr.
 */
#include <inttypes.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "irb140/canopen/eds.h"
#include "eds_test_od.h"

static void json_string(const char *s, size_t n)
{
    putchar('"');
    for (size_t i = 0; i < n; ++i) {
        const unsigned char c = (unsigned char)s[i];
        if (c == '"' || c == '\\') printf("\\%c", c);
        else if (c < 0x20 || c >= 0x7F) printf("\\u%04x", c);
        else putchar(c);
    }
    putchar('"');
}

static void json_text(const char *key, const char *s)
{
    printf("\"%s\": ", key);
    json_string(s ? s : "", s ? strlen(s) : 0);
}

/* The library's error (file:line: why) on stderr; the exit status 1. */
static int fail(const irb140_error *err)
{
    char msg[600];
    irb140_error_format(err, msg, sizeof msg);
    fprintf(stderr, "eds_tool: %s\n", msg);
    return 1;
}

/* The three names of a device, the opening of a "device" object. */
static void print_device_names(const char *vendor, const char *product, const char *order_code)
{
    printf("{\"device\": {");
    json_text("vendor_name", vendor);
    printf(", ");
    json_text("product_name", product);
    printf(", ");
    json_text("order_code", order_code);
}

/* The entry's current value: integer, float, text, or hex digits for octets. */
static void print_value(const irb140_co_entry *e)
{
    printf(", \"value\": ");
    if (e->type == IRB140_CO_VISIBLE_STRING) {
        json_string(e->data, *e->length);
    } else if (e->type == IRB140_CO_OCTET_STRING || e->type == IRB140_CO_DOMAIN) {
        putchar('"');
        for (uint16_t i = 0; i < *e->length; ++i) printf("%02x", ((const uint8_t *)e->data)[i]);
        putchar('"');
    } else if (e->type == IRB140_CO_REAL32) {
        float f;
        memcpy(&f, e->data, sizeof f);
        printf("%.9g", (double)f);
    } else if (e->type == IRB140_CO_REAL64) {
        double d;
        memcpy(&d, e->data, sizeof d);
        printf("%.17g", d);
    } else if (e->type == IRB140_CO_UNSIGNED64) {
        uint64_t u;
        memcpy(&u, e->data, sizeof u);
        printf("%" PRIu64, u);
    } else {
        printf("%" PRId64, irb140_co_entry_int(e));
    }
}

static int export_test_od(const char *path)
{
    irb140_co_od od;
    irb140_error err;
    if (eds_test_od_init(&od) != 0) return fprintf(stderr, "eds_tool: the test dictionary is invalid\n"), 1;
    if (irb140_co_eds_export(&od, NULL, path, &err) != 0) return fail(&err);
    const irb140_co_device_info *d = &od.info;
    print_device_names(d->vendor_name, d->product_name, d->order_code);
    printf(", \"vendor_number\": %" PRIu32 ", \"product_number\": %" PRIu32 ", \"revision_number\": %" PRIu32,
           d->vendor_number, d->product_number, d->revision_number);
    printf(", \"granularity\": %u, \"nr_rpdo\": %u, \"nr_tpdo\": %u, \"baudrates_kbit\": [", d->granularity,
           d->nr_rpdo, d->nr_tpdo);
    for (int k = 0; k < 8 && d->baudrates_kbit[k]; ++k) printf("%s%" PRIu32, k ? ", " : "", d->baudrates_kbit[k]);
    printf("]}}\n");
    for (int k = 0; k < od.count; ++k) {
        const irb140_co_entry *e = &od.entries[k];
        printf("{\"index\": %u, \"sub\": %u, \"object_type\": %u, \"type\": %u, ", e->index, e->subindex,
               e->object_type, e->type);
        json_text("name", e->name);
        printf(", ");
        json_text("object_name", e->object_name);
        printf(", \"read\": %d, \"write\": %d, \"const\": %d, \"tpdo\": %d, \"rpdo\": %d",
               !!(e->access & IRB140_CO_READ), !!(e->access & IRB140_CO_WRITE), !!(e->access & IRB140_CO_CONST), !!(e->access & IRB140_CO_TPDO),
               !!(e->access & IRB140_CO_RPDO));
        print_value(e);
        if (e->low < e->high) printf(", \"low\": %" PRId64 ", \"high\": %" PRId64, e->low, e->high);
        printf("}\n");
    }
    return 0;
}

static void print_parsed_entry(const irb140_co_eds *eds, const irb140_co_eds_entry *e)
{
    const irb140_co_eds_object *o = irb140_co_eds_find_object(eds, e->index);
    printf("{\"index\": %u, \"sub\": %u, \"object_type\": %u, \"type\": %u, ", e->index, e->subindex, e->object_type,
           e->type);
    json_text("name", e->name);
    printf(", ");
    json_text("object_name", o && o->object_type != IRB140_CO_OBJ_VAR ? o->name : NULL);
    printf(", \"list\": %d, ", o ? (int)o->list : -1);
    json_text("access_type", e->access_type);
    printf(", \"access\": %u, \"pdo_mapping\": %u, \"has_default\": %d, ", e->access, e->pdo_mapping, e->has_default);
    json_text("default_text", e->default_text);
    if (e->type == IRB140_CO_UNSIGNED64) printf(", \"default_int\": %" PRIu64, (uint64_t)e->default_int);
    else printf(", \"default_int\": %" PRId64, e->default_int);
    printf(", \"default_real\": %.17g, \"relative\": %d", e->default_real, e->default_relative);
    if (e->has_low) printf(", \"low\": %" PRId64, e->low);
    if (e->has_high) printf(", \"high\": %" PRId64, e->high);
    printf("}\n");
}

static int import_file(const char *path, int node)
{
    static irb140_co_eds_object objects[512];
    static irb140_co_eds_entry entries[1024];
    static irb140_co_eds eds;
    irb140_error err;
    irb140_co_eds_init(&eds, objects, 512, entries, 1024);
    if (irb140_co_eds_import(path, (uint8_t)node, &eds, &err) != 0) return fail(&err);
    const irb140_co_eds_device *d = &eds.device;
    print_device_names(d->vendor_name, d->product_name, d->order_code);
    printf(", \"vendor_number\": %" PRIu32 ", \"product_number\": %" PRIu32 ", \"revision_number\": %" PRIu32
           ", \"baudrates\": %u, \"granularity\": %u, \"nr_rxpdo\": %u, \"nr_txpdo\": %u, \"simple_boot_up_slave\": %u"
           ", \"dummy_usage\": %u}}\n",
           d->vendor_number, d->product_number, d->revision_number, d->baudrates, d->granularity, d->nr_rxpdo,
           d->nr_txpdo, d->simple_boot_up_slave, eds.dummy_usage);
    for (int k = 0; k < eds.entry_count; ++k) print_parsed_entry(&eds, &eds.entries[k]);
    return 0;
}

int main(int argc, char **argv)
{
    if (argc == 3 && strcmp(argv[1], "export") == 0) return export_test_od(argv[2]);
    if (argc == 4 && strcmp(argv[1], "import") == 0) return import_file(argv[2], atoi(argv[3]));
    fprintf(stderr, "usage: eds_tool export FILE | eds_tool import FILE NODE\n");
    return 2;
}
