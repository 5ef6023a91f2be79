/**
 * @file batch.h
 * @brief The caller-owned workspace of the batched forms irb140_fk_batch(),
 *        irb140_rnea_batch(), irb140_crba_batch() and irb140_aba_batch().
 *
 * A batched form computes N states in one call: the inputs are N states stored one after the
 * other (state k's q at q + k·dof, the layout of a C-ordered (N, dof) array), the outputs
 * likewise. Inside, the states go in blocks of IRB140_BATCH_LANES = 4, one quantity of the
 * 4 states side by side in this workspace (structure of arrays), so that each operation of
 * the algorithm is one AVX2 instruction for 4 states when the CPU has AVX2 (checked at run
 * time). Without AVX2 the call runs the single form state by state: the same lanes compiled
 * for SSE2 (two instructions per operation, IRB140_BATCH_GENERIC) measured 1.6-1.9x slower
 * than that on x86-64 (docs/performance.md); GENERIC stays selectable, the portable form of
 * the lane code for other CPUs and compilers with GCC's vector extensions.
 * Each state's result is the single form's, bit for bit: the same operations in the same
 * order, and no FMA contraction in the library's ISO C build (tests/test_batch.c).
 *
 * Status: `status` (N ints, may be NULL) receives each state's code, as the single form
 * would return it: 0, IRB140_E_NONFINITE (a NaN/Inf input of that state) or, for ABA,
 * IRB140_E_NOT_POSDEF. A failed state's outputs are untouched; the other states are
 * computed. The call returns 0 when every state succeeded, else the code of the first
 * failed state; IRB140_E_INVAL for a NULL pointer (with N > 0) or a model not finalized.
 *
 * One workspace per thread. It has a fixed size (about 12 KB), no algorithm allocates,
 * locks or prints.
 */
#ifndef IRB140_BATCH_H
#define IRB140_BATCH_H

#include <stddef.h>
#include "irb140/model/model.h"

#ifdef __cplusplus
extern "C" {
#endif

/** States per SIMD block. */
#define IRB140_BATCH_LANES 4
/** Doubles of block scratch in the workspace. */
#define IRB140_BATCH_SCRATCH 1536

/** Which kernel the batched forms run (irb140_batch_data.path). */
typedef enum irb140_batch_path {
    IRB140_BATCH_AUTO = 0,    /**< AVX2 when the CPU has it, else SINGLE (the default)     */
    IRB140_BATCH_GENERIC = 1, /**< the lane kernel without AVX (SSE2 on x86-64)            */
    IRB140_BATCH_AVX2 = 2,    /**< the lane kernel on AVX2; SINGLE on a CPU without it     */
    IRB140_BATCH_SINGLE = 3   /**< the single form, state by state                        */
} irb140_batch_path;

typedef struct irb140_batch_data {
    /** Requested kernel; irb140_batch_data_init() sets IRB140_BATCH_AUTO. */
    int path;
    /** Scratch of one block of states, structure of arrays (32-byte aligned). */
#if defined(__GNUC__) || defined(__clang__)
    double scratch[IRB140_BATCH_SCRATCH] __attribute__((aligned(32)));
#else
    double scratch[IRB140_BATCH_SCRATCH];
#endif
} irb140_batch_data;

/** Set path to IRB140_BATCH_AUTO and zero the scratch. */
void irb140_batch_data_init(irb140_batch_data *work);

/** The kernel the next batched call with `work` runs on this CPU: GENERIC, AVX2 or SINGLE. */
int irb140_batch_path_used(const irb140_batch_data *work);

#ifdef __cplusplus
}
#endif
#endif
