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
 * irb140_sincos lane by lane, branch-free: the same reduction and kernels, with
 * nearbyint(v) as (v + 1.5·2^52) − 1.5·2^52 (the same integer in round-to-nearest for
 * |v| < 2^51) whose low mantissa bits are k mod 4 (1.5·2^52 ≡ 0 mod 4, two's complement for
 * negative k); the quadrant's swap and signs are selects. Lanes with |x| >= 1e5 (never a
 * joint angle) take the scalar function, which falls back to libm.
 */
IRB140_INLINE void lanes_sincos(lanes x, lanes *s, lanes *c)
{
    const lanes two_over_pi = lanes_of(6.36619772367581382433e-01);
    const lanes pio2_1 = lanes_of(1.57079632673412561417e+00);
    const lanes pio2_1t = lanes_of(6.07710050650619224932e-11);
    const lanes shifter = lanes_of(6755399441055744.0); /* 1.5·2^52 */
    const lanes t = x * two_over_pi + shifter;
    const lanes k = t - shifter;
    const lanes_i quadrant = (lanes_i)t & 3;
    const lanes r = (x - k * pio2_1) - k * pio2_1t;
    const lanes z = r * r;
    const lanes sr = r + r * z * (-1.66666666666666324348e-01 +
                     z * (8.33333333332248946124e-03 + z * (-1.98412698298579493134e-04 +
                     z * (2.75573137070700676789e-06 + z * (-2.50507602534068634195e-08 +
                     z * 1.58969099521155010221e-10)))));
    const lanes cp = z * (4.16666666666666019037e-02 + z * (-1.38888888888741095749e-03 +
                     z * (2.48015872894767294178e-05 + z * (-2.75573143513906633035e-07 +
                     z * (2.08757232129817482790e-09 + z * -1.13596475577881948265e-11)))));
    const lanes hz = 0.5 * z, w = 1.0 - hz;
    const lanes cr = w + (((1.0 - w) - hz) + z * cp);
    const lanes_i zero = {0, 0, 0, 0};
    const lanes_i swap = (quadrant & 1) != zero;
    const lanes_i neg_s = (quadrant & 2) != zero, neg_c = ((quadrant + 1) & 2) != zero;
    const lanes s0 = lanes_select(swap, cr, sr), c0 = lanes_select(swap, sr, cr);
    *s = lanes_select(neg_s, -s0, s0);
    *c = lanes_select(neg_c, -c0, c0);
    const lanes_i big = ~((x < lanes_of(1e5)) & (x > lanes_of(-1e5)));
    if (big[0] | big[1] | big[2] | big[3]) {
        for (int l = 0; l < IRB140_LANES; ++l)
            if (big[l]) irb140_sincos(x[l], &(*s)[l], &(*c)[l]);
    }
}

/*
 * Load lane l..l+3 of a block from n states stored one after the other (stride doubles
 * apart): out[j][l] = x[(first + l)·stride + j] for j < count. Lanes past n repeat the last
 * state, so that they compute something finite; `ok` (may be NULL) clears lanes to the
 * zero state where the state is not finite.
 */
IRB140_INLINE void lanes_load(const double *x, size_t first, size_t n, int stride, int count,
                              const int ok[IRB140_LANES], lanes *out)
{
    for (int l = 0; l < IRB140_LANES; ++l) {
        const size_t k = first + l < n ? first + l : n - 1;
        const int use = !ok || ok[l];
        for (int j = 0; j < count; ++j) out[j][l] = use ? x[k * (size_t)stride + j] : 0.0;
    }
}

/* The inverse: x[(first + l)·stride + j] = in[j][l] for the lanes below n with ok[l]. */
IRB140_INLINE void lanes_store(const lanes *in, size_t first, size_t n, int stride, int count,
                               const int ok[IRB140_LANES], double *x)
{
    for (int l = 0; l < IRB140_LANES && first + l < n; ++l) {
        if (!ok[l]) continue;
        for (int j = 0; j < count; ++j) x[(first + l) * (size_t)stride + j] = in[j][l];
    }
}

#else
#define IRB140_HAVE_LANES 0
#endif

#endif
