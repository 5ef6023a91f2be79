/*
 * core layer, internal: fixed-size vector helpers, sin/cos of a joint angle and the error
 * record setter shared by every layer above (not part of the public API).
 */
#ifndef IRB140_CORE_INTERNAL_H
#define IRB140_CORE_INTERNAL_H

#include <math.h>
#include <stdint.h>
#include <string.h>
#include "irb140/core/error.h"

#define IRB140_PI 3.14159265358979323846

static inline void v3_cross(const double a[3], const double b[3], double c[3])
{
    double x = a[1] * b[2] - a[2] * b[1];
    double y = a[2] * b[0] - a[0] * b[2];
    double z = a[0] * b[1] - a[1] * b[0];
    c[0] = x; c[1] = y; c[2] = z;
}
static inline double v3_dot(const double a[3], const double b[3])
{
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}
static inline void v3_copy(const double a[3], double b[3]) { b[0] = a[0]; b[1] = a[1]; b[2] = a[2]; }
static inline void v3_zero(double a[3]) { a[0] = a[1] = a[2] = 0.0; }
/* y = R x, y = Rᵀ x (R row-major) */
static inline void m3_mul_v(const double R[9], const double x[3], double y[3])
{
    double a = R[0] * x[0] + R[1] * x[1] + R[2] * x[2];
    double b = R[3] * x[0] + R[4] * x[1] + R[5] * x[2];
    double c = R[6] * x[0] + R[7] * x[1] + R[8] * x[2];
    y[0] = a; y[1] = b; y[2] = c;
}
static inline void m3t_mul_v(const double R[9], const double x[3], double y[3])
{
    double a = R[0] * x[0] + R[3] * x[1] + R[6] * x[2];
    double b = R[1] * x[0] + R[4] * x[1] + R[7] * x[2];
    double c = R[2] * x[0] + R[5] * x[1] + R[8] * x[2];
    y[0] = a; y[1] = b; y[2] = c;
}
static inline void m3_mul(const double A[9], const double B[9], double C[9])
{
    double T[9];
    for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 3; ++c)
            T[3 * r + c] = A[3 * r] * B[c] + A[3 * r + 1] * B[3 + c] + A[3 * r + 2] * B[6 + c];
    for (int k = 0; k < 9; ++k) C[k] = T[k];
}
/* Symmetric 3x3 stored {xx,yy,zz,yz,xz,xy} times a vector. */
static inline void sym3_mul_v(const double I[6], const double x[3], double y[3])
{
    double a = I[0] * x[0] + I[5] * x[1] + I[4] * x[2];
    double b = I[5] * x[0] + I[1] * x[1] + I[3] * x[2];
    double c = I[4] * x[0] + I[3] * x[1] + I[2] * x[2];
    y[0] = a; y[1] = b; y[2] = c;
}

/*
 * sin and cos of a joint angle together, without libm's general machinery: Cody–Waite
 * reduction by π/2 (two-part constant: exact for |x| < 2^20·π/2) and fdlibm's minimax
 * kernels on [−π/4, π/4]; within 1 ulp of libm (tests/test_internal_sincos.c). Outside
 * |x| < 1e5 (never a joint angle) it falls back to libm.
 * Branch-free: k = nearbyint(x·2/π) is (v + 1.5·2^52) − 1.5·2^52, the same integer in
 * round-to-nearest for |v| < 2^51 without a call to libm (x86-64 without SSE4.1 has no
 * rounding instruction), and the quadrant k mod 4 is the low bits of v + 1.5·2^52 (1.5·2^52
 * ≡ 0 mod 4, two's complement for k < 0). Quadrant q gives (sin, cos) = (s, c), (c, −s),
 * (−s, −c), (−c, s): swap for odd q, negate sin for q & 2, cos for (q + 1) & 2, done on the
 * bits, since with random angles a branch on q mispredicts about every other call.
 * The reduction and the kernels are written once, as expressions (IRB140_SINCOS_*), which
 * GCC's vector operators evaluate alike on one angle (irb140_sincos), two
 * (irb140_sincos2) or four (lanes_sincos in core/lanes_internal.h): the same operations,
 * the same results bit for bit.
 */
#define IRB140_SINCOS_TWO_OVER_PI 6.36619772367581382433e-01
#define IRB140_SINCOS_SHIFTER 6755399441055744.0 /* 1.5·2^52 */
/* r = x − k·π/2 with π/2 in two parts: its first 33 bits, then the rest */
#define IRB140_SINCOS_REDUCE(x, k) \
    (((x) - (k) * 1.57079632673412561417e+00) - (k) * 6.07710050650619224932e-11)
