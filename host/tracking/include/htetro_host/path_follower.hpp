// What run_course drives: a follower turns poses into body twists along a
// course. Two implementations: WaypointTracker (the paper's segment tracker,
// tracker.hpp) and ContinuousFollower (blended corners, continuous_follower.hpp);
// make_path_follower picks one by TrackerConfig::follower.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>

#include "htetro/htetro.hpp"
#include "htetro_host/course.hpp"
#include "htetro_host/layer1_feedback.hpp"
#include "htetro_host/pose.hpp"
#include "htetro_host/robot_interface.hpp"
#include "htetro_host/tracker_config.hpp"

namespace htetro::host {

enum class TrackerPhase : uint8_t { Align = 0, Track = 1, Settle = 2, Done = 3 };

/// A straight piece of reference path for the cross-track metric.
struct Segment {
  Waypoint a;  ///< start (previous waypoint or start pose)
  Waypoint b;  ///< the waypoint being tracked
};

/// The reference geometry for the error metrics: the point of segment s
/// nearest p, and p minus it (world) [m].
htetro::Vec2<double> cross_track_error(const Segment& s, double x, double y);

class PathFollower {
 public:
  virtual ~PathFollower() = default;
  /// Layer 1 on a new pose; returns the twist to send. now: robot time [s];
  /// telemetry: the latest module telemetry (nullptr if none yet).
  virtual htetro::BodyTwist<double> on_pose(const PoseMeasurement& pose, double now,
                                            const ModuleTelemetry* telemetry) = 0;
  /// The reference at time now [s].
  virtual Reference reference(double now) const = 0;
  /// The robot was commanded to stop at `now` (no fresh poses).
  virtual void hold(double now) = 0;
  /// Poses are fresh again after a hold that began at `held_since`: the
  /// reference pauses for the held time instead of running ahead.
  virtual void resume(double held_since, double now) = 0;
  virtual TrackerPhase phase() const = 0;
  virtual bool done() const = 0;
  /// 0-based index of the waypoint being tracked (== count when done).
  virtual size_t waypoint_index() const = 0;
  virtual size_t waypoint_count() const = 0;
  /// The straight piece of reference path the cross-track error is taken
  /// against (the segment tracker: its segment; the continuous follower:
  /// the path's tangent at the point nearest the estimate).
  virtual const Segment& segment() const = 0;
  /// Pose estimate used by the last update (latency-predicted).
  virtual const Pose2& estimate() const = 0;
  /// After a shape transformation at the current waypoint (the runner held
  /// and resumed the follower around it): the body now has `shape`'s
  /// geometry and its centroid is at `pose` (it moved with the geometry).
  virtual void restart_from(const Pose2& pose, double now, htetro::Shape shape) = 0;
};

/// What both followers share: the pose estimate, the phase and its clock,
/// and so the stale-pose hold and resume.
class FollowerBase : public PathFollower {
 public:
  void hold(double now) override;
  void resume(double held_since, double now) override;
  TrackerPhase phase() const override { return phase_; }
  bool done() const override { return phase_ == TrackerPhase::Done; }
  const Pose2& estimate() const override { return pose_.estimate(); }

 protected:
  /// tolerance: the steering error below which Align ends [rad].
  FollowerBase(const Pose2& start, const TrackerConfig& config, double tolerance)
      : pose_(start, config), align_tolerance_(tolerance) {}
  /// The start of every on_pose: folds the pose into the estimate and ends
  /// Align (-> Track, the phase clock restarted) once the modules are aligned
  /// (within align_tolerance_).
  const Pose2& update_estimate(const PoseMeasurement& pose, double now, const ModuleTelemetry* telemetry,
                               const TrackerConfig& config);
  PosePredictor pose_;
  TrackerPhase phase_ = TrackerPhase::Align;
  double phase_start_ = 0.0;  ///< time the current phase began [s]
  double align_tolerance_;    ///< Align ends below this steering error [rad]
};

/// The follower config.follower names (0: WaypointTracker, 1: ContinuousFollower).
std::unique_ptr<PathFollower> make_path_follower(const Course& course, const Pose2& start,
                                                 htetro::Shape shape,
                                                 const htetro::RobotParams<double>& params,
                                                 const TrackerConfig& config);

/// "segments" -> 0, "continuous" -> 1; false for anything else.
bool parse_follower_name(const std::string& s, int* out);
const char* follower_name(int follower);

}  // namespace htetro::host
