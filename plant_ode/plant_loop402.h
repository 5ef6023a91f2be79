/*
 * irb140-plant's run on a CANopen network (--bus-file): the simulation and truth outputs of
 * plant_loop.h, the six CiA 402 drives of drive_node402.h on the buses of the bus file, and
 * the loop (lockstep: one period per cycle of SYNCs; real time: the SYNC-locked clock of
 * sync_clock.h). Also --export-eds: the drive's electronic data sheet.
 */
#ifndef IRB140_PLANT_LOOP402_H
#define IRB140_PLANT_LOOP402_H

#include <signal.h>
#include "drive_node402.h"
#include "plant_loop.h"

/* Load the bus file (--bus overrides its specs), run until *stop or --duration. Exit status. */
int plant_loop402_run(plant_loop *p, volatile sig_atomic_t *stop);
/* Write node 1's dictionary as an EDS to path (the six drives differ only by node id). */
int plant_loop402_export_eds(plant_loop *p, const char *path);

#endif
