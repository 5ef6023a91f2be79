/*
 * core layer, internal: lanes of 4 doubles for the batched forms (irb140_*_batch).
 *
 * A `lanes` holds one quantity of 4 states side by side (structure of arrays): every
 * operator works lane by lane, so an algorithm written on `lanes` is the single form run for
 * 4 states at once, with the same operations in the same order and therefore the same
 * rounding. GCC's and Clang's vector extensions compile it to one AVX register op inside a
 * function marked IRB140_TARGET_AVX2, to two SSE2 ops on any x86-64 and to NEON or scalar
 * code elsewhere; no intrinsics, no assembly. FMA is deliberately not enabled in the AVX2
 * target: contracting a·b + c would round differently from the single form (the library's
 * ISO C build does not contract anyway: GCC's -ffp-contract=off under -std=c99).
 *
 * Every batched file instantiates its block kernel twice (generic, AVX2) from one always-
 * inline body; irb140_internal_cpu_has_avx2() picks one at run time.
 */
#ifndef IRB140_LANES_INTERNAL_H
#define IRB140_LANES_INTERNAL_H

#include <string.h>
#include "core/core_internal.h"

#if defined(__GNUC__) || defined(__clang__)
#define IRB140_HAVE_LANES 1

#define IRB140_LANES 4
typedef double lanes __attribute__((vector_size(32)));
typedef long long lanes_i __attribute__((vector_size(32)));
#define IRB140_INLINE static inline __attribute__((always_inline))
#if defined(__x86_64__) || defined(__i386__)
#define IRB140_TARGET_AVX2 __attribute__((target("avx2")))
#define IRB140_HAVE_AVX2_PATH 1
#else
#define IRB140_TARGET_AVX2
#define IRB140_HAVE_AVX2_PATH 0
#endif

/* 1 when this CPU runs AVX2 code (core/cpu.c). */
int irb140_internal_cpu_has_avx2(void);

IRB140_INLINE lanes lanes_of(double x) { return (lanes){x, x, x, x}; }

/* mask ? a : b lane by lane; a mask lane is all ones or all zeros (a comparison's result). */
IRB140_INLINE lanes lanes_select(lanes_i mask, lanes a, lanes b)
{
    return (lanes)((mask & (lanes_i)a) | (~mask & (lanes_i)b));
}

/* c = a × b, the same expression order as v3_cross. */
IRB140_INLINE void lanes_cross(const lanes a[3], const lanes b[3], lanes c[3])
{
    const lanes x = a[1] * b[2] - a[2] * b[1];
    const lanes y = a[2] * b[0] - a[0] * b[2];
    const lanes z = a[0] * b[1] - a[1] * b[0];
    c[0] = x; c[1] = y; c[2] = z;
}

/* sym3_mul_v lane by lane: symmetric {xx,yy,zz,yz,xz,xy} times a vector. */
IRB140_INLINE void lanes_sym3_mul_v(const double I[6], const lanes x[3], lanes y[3])
{
    const lanes a = I[0] * x[0] + I[5] * x[1] + I[4] * x[2];
    const lanes b = I[5] * x[0] + I[1] * x[1] + I[3] * x[2];
    const lanes c = I[4] * x[0] + I[3] * x[1] + I[2] * x[2];
    y[0] = a; y[1] = b; y[2] = c;
}

/*
 * irb140_sincos lane by lane (core_internal.h: the same reduction, kernel expressions and
 * bit operations for the quadrant). For |x| < 1e5 only, where irb140_sincos does
 * not fall back to libm: the batched forms leave states with larger angles to the single form
 * (model/batch_internal.h).
 */
IRB140_INLINE void lanes_sincos(lanes x, lanes *s, lanes *c)
{
    const lanes t = x * IRB140_SINCOS_TWO_OVER_PI + IRB140_SINCOS_SHIFTER;
    const lanes k = t - IRB140_SINCOS_SHIFTER;
    const lanes_i quadrant = (lanes_i)t & 3;
    const lanes r = IRB140_SINCOS_REDUCE(x, k);
    const lanes z = r * r, hz = 0.5 * z, w = 1.0 - hz;
    const lanes sr = IRB140_SINCOS_SIN(r, z), cr = IRB140_SINCOS_COS(z, hz, w);
    const lanes_i sb = (lanes_i)sr, cb = (lanes_i)cr;
    const lanes_i swap = -(quadrant & 1);
    lanes_i so = (sb & ~swap) | (cb & swap), co = (cb & ~swap) | (sb & swap);
    so ^= (quadrant & 2) << 62;
    co ^= ((quadrant + 1) & 2) << 62;
    *s = (lanes)so;
    *c = (lanes)co;
}

/*
 * Store a block back: x[(first + l)·stride + j] = in[j][l] for j < count, for the lanes l
 * below n whose bit is set in `lanes_mask`.
 */
IRB140_INLINE void lanes_store(const lanes *in, size_t first, size_t n, int stride, int count,
                               int lanes_mask, double *x)
{
    if (lanes_mask == 0xF && first + IRB140_LANES <= n) {
        /* a full block: plain stores the compiler can schedule */
        double *o = x + first * (size_t)stride;
        for (int l = 0; l < IRB140_LANES; ++l)
            for (int j = 0; j < count; ++j) o[l * stride + j] = in[j][l];
        return;
    }
    for (int l = 0; l < IRB140_LANES && first + l < n; ++l) {
        if (!(lanes_mask >> l & 1)) continue;
        for (int j = 0; j < count; ++j) x[(first + l) * (size_t)stride + j] = in[j][l];
    }
}

#else
#define IRB140_HAVE_LANES 0
#endif

#endif
