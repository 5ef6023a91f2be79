/* The shipped bus file, built in (bus_file.h). lib/CMakeLists.txt writes its bytes into
   irb140_bus_builtin.inc at configure time, so the file stays the only copy. */
#include "irb140/drive/bus_file.h"

static const unsigned char builtin_yaml[] = {
#include "irb140_bus_builtin.inc"
};

int irb140_bus_config_builtin(irb140_bus_config *out, irb140_error *err)
{
    return irb140_bus_config_load_string((const char *)builtin_yaml, sizeof builtin_yaml,
                                         "models/irb140-bus.yaml (built in)", out, err);
}
