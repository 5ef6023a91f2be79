/* Which instruction set the batched forms may use on this CPU (core/lanes_internal.h). */
#include "core/lanes_internal.h"

#if IRB140_HAVE_LANES
int irb140_internal_cpu_has_avx2(void)
{
#if IRB140_HAVE_AVX2_PATH
    /* reads the CPUID result libgcc's constructor stored: no syscall, no lock */
    return __builtin_cpu_supports("avx2") ? 1 : 0;
#else
    return 0;
#endif
}
#endif
