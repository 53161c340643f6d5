// `htetro-avr-sim --bench`: the paper's course through the real firmware,
// tracker in-process, then one JSON object of budget figures.
#pragma once

#include <ostream>

#include "avr_sim.hpp"

namespace htetro::avrsim {

/// transient_mode >= 0: set the firmware's transient_mode parameter (0 the
/// lambda rule, 1 the ICR path) over the link before the course.
int run_bench(const Options& opt, std::ostream& out, std::ostream& err, double transient_mode = -1.0);

}  // namespace htetro::avrsim
