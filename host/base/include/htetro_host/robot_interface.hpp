// The tracker's only view of a robot: send a body twist, receive poses and
// module telemetry, let time pass. SimRobot implements it in-process; a
// serial link to the real firmware (`htetro track --port DEV`) implements
// the same interface, so the tracker and the runner do not change.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>

#include "htetro/htetro.hpp"
#include "htetro_host/link_status.hpp"
#include "htetro_host/pose.hpp"

namespace htetro::host {

/// What the module-controller side reports once per firmware tick.
struct ModuleTelemetry {
  double stamp = 0.0;                   ///< robot time of the tick [s]
  std::array<double, 4> beta{};         ///< measured steering angles [rad]
  std::array<double, 4> beta_d{};       ///< layer-2 targets [rad]
  std::array<double, 4> speed{};        ///< commanded module speeds [m/s]
  std::array<double, 4> wheel_left{};   ///< commanded wheel rates [rad/s]
  std::array<double, 4> wheel_right{};  ///< commanded wheel rates [rad/s]
  uint8_t mode = 0;                     ///< htetro::TransientMode
  double residual_m = 0.0;              ///< non-concurrency of the commanded headings [m]
  double residual_rad = 0.0;            ///< same, as a heading error [rad]
  double propulsion_scale = 1.0;        ///< common propulsion scale s (section III-C)
  // --- shape and transformation state ---
  htetro::Shape shape = htetro::Shape::O;  ///< the controller's active shape
  uint16_t faults = 0;                     ///< latched faults (link::fault bits)
  uint8_t switches = 0;                    ///< limit switches closed, bit k = set k
  uint8_t magnets = 0;                     ///< magnets energised, bit k = set k
  uint8_t move_phase = 0;       ///< fw::MovePhase of the last hinge move (0 none, 4 done, 5 failed)
  uint8_t move_hinge = 0;       ///< its hinge, 0..2
  double hinge_estimate = 0.0;  ///< its estimated angle [rad]
  uint8_t lattice = 0xFF;       ///< lattice state index of the lock, 0xFF when not latched
  bool transforming = false;    ///< a hinge move runs (firmware mode Transform)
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
  /// Asks the firmware for one hinge move (hinge 0..2 to to_deg); the same
  /// call while it runs is its keep-alive. Rejected with error text when
  /// refused; robots that cannot transform refuse every move.
  virtual LinkStatus move_hinge(uint8_t /*hinge*/, int16_t /*to_deg*/) { return LinkStatus::Rejected; }
  /// One line on the last refusal or failure ("" when none).
  virtual std::string last_error() const { return ""; }
};

}  // namespace htetro::host
