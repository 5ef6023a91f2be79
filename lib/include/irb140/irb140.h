/** @file irb140.h  @brief Everything of the core library. */
#ifndef IRB140_IRB140_H
#define IRB140_IRB140_H
#include "irb140/core/error.h"
#include "irb140/model/model.h"
#include "irb140/model/data.h"
#include "irb140/model/batch.h"
#include "irb140/kinematics/kinematics.h"
#include "irb140/kinematics/ik.h"
#include "irb140/dynamics/dynamics.h"
#include "irb140/trajectory/trajectory.h"
#include "irb140/trajectory/program.h"
#include "irb140/trajectory/online_move.h"
#include "irb140/timing/timing.h"
#include "irb140/control/controller.h"
#include "irb140/control/feedforward.h"
#include "irb140/sim/simulation.h"
#endif
