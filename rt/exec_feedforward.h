/*
 * The executive's torque for drives that close their own loops (CSP, CSV): the model's
 * feed-forward at the middle of the period the drives apply it over (exec_feedforward.c).
 */
#ifndef RT_EXEC_FEEDFORWARD_H
#define RT_EXEC_FEEDFORWARD_H

#include "executive.h"

/* ex->tau = τ_ff for this cycle's reference ex->ref. Returns 0 or an IRB140_E_* code. */
int rt_exec_feedforward(rt_executive *ex);

#endif
