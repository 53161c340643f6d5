// Budget figures from an AvrSim run, as one JSON object (docs/avr_sim.md).
#pragma once

#include <string>

#include "avr_sim.hpp"
#include "pacing.hpp"

namespace htetro::avrsim {

struct BenchExtra {
  bool course_completed = false;
  double course_time_s = 0.0;
  std::string shape;
  double final_position_error_m = -1.0;  ///< true pose to the last waypoint [m] (-1: unknown)
  PacingReport pacing;
  long firmware_overruns = -1;  ///< Telemetry::overruns of the last frame the host saw (-1: none)
};

/// The JSON object of `htetro-avr-sim --bench` (keys documented in docs/avr_sim.md).
std::string budget_json(const AvrSim& sim, const BenchExtra& extra);

}  // namespace htetro::avrsim
