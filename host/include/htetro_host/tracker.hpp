// The host waypoint tracker (paper sections III and IV).
//
// Waypoints hold a position and an orientation. The reference between
// waypoint k-1 (or the start pose) and waypoint k is the straight segment
// A -> B; progress u in [0, 1] follows one trapezoidal profile whose speed
// and acceleration limits satisfy both the linear limits (times the segment
// length) and the angular limits (times the heading change), so position and
// orientation arrive together. Per segment:
//   Align  - the robot holds still while the modules steer to the segment's
//            first twist (a creep twist, module speeds <= align_speed), until
//            telemetry reports every steering error below align_tolerance;
//   Track  - the reference runs along the profile;
//   Settle - the reference waits at B until the pose is within
//            position_tolerance AND heading_tolerance of it; then the next
//            waypoint is given (Align again), or the course is done.
// On every pose (the pose-sensor rate), layer 1 (htetro::locate_icr) turns
// the desired centroid velocity v = v_ref + k_pos (p_ref - p) (world, fed
// back part capped) and the heading error into a body twist. The pose is
// first predicted forward over its latency with the twists sent since.
#pragma once

#include <cstddef>
#include <deque>

#include "htetro/htetro.hpp"
#include "htetro_host/course.hpp"
#include "htetro_host/pose.hpp"
#include "htetro_host/robot_interface.hpp"
#include "htetro_host/trapezoid.hpp"

namespace htetro::host {

struct TrackerConfig {
  double speed_max = 0.2;            ///< cruise speed along a segment [m/s]
  double accel_max = 0.25;           ///< along-segment acceleration [m/s^2]
  double yaw_rate_max = 0.4;         ///< orientation profile rate [rad/s]
  double yaw_accel_max = 0.5;        ///< orientation profile acceleration [rad/s^2]
  double k_pos = 1.5;                ///< position feedback gain [1/s]
  double feedback_speed_max = 0.1;   ///< cap on the fed-back velocity [m/s]
  double position_tolerance = 0.015; ///< waypoint reached: |p - p_wp| below [m]
  double heading_tolerance = 0.035;  ///< and |theta - theta_wp| below [rad] (2 deg)
  double hold_radius = 0.01;         ///< in Settle, no translation fed back inside this [m]
  double align_tolerance = 0.07;     ///< modules aligned: |beta_d - beta| below [rad] (4 deg)
  double align_speed = 0.003;        ///< module creep speed while aligning [m/s]
  double align_timeout = 3.0;        ///< give up aligning after [s]
  /// Only telemetry stamped this long after Align began counts: older frames
  /// still show the targets of the previous command [s].
  double align_settle_time = 0.1;
  bool predict_latency = true;       ///< predict the pose over its latency
  /// Pose filter: estimate = prediction + g (measurement - prediction), the
  /// prediction from the last estimate and the twists sent since; 1 = raw poses.
  double pose_filter_gain = 0.4;
};

enum class TrackerPhase : uint8_t { Align = 0, Track = 1, Settle = 2, Done = 3 };

struct Segment {
  Waypoint a;  ///< start (previous waypoint or start pose)
  Waypoint b;  ///< the waypoint being tracked
};

/// The reference at one instant (world frame).
struct Reference {
  double x = 0.0, y = 0.0, theta = 0.0;     ///< [m], [m], [rad]
  double vx = 0.0, vy = 0.0, omega = 0.0;   ///< [m/s], [m/s], [rad/s]
};

class WaypointTracker {
 public:
  WaypointTracker(const Course& course, const Pose2& start, htetro::Shape shape,
                  const htetro::RobotParams<double>& params, const TrackerConfig& config);

  /// Layer 1 on a new pose; returns the twist to send. now: robot time [s];
  /// telemetry: the latest module telemetry (nullptr if none yet).
  htetro::BodyTwist<double> on_pose(const PoseMeasurement& pose, double now,
                                    const ModuleTelemetry* telemetry);
  /// The reference at time now [s].
  Reference reference(double now) const;
  /// The robot was commanded to stop at `now` (no fresh poses): the pose
  /// prediction integrates a zero twist from then on.
  void hold(double now);
  /// Poses are fresh again after a hold that began at `held_since`: the
  /// reference pauses for the held time instead of running ahead.
  void resume(double held_since, double now);
  /// After a shape transformation at the current waypoint: the body now has
  /// `shape`'s geometry and its centroid is at `pose`; the segment to the
  /// next waypoint starts again from there (Align first).
  void restart_from(const Pose2& pose, double now, htetro::Shape shape);

  TrackerPhase phase() const { return phase_; }
  bool done() const { return phase_ == TrackerPhase::Done; }
  /// 0-based index of the waypoint being tracked (== count when done).
  size_t waypoint_index() const { return index_; }
  size_t waypoint_count() const { return course_.waypoints.size(); }
  const Segment& segment() const { return segment_; }
  /// Pose estimate used by the last update (latency-predicted).
  const Pose2& estimate() const { return estimate_; }
  const htetro::IcrCommand<double>& last_icr() const { return icr_; }

 private:
  void start_segment(double now);
  bool aligned(const ModuleTelemetry* t, double now) const;
  Pose2 predict(const PoseMeasurement& m, double now) const;
  Pose2 integrate_sent(Pose2 p, double from, double to) const;
  htetro::BodyTwist<double> creep_twist(double theta) const;

  Course course_;
  htetro::RobotParams<double> params_;
  htetro::ShapeGeometry<double> geometry_;
  TrackerConfig config_;
  size_t index_ = 0;
  Segment segment_;
  TrackerPhase phase_ = TrackerPhase::Align;
  Trapezoid profile_;
  double length_ = 0.0;       ///< segment length [m]
  double turn_ = 0.0;         ///< heading change along the segment [rad]
  double phase_start_ = 0.0;  ///< time the current phase began [s]
  Pose2 estimate_;
  double estimate_time_ = -1.0;  ///< time of estimate_ [s]; < 0 before the first pose
  htetro::IcrCommand<double> icr_{};
  std::deque<std::pair<double, htetro::BodyTwist<double>>> sent_;  ///< (time, twist) history
};

/// The reference geometry for the error metrics: the point of segment s
/// nearest p, and p minus it (world) [m].
htetro::Vec2<double> cross_track_error(const Segment& s, double x, double y);

}  // namespace htetro::host
