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

#if IRB140_HAVE_LANES
/*
 * Load the block of states first..first+3 (lanes past n repeat state n − 1, computed again,
 * never stored): dst[v][j][l] = x[v][(first + l)·dof + j] for the nx inputs (x[0] is q).
 * Returns the mask of the regular lanes (bit l): every input finite and every joint angle
 * |q_j + theta_offset_j| < 1e5. The others are set to the zero state; the caller leaves
 * them to the single form, which returns their error code (or falls back to libm's sin/cos
 * beyond 1e5 rad), so that every state's result and code are the single form's.
 */
IRB140_INLINE int irb140_internal_batch_load(const irb140_model *m, const double *const *x, int nx,
                                             size_t first, size_t n, lanes *const *dst)
{
    const int dof = m->dof;
    const double *row[IRB140_LANES];
    lanes_i good = {-1, -1, -1, -1};
    for (int v = 0; v < nx; ++v) {
        for (int l = 0; l < IRB140_LANES; ++l)
            row[l] = x[v] + (first + l < n ? first + l : n - 1) * (size_t)dof;
        for (int j = 0; j < dof; ++j) {
            const lanes val = {row[0][j], row[1][j], row[2][j], row[3][j]};
            good &= (val - val) == lanes_of(0.0); /* NaN for NaN and ±Inf */
            if (v == 0) {
                const lanes th = val + m->link[j].theta_offset;
                good &= (th < lanes_of(1e5)) & (th > lanes_of(-1e5));
            }
            dst[v][j] = val;
        }
    }
    int mask = 0;
    for (int l = 0; l < IRB140_LANES; ++l) mask |= (good[l] != 0) << l;
    if (mask != 0xF)
        for (int l = 0; l < IRB140_LANES; ++l)
            if (!(mask >> l & 1))
                for (int v = 0; v < nx; ++v)
                    for (int j = 0; j < dof; ++j) dst[v][j][l] = 0.0;
    return mask;
}

#endif

/* Record state k's code: status[k] (if non-NULL) and the first failure in *rc. */
static inline void irb140_internal_batch_status(int *status, size_t k, int code, int *rc)
{
    if (status) status[k] = code;
    if (code && !*rc) *rc = code;
}

#endif
