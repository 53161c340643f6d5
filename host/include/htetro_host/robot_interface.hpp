// The tracker's only view of a robot: send a body twist, receive poses and
// module telemetry, let time pass. SimRobot implements it in-process; a
// serial link to the real firmware (`htetro track --port DEV`) implements
// the same interface, so the tracker and the runner do not change.
#pragma once

#include <array>
#include <cstdint>
#include <optional>

#include "htetro/htetro.hpp"
#include "htetro_host/pose.hpp"

namespace htetro::host {

enum class LinkStatus : uint8_t { Ok = 0, Closed = 1, Timeout = 2, Rejected = 3 };

/// What the module-controller side reports once per firmware tick.
struct ModuleTelemetry {
  double stamp = 0.0;                 ///< robot time of the tick [s]
  std::array<double, 4> beta{};       ///< measured steering angles [rad]
  std::array<double, 4> beta_d{};     ///< layer-2 targets [rad]
  std::array<double, 4> speed{};      ///< commanded module speeds [m/s]
  std::array<double, 4> wheel_left{};   ///< commanded wheel rates [rad/s]
  std::array<double, 4> wheel_right{};  ///< commanded wheel rates [rad/s]
  uint8_t mode = 0;                   ///< htetro::TransientMode
  double residual_m = 0.0;            ///< non-concurrency of the commanded headings [m]
  double residual_rad = 0.0;          ///< same, as a heading error [rad]
  double propulsion_scale = 1.0;      ///< common propulsion scale s (section III-C)
};

class RobotInterface {
 public:
  virtual ~RobotInterface() = default;
  /// Selects the shape the module controller uses (only while stopped).
  virtual LinkStatus set_shape(htetro::Shape shape) = 0;
  /// The desired body twist (v_x, v_y [m/s] in F_b, omega [rad/s]); held
  /// until the next call.
  virtual LinkStatus send_twist(const htetro::BodyTwist<double>& twist) = 0;
  /// Stops the robot and holds it stopped until the next send_twist (the
  /// stale-pose rule). Default: a held zero twist.
  virtual LinkStatus stop() { return send_twist({0.0, 0.0, 0.0}); }
  /// The newest pose that arrived since the last call, if any.
  virtual std::optional<PoseMeasurement> receive_pose() = 0;
  /// The newest telemetry frame that arrived since the last call, if any.
  virtual std::optional<ModuleTelemetry> receive_telemetry() = 0;
  /// Robot time [s].
  virtual double now() const = 0;
  /// Lets `seconds` of robot time pass (simulation: integrates; hardware:
  /// blocks while reading the link).
  virtual LinkStatus wait_for(double seconds) = 0;
};

}  // namespace htetro::host
