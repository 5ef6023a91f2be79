// Ceres without its own warnings: its headers shadow and leave parameters unused, and this
// tool builds with -Wshadow -Wextra -Werror. Include this instead of <ceres/ceres.h>.
#ifndef IRB140_IDENT_CERES_HPP
#define IRB140_IDENT_CERES_HPP
#if defined(__GNUC__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wshadow"
#pragma GCC diagnostic ignored "-Wunused-parameter"
#endif
#include <ceres/ceres.h>
#if defined(__GNUC__)
#pragma GCC diagnostic pop
#endif
#endif
