/* libFuzzer: the model-file parser (irb140_model_load_string). */
#include <stddef.h>
#include <stdint.h>
#include "irb140/irb140.h"

int LLVMFuzzerTestOneInput(const uint8_t *d, size_t n)
{
    static irb140_model m;
    irb140_error err;
    char buf[800];
    int rc = irb140_model_load_string((const char *)d, (unsigned long)n, "fuzz.yaml", &m, &err);
    if (rc) irb140_error_format(&err, buf, sizeof buf);
    return 0;
}
