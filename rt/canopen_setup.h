/*
 * irb140-rt --bus-file: the network loaded (--bus and --mode applied), its bus load printed
 * and checked against the rate, the master opened and booted, the drive bus attached to it.
 */
#ifndef RT_CANOPEN_SETUP_H
#define RT_CANOPEN_SETUP_H

#include <stdio.h>
#include "canopen_master.h"
#include "drive_bus.h"
#include "rt_options.h"

/* Returns 0, or -1 after printing "irb140-rt: <why>". */
int rt_co_setup(const rt_options *o, int dof, rt_co_master *m, rt_drive_bus *db);
/* Per bus: the worst and mean cycle against the period (the network without lockstep's TIME);
   -1 (printed) when a worst cycle does not fit in real time; in lockstep only a warning. */
int rt_co_busload_report(const rt_co_master *m, FILE *out);

#endif