/* fdlibm __kernel_sin on r, z = r² */
#define IRB140_SINCOS_SIN(r, z)                                                             \
    ((r) + (r) * (z) * (-1.66666666666666324348e-01 +                                         \
     (z) * (8.33333333332248946124e-03 + (z) * (-1.98412698298579493134e-04 +                 \
     (z) * (2.75573137070700676789e-06 + (z) * (-2.50507602534068634195e-08 +                 \
     (z) * 1.58969099521155010221e-10))))))
/* fdlibm __kernel_cos's polynomial on z = r² ... */
#define IRB140_SINCOS_COS_POLY(z)                                                           \
    ((z) * (4.16666666666666019037e-02 + (z) * (-1.38888888888741095749e-03 +                 \
     (z) * (2.48015872894767294178e-05 + (z) * (-2.75573143513906633035e-07 +                 \
     (z) * (2.08757232129817482790e-09 + (z) * -1.13596475577881948265e-11))))))
/* ... and its compensated finish, hz = z/2, w = 1 − hz */
#define IRB140_SINCOS_COS(z, hz, w) ((w) + (((1.0 - (w)) - (hz)) + (z) * IRB140_SINCOS_COS_POLY(z)))

static inline void irb140_sincos(double x, double *s, double *c)
{
    if (!(fabs(x) < 1e5)) {
        *s = sin(x);
        *c = cos(x);
        return;
    }
    const double t = x * IRB140_SINCOS_TWO_OVER_PI + IRB140_SINCOS_SHIFTER;
    const double k = t - IRB140_SINCOS_SHIFTER;
    uint64_t quadrant;
    memcpy(&quadrant, &t, sizeof t);
    quadrant &= 3;
    const double r = IRB140_SINCOS_REDUCE(x, k);
    const double z = r * r, hz = 0.5 * z, w = 1.0 - hz;
    const double sr = IRB140_SINCOS_SIN(r, z), cr = IRB140_SINCOS_COS(z, hz, w);
    uint64_t sb, cb;
    memcpy(&sb, &sr, sizeof sb);
    memcpy(&cb, &cr, sizeof cb);
    const uint64_t swap = (uint64_t)0 - (quadrant & 1);
    uint64_t so = (sb & ~swap) | (cb & swap), co = (cb & ~swap) | (sb & swap);
    so ^= (quadrant & 2) << 62;
    co ^= ((quadrant + 1) & 2) << 62;
    memcpy(s, &so, sizeof so);
    memcpy(c, &co, sizeof co);
}

#if defined(__GNUC__) || defined(__clang__)
/* Two doubles side by side: one SSE2 register on any x86-64. */
typedef double irb140_pair __attribute__((vector_size(16)));
typedef long long irb140_pair_i __attribute__((vector_size(16)));

/* irb140_sincos of two angles at once (the same bit operations on each half). */
static inline void irb140_sincos2(irb140_pair x, irb140_pair *s, irb140_pair *c)
{
    const irb140_pair t = x * IRB140_SINCOS_TWO_OVER_PI + IRB140_SINCOS_SHIFTER;
    const irb140_pair k = t - IRB140_SINCOS_SHIFTER;
    const irb140_pair_i quadrant = (irb140_pair_i)t & 3;
    const irb140_pair r = IRB140_SINCOS_REDUCE(x, k);
    const irb140_pair z = r * r, hz = 0.5 * z, w = 1.0 - hz;
    const irb140_pair sr = IRB140_SINCOS_SIN(r, z), cr = IRB140_SINCOS_COS(z, hz, w);
    const irb140_pair_i sb = (irb140_pair_i)sr, cb = (irb140_pair_i)cr;
    const irb140_pair_i swap = -(quadrant & 1);
    irb140_pair_i so = (sb & ~swap) | (cb & swap), co = (cb & ~swap) | (sb & swap);
    so ^= (quadrant & 2) << 62;
    co ^= ((quadrant + 1) & 2) << 62;
    *s = (irb140_pair)so;
    *c = (irb140_pair)co;
    for (int l = 0; l < 2; ++l)
        if (!(fabs(x[l]) < 1e5)) {
            (*s)[l] = sin(x[l]);
            (*c)[l] = cos(x[l]);
        }
}
#endif

static inline int all_finite(const double *x, int n)
{
    for (int i = 0; i < n; ++i)
        if (!isfinite(x[i])) return 0;
    return 1;
}

/* Set the error record. */
void irb140_internal_set_error(irb140_error *err, int code, const char *key, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 4, 5)))
#endif
    ;

#endif
