// `htetro experiment --localisation`: odometry only vs the localiser alone
// vs the two fused, all seven shapes on the paper's course, the estimator in
// the loop of the in-process simulator (localised_sim_robot.hpp), with the
// localiser of issue 11 item 15: 5 Hz, 150 ms latency, 3 cm noise and
// occasional jumps (host/tracking/src/localisation_study.cpp).
#pragma once

#include <ostream>
#include <string>

#include "htetro_sim/sim_config.hpp"

namespace htetro::host {

struct RunConfig;

/// The study's localiser: 5 Hz, 150 ms latency, 3 cm per axis and 1.15 deg
/// of noise, a jump of 0.25 m / 3 deg (per axis, one sigma) every 20 s on
/// average, decaying over 0.5 s.
PoseSensorConfig localisation_study_localiser();

/// Runs every shape with each pose source on `runs` seeds (cfg.sim.seed,
/// +1, ...; the same seeds for every source) in cfg's simulation with the
/// study's localiser and cfg.fusion's standard deviations (jobs threads);
/// writes dir/localisation.md and dir/localisation.csv. Returns kExitOk,
/// kExitTimeout (a run not completed) or kExitBadInput.
int run_localisation_study(const std::string& dir, const RunConfig& cfg, int runs, unsigned jobs,
                           std::ostream& out, std::ostream& err);

}  // namespace htetro::host
