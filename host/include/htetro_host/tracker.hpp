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

#include "htetro/htetro.hpp"
#include "htetro_host/course.hpp"
#include "htetro_host/layer1_feedback.hpp"
#include "htetro_host/path_follower.hpp"
#include "htetro_host/pose.hpp"
#include "htetro_host/robot_interface.hpp"
#include "htetro_host/trapezoid.hpp"

namespace htetro::host {



class WaypointTracker final : public PathFollower {
 public:
  WaypointTracker(const Course& course, const Pose2& start, htetro::Shape shape,
                  const htetro::RobotParams<double>& params, const TrackerConfig& config);

  /// Layer 1 on a new pose; returns the twist to send. now: robot time [s];
  /// telemetry: the latest module telemetry (nullptr if none yet).
  htetro::BodyTwist<double> on_pose(const PoseMeasurement& pose, double now,
                                    const ModuleTelemetry* telemetry) override;
  /// The reference at time now [s].
  Reference reference(double now) const override;
  /// The robot was commanded to stop at `now` (no fresh poses): the pose
  /// prediction integrates a zero twist from then on.
  void hold(double now) override;
  /// Poses are fresh again after a hold that began at `held_since`: the
  /// reference pauses for the held time instead of running ahead.
  void resume(double held_since, double now) override;

  TrackerPhase phase() const override { return phase_; }
  bool done() const override { return phase_ == TrackerPhase::Done; }
  /// 0-based index of the waypoint being tracked (== count when done).
  size_t waypoint_index() const override { return index_; }
  size_t waypoint_count() const override { return course_.waypoints.size(); }
  const Segment& segment() const override { return segment_; }
  /// Pose estimate used by the last update (latency-predicted).
  const Pose2& estimate() const override { return pose_.estimate(); }
  const htetro::IcrCommand<double>& last_icr() const { return icr_; }

 private:
  void start_segment(double now);
  htetro::BodyTwist<double> segment_creep(double theta) const;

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
  PosePredictor pose_;
  htetro::IcrCommand<double> icr_{};
};

}  // namespace htetro::host
