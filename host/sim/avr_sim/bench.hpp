// `htetro-avr-sim --bench`: the paper's course through the real firmware,
// tracker in-process, then one JSON object of budget figures.
#pragma once

#include <ostream>

#include "avr_sim.hpp"

namespace htetro::avrsim {

int run_bench(const Options& opt, std::ostream& out, std::ostream& err);

}  // namespace htetro::avrsim
