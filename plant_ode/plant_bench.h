/*
 * irb140-plant --bench S: no bus; the drives enabled, S s simulated in lockstep with a
 * gravity-compensating current each period (a controller's work), and the real-time factor
 * (simulated s per wall s) printed on stdout. With --bus-file: the CiA 402 drives (plant_axis.h,
 * no bus) in CSP on a sine per joint (0.1 rad, 0.5 Hz: 1 kHz targets, the drives' own loops at
 * their loop_rate), and also the largest tracking error |q − q_target|.
 */
#ifndef IRB140_PLANT_BENCH_H
#define IRB140_PLANT_BENCH_H

#include "plant_loop.h"

/* Run the bench on a set-up plant (plant_loop_setup). Returns 0. */
int plant_bench_run(plant_loop *p);
int plant_bench402_run(plant_loop *p);

#endif
