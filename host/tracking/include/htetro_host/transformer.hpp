// The host side of a shape transformation: plan it with the core's planner
// (transform_plan.hpp), then ask the robot for one hinge move at a time and
// follow each through telemetry until the firmware reports it latched
// (docs/transformation.md). The firmware executes every move itself (steer,
// release, turn, confirm by the limit switch, re-latch); the host only keeps
// the move's command watchdog fed and reports progress. Works on any
// RobotInterface: the in-process simulator, htetro-fw-sim, htetro-avr-sim
// or a robot on a serial port.
#pragma once

#include <functional>
#include <ostream>
#include <string>
#include <vector>

#include "htetro/htetro.hpp"
#include "htetro_host/robot_interface.hpp"

namespace htetro::host {

struct TransformOptions {
  double keep_alive = 0.05;    ///< the running move is resent this often [s] (firmware watchdog 0.25 s)
  double poll = 0.01;          ///< robot time between telemetry checks [s]
  double step_timeout = 40.0;  ///< robot time limit of one step, beyond the firmware's own [s]
};

struct TransformResult {
  bool ok = false;
  std::string error;  ///< one line naming the step, hinge or switch, when !ok
  htetro::TransformPlan plan{};
  int steps_done = 0;
  std::vector<double> step_seconds;  ///< robot time each completed step took [s]
  double seconds = 0.0;              ///< the whole transformation [s]
};

/// Called with every telemetry frame that arrives during the transformation.
using TelemetryObserver = std::function<void(const ModuleTelemetry&)>;

/// Transforms the robot, at rest and latched in `from`, into `to`. Prints a
/// line per step to *progress (may be nullptr).
TransformResult transform_robot(RobotInterface& robot, htetro::Shape from, htetro::Shape to,
                                std::ostream* progress, const TelemetryObserver& on_telemetry = {},
                                const TransformOptions& opt = {});

/// One line describing why a move failed, from the telemetry at the failure.
std::string describe_move_failure(const htetro::PlanStep& step, const ModuleTelemetry& t);

}  // namespace htetro::host
