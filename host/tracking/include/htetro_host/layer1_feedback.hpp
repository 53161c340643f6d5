// Layer 1 as every path follower uses it (paper section III-A on the host):
// the pose estimate (latency prediction + filter), the feedback that turns a
// moving reference and the estimate into the ICR command, the creep twist
// that pre-steers the modules, and the "modules aligned" test on telemetry.
// WaypointTracker (the paper's segment tracker) and ContinuousFollower both
// drive the core through these, so the two differ only in their reference.
#pragma once

#include <deque>
#include <utility>

#include "htetro/htetro.hpp"
#include "htetro_host/pose.hpp"
#include "htetro_host/robot_interface.hpp"
#include "htetro_host/tracker_config.hpp"

namespace htetro::host {

/// The reference at one instant: a pose and its rate (world frame).
struct Reference : Pose2 {
  double vx = 0.0, vy = 0.0, omega = 0.0;  ///< [m/s], [m/s], [rad/s]
};

/// The pose estimate: each measurement predicted forward over its latency
/// with the twists sent since, blended with the estimate's own prediction
/// (estimate = prediction + g (measurement - prediction); g = 1: raw poses).
class PosePredictor {
 public:
  PosePredictor(const Pose2& start, const TrackerConfig& config) : estimate_(start), config_(config) {}
  /// Folds in a measurement at robot time now [s]; returns the new estimate.
  const Pose2& update(const PoseMeasurement& m, double now);
  /// Records the twist sent at now [s] (body frame).
  void sent(double now, const htetro::BodyTwist<double>& twist);
  const Pose2& estimate() const { return estimate_; }

 private:
  Pose2 integrate_sent(Pose2 p, double from, double to) const;
  Pose2 estimate_;
  double estimate_time_ = -1.0;  ///< time of estimate_ [s]; < 0 before the first pose
  TrackerConfig config_;
  std::deque<std::pair<double, htetro::BodyTwist<double>>> sent_;  ///< (time, twist) history
};

/// Layer 1 on a reference: desired centroid velocity v = v_ref + k_pos (p_ref - p)
/// (world; the fed-back part capped at feedback_speed_max, and zero inside
/// hold_radius when `hold` is set), heading error with the yaw-rate
/// feed-forward folded in, then htetro::locate_icr.
htetro::IcrCommand<double> layer1_command(const Reference& r, const Pose2& estimate, bool hold,
                                          const TrackerConfig& config,
                                          const htetro::RobotParams<double>& params);

/// The twist of direction `direction` (body frame) scaled so the fastest
/// module of `geometry` moves at `module_speed` [m/s]; zero for a zero direction.
htetro::BodyTwist<double> creep_twist(const htetro::BodyTwist<double>& direction,
                                      const htetro::ShapeGeometry<double>& geometry, double module_speed);

/// The steering error below which the segment tracker counts the modules as
/// aligned [rad]: icr_align_tolerance with the ICR-path transients, else
/// align_tolerance.
double align_tolerance(const TrackerConfig& config, const htetro::RobotParams<double>& params);

/// True when telemetry stamped at least align_settle_time after `since` shows
/// every steering error below `tolerance` [rad], or align_timeout has passed.
bool modules_aligned(const ModuleTelemetry* t, double since, double now, const TrackerConfig& config,
                     double tolerance);

}  // namespace htetro::host
