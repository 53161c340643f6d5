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
#include "htetro/link/telemetry.hpp"
#include "htetro_host/link_status.hpp"
#include "htetro_host/pose.hpp"

namespace htetro::host {

/// What the module-controller side reports once per firmware tick: the
/// firmware's telemetry frame itself (link::Telemetry, the one definition,
/// in its wire units and names) with a thin SI view of it, and the few
/// facts a robot adds on the host.
struct ModuleTelemetry {
  double stamp = 0.0;               ///< robot time of the frame [s]
  htetro::link::Telemetry frame{};  ///< the frame as the firmware filled it
  std::array<double, 4> speed{};  ///< module speeds of the commanded wheel rates [m/s] (r_w (w_L + w_R) / 2)
  double residual_m = 0.0;        ///< non-concurrency of the commanded headings [m] (0: not measured)
  double residual_rad = 0.0;      ///< same, as a heading error [rad]: the frame's, or the robot's own measure

  // --- the frame in SI units ---
  double beta(size_t i) const { return frame.beta(static_cast<uint8_t>(i)); }      ///< measured [rad]
  double beta_d(size_t i) const { return frame.beta_d(static_cast<uint8_t>(i)); }  ///< layer-2 target [rad]
  double wheel_left(size_t i) const { return frame.wheel_rate(static_cast<uint8_t>(2 * i)); }  ///< [rad/s]
  double wheel_right(size_t i) const {
    return frame.wheel_rate(static_cast<uint8_t>(2 * i + 1));
  }                                                                     ///< [rad/s]
  double propulsion_scale() const { return frame.propulsion_scale(); }  ///< s (section III-C)
  double hinge_estimate() const { return frame.hinge_estimate(); }      ///< the moving hinge [rad]
  /// A hinge move runs (run mode Transform).
  bool transforming() const { return frame.mode == htetro::link::RunMode::Transform; }
};

/// The host's view of one telemetry frame received at `stamp` [s]; the
/// module speeds from the commanded wheel rates and r_w [m]. The one
/// mapping of every robot (serial link and simulator).
inline ModuleTelemetry module_telemetry_from(const htetro::link::Telemetry& frame, double stamp,
                                             double wheel_radius) {
  ModuleTelemetry m;
  m.stamp = stamp;
  m.frame = frame;
  for (size_t i = 0; i < 4; ++i) {
    m.speed[i] = htetro::module_speed_from_wheels(m.wheel_left(i), m.wheel_right(i), wheel_radius);
  }
  m.residual_rad = frame.residual_rad();
  return m;
}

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
