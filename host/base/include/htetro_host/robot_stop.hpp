// Stopping a robot and waiting, bounded, until its telemetry shows the wheels
// at rest: shared by the runner (before a transformation) and `htetro track`
// (after a signal or lost poses).
#pragma once

#include "htetro_host/robot_interface.hpp"

namespace htetro::host {

/// Commands Stop, then lets robot time pass in 10 ms steps (at most
/// `max_seconds` of them) until a telemetry frame shows every commanded wheel
/// rate at zero. Returns the robot time from Stop to that frame [s], or a
/// negative value when the wheels were not seen at zero in time or the robot
/// reported a link failure while waiting.
double stop_and_wait_for_zero_wheels(RobotInterface& robot, double max_seconds);

}  // namespace htetro::host
