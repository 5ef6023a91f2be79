/** @file irb140.h  @brief Everything of the core library. */
#ifndef IRB140_IRB140_H
#define IRB140_IRB140_H
#include "irb140/error.h"
#include "irb140/model.h"
#include "irb140/data.h"
#include "irb140/kinematics.h"
#include "irb140/ik.h"
#include "irb140/dynamics.h"
#include "irb140/trajectory.h"
#include "irb140/program.h"
#include "irb140/controller.h"
#include "irb140/simulation.h"
#endif
