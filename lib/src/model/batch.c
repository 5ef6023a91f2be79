/* The batched forms' workspace and their choice of kernel (irb140/model/batch.h). */
#include <string.h>
#include "model/batch_internal.h"

void irb140_batch_data_init(irb140_batch_data *work)
{
    if (!work) return;
    memset(work, 0, sizeof *work);
    work->path = IRB140_BATCH_AUTO;
}

int irb140_internal_batch_avx2(const irb140_batch_data *work)
{
#if IRB140_HAVE_LANES
    return work->path != IRB140_BATCH_GENERIC && irb140_internal_cpu_has_avx2();
#else
    (void)work;
    return 0;
#endif
}

int irb140_batch_path_used(const irb140_batch_data *work)
{
    return work && irb140_internal_batch_avx2(work) ? IRB140_BATCH_AVX2 : IRB140_BATCH_GENERIC;
}
