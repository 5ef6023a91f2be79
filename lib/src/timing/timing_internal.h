/* Shared pieces of the timing layer (not part of the public API). */
#ifndef IRB140_TIMING_INTERNAL_H
#define IRB140_TIMING_INTERNAL_H

#include "core/core_internal.h"
#include "irb140/timing/timing.h"

/* The interval [lo, hi] of x for which some u meets every row (Fourier–Motzkin, topp_ra.c);
 * returns 0 when empty. */
int irb140_internal_topp_project(int rows, const irb140_topp_row *row, const irb140_topp_row *extra,
                                 int nextra, double *lo, double *hi);

#endif
