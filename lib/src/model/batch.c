/* The batched forms' workspace and their choice of kernel (irb140/model/batch.h). */
#include <string.h>
#include "model/batch_internal.h"

void irb140_batch_data_init(irb140_batch_data *work)
{
    if (!work) return;
    memset(work, 0, sizeof *work);
    work->path = IRB140_BATCH_AUTO;
}

int irb140_internal_batch_kernel(const irb140_batch_data *work)
{
#if IRB140_HAVE_LANES
    if (work->path == IRB140_BATCH_GENERIC) return IRB140_BATCH_GENERIC;
    if (work->path != IRB140_BATCH_SINGLE && irb140_internal_cpu_has_avx2()) return IRB140_BATCH_AVX2;
#endif
    return IRB140_BATCH_SINGLE;
}

int irb140_batch_path_used(const irb140_batch_data *work)
{
    return work ? irb140_internal_batch_kernel(work) : IRB140_BATCH_SINGLE;
}
