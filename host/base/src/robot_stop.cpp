#include "htetro_host/robot_stop.hpp"

#include <cmath>

namespace htetro::host {

namespace {

constexpr double kStep = 0.01;  // [s] between telemetry checks

bool wheels_at_zero(const ModuleTelemetry& t) {
  for (size_t i = 0; i < 4; ++i) {
    if (t.wheel_left(i) != 0.0 || t.wheel_right(i) != 0.0) return false;
  }
  return true;
}

}  // namespace

double stop_and_wait_for_zero_wheels(RobotInterface& robot, double max_seconds) {
  robot.stop();
  const double t0 = robot.now();
  // A whole number of steps (not a sum of robot times), so that a simulated
  // robot waits the same steps on every run.
  const long steps = std::lround(max_seconds / kStep);
  for (long k = 0; k < steps; ++k) {
    if (robot.wait_for(kStep) != LinkStatus::Ok) return -1.0;
    const std::optional<ModuleTelemetry> t = robot.receive_telemetry();
    if (t && wheels_at_zero(*t)) return robot.now() - t0;
  }
  return -1.0;
}

}  // namespace htetro::host
