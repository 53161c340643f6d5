// `htetro experiment --transients`: the lambda rule vs the ICR-path
// transients for all seven shapes (host/tracking/src/transients_study.cpp).
#pragma once

#include <ostream>
#include <string>

namespace htetro::host {

struct RunConfig;

/// Runs per_shape random core transients per shape and rule and the paper's
/// course in the simulation of cfg for both rules (jobs threads); writes
/// dir/transients.md, transients.csv and, with plots, transients.png.
/// Returns kExitOk, kExitTimeout (a course run not completed) or kExitBadInput.
int run_transients_study(const std::string& dir, const RunConfig& cfg, int per_shape, unsigned jobs,
                         bool plots, std::ostream& out, std::ostream& err);

}  // namespace htetro::host
