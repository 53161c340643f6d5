// The tracker's settings, shared by the segment tracker (WaypointTracker)
// and the continuous follower (ContinuousFollower); `[tracker]` in a config file.
#pragma once

#include <cstdint>

namespace htetro::host {

struct TrackerConfig {
  double speed_max = 0.2;             ///< cruise speed along a segment [m/s]
  double accel_max = 0.25;            ///< along-segment acceleration [m/s^2]
  double yaw_rate_max = 0.4;          ///< orientation profile rate [rad/s]
  double yaw_accel_max = 0.5;         ///< orientation profile acceleration [rad/s^2]
  double k_pos = 1.5;                 ///< position feedback gain [1/s]
  double feedback_speed_max = 0.1;    ///< cap on the fed-back velocity [m/s]
  double position_tolerance = 0.015;  ///< waypoint reached: |p - p_wp| below [m]
  double heading_tolerance = 0.035;   ///< and |theta - theta_wp| below [rad] (2 deg)
  double hold_radius = 0.01;          ///< in Settle, no translation fed back inside this [m]
  double align_tolerance = 0.07;      ///< modules aligned: |beta_d - beta| below [rad] (4 deg)
  /// The segment tracker's test with the ICR-path transients (robot
  /// transient_mode = 1) [rad]: that core commands only concurrent sets
  /// while it drives and scales the body's speed by how far the path still
  /// has to go, so the modules can finish turning on the move. The lambda
  /// rule (whose modules push across their wheels until aligned) and the
  /// continuous follower (at its cruise speed, shape I's tracking measured
  /// 0.014 -> 0.070 m with it) keep align_tolerance. Measured on the paper's
  /// course (README, "Steering transients").
  double icr_align_tolerance = 0.6;
  double align_speed = 0.003;  ///< module creep speed while aligning [m/s]
  double align_timeout = 3.0;  ///< give up aligning after [s]
  /// Only telemetry stamped this long after Align began counts: older frames
  /// still show the targets of the previous command [s].
  double align_settle_time = 0.1;
  bool predict_latency = true;  ///< predict the pose over its latency
  /// Pose filter: estimate = prediction + g (measurement - prediction), the
  /// prediction from the last estimate and the twists sent since; 1 = raw poses.
  double pose_filter_gain = 0.4;
  /// Which follower run_course drives: 0 = the paper's segment tracker
  /// (stop and align at every waypoint), 1 = the continuous follower.
  int follower = 0;
  /// Continuous follower: largest corner arc radius [m] (each corner's arc
  /// is also kept within half of the shorter neighbouring segment).
  double corner_radius = 0.25;
  /// Continuous follower: largest distance the path may pass a corner's
  /// waypoint at [m]; the arc radius is cut to r (1/cos(phi/2) - 1) <= this.
  double corner_tolerance = 0.3;
  /// Continuous follower: lateral acceleration limit on the arcs [m/s^2].
  double lateral_accel_max = 0.3;
  /// Continuous follower: fraction of steer_rate_max / wheel_rate_max the
  /// reference may ask for (the rest is left to the feedback).
  double limit_margin = 0.5;
  /// Continuous follower: cruise speed [m/s]; 0 (the default): as fast as
  /// the limits allow, limit_margin * wheel_rate_max * wheel_radius on a
  /// straight (0.2625 m/s with the default parameters; the curvature,
  /// steering and wheel limits slow it on arcs and heading changes). The
  /// segment tracker's cruise speed is speed_max.
  double cruise_speed = 0.0;
};

/// The continuous follower's cruise speed (cruise_speed, or the limits') [m/s].
inline double continuous_cruise_speed(const TrackerConfig& c, double wheel_rate_max, double wheel_radius) {
  return c.cruise_speed > 0.0 ? c.cruise_speed : c.limit_margin * wheel_rate_max * wheel_radius;
}

}  // namespace htetro::host
