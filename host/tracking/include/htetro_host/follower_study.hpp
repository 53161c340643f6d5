// `htetro experiment --follower`: the paper's segment tracker vs the
// continuous follower, all seven shapes, the paper's course and the example
// courses in courses/ (host/src/follower_study.cpp).
#pragma once

#include <ostream>
#include <string>

namespace htetro::host {

struct RunConfig;

/// Runs every shape on every course with each follower variant (segments at
/// the configured cruise speed, continuous at it, and both at 1.25 times it)
/// in the simulation of cfg (jobs threads); writes dir/follower.md and
/// dir/follower.csv. Courses are read from HTETRO_COURSES_DIR (environment)
/// or the repository's courses/. Returns kExitOk, kExitTimeout (a run not
/// completed) or kExitBadInput.
int run_follower_study(const std::string& dir, const RunConfig& cfg, unsigned jobs, std::ostream& out,
                       std::ostream& err);

}  // namespace htetro::host
