/*
 * model layer, internal: the block loop every batched form shares (irb140/model/batch.h):
 * which kernel runs, and which states of a block are finite.
 */
#ifndef IRB140_BATCH_INTERNAL_H
#define IRB140_BATCH_INTERNAL_H

#include "core/lanes_internal.h"
#include "model/model_internal.h"
#include "irb140/model/batch.h"

/* The kernel `work` selects on this CPU: IRB140_BATCH_GENERIC, _AVX2 or _SINGLE. */
int irb140_internal_batch_kernel(const irb140_batch_data *work);

/*
 * The lanes of the block starting at state `first` whose inputs are all finite:
 * ok[l] = 1 or 0 for each of the 4 lanes (lanes past n mirror state n − 1, which the block
 * computes again and does not store). For the states < n, status[k] (if non-NULL) is set to
 * 0 or IRB140_E_NONFINITE and the first failure goes to *rc when *rc is still 0.
 * x[0..nx) are the inputs, each `dof` doubles per state.
 */
static inline void irb140_internal_batch_finite(const double *const *x, int nx, int dof, size_t first,
                                                size_t n, int ok[IRB140_BATCH_LANES], int *status,
                                                int *rc)
{
    for (int l = 0; l < IRB140_BATCH_LANES; ++l) {
        const size_t k = first + l < n ? first + l : n - 1;
        int good = 1;
        for (int j = 0; j < nx; ++j) good = good && all_finite(x[j] + k * (size_t)dof, dof);
        ok[l] = good;
        if (first + l >= n) continue;
        if (status) status[k] = good ? IRB140_OK : IRB140_E_NONFINITE;
        if (!good && !*rc) *rc = IRB140_E_NONFINITE;
    }
}

#endif
