// The wrapped program and trajectory (shared by the simulation's bindings).
#pragma once
#include <memory>
#include <vector>
#include "common.hpp"

namespace irb140py {

struct Program {
    irb140_program p;
};

struct Trajectory {
    irb140_trajectory t;
    Model model;  // the model it was built with (the reference's)
    Data data;    // sampling workspace
    // the time-optimal profiles of `speed: max` moves (timing.h): t's segments point into it,
    // shared by every copy of this trajectory
    std::shared_ptr<std::vector<double>> timing;
};

struct Controller {
    irb140_controller_config c;
};

}  // namespace irb140py
