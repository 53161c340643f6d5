// `htetro experiment --follower`: the paper's segment tracker vs the
// continuous follower, all seven shapes, the paper's course and the example
// courses in courses/ (host/tracking/src/follower_study.cpp).
#pragma once

#include <ostream>
#include <string>

namespace htetro::host {

struct RunConfig;

/// Runs every shape on every course with each follower variant (each at its
/// default cruise speed, then segments at 1.25 speed_max and continuous at
/// speed_max) in the simulation of cfg (jobs threads); writes
/// dir/follower.md, dir/follower.csv, the traced runs' data
/// (follower_traces.csv, follower_plan.csv) and, with plots,
/// dir/follower.png (tools/plot_follower.py). Courses are read from HTETRO_COURSES_DIR (environment)
/// or the repository's courses/. Returns kExitOk, kExitTimeout (a run not
/// completed) or kExitBadInput.
int run_follower_study(const std::string& dir, const RunConfig& cfg, unsigned jobs, bool plots,
                       std::ostream& out, std::ostream& err);

}  // namespace htetro::host
