/* The executive's printed reports: a line per second, the per-move table, the loop statistics. */
#ifndef IRB140_RT_SUMMARY_H
#define IRB140_RT_SUMMARY_H

#include <stdio.h>
#include "executive.h"
#include "rt_loop.h"

void summary_print_second(FILE *out, const executive *ex, const loop_window *w);
void summary_print_moves(FILE *out, const executive *ex);
void summary_print_loop(FILE *out, const executive *ex, const loop_window *total);

#endif
