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
//            telemetry reports every steering error below align_tolerance
//            (icr_align_tolerance with the ICR-path transients: that core
//            keeps every driven set concurrent, the turn ends on the move);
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

class WaypointTracker final : public FollowerBase {
 public:
  WaypointTracker(const Course& course, const Pose2& start, htetro::Shape shape,
                  const htetro::RobotParams<double>& params, const TrackerConfig& config);

  // PathFollower (path_follower.hpp documents the contracts).
  htetro::BodyTwist<double> on_pose(const PoseMeasurement& pose, double now,
                                    const ModuleTelemetry* telemetry) override;
  Reference reference(double now) const override;
  size_t waypoint_index() const override { return index_; }
  size_t waypoint_count() const override { return course_.waypoints.size(); }
  const Segment& segment() const override { return segment_; }
  void restart_from(const Pose2& pose, double now, htetro::Shape shape) override;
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
  Trapezoid profile_;
  double length_ = 0.0;  ///< segment length [m]
  double turn_ = 0.0;    ///< heading change along the segment [rad]
  htetro::IcrCommand<double> icr_{};
};

}  // namespace htetro::host
