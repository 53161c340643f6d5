// The continuous path follower: an option beside the paper's segment tracker
// (WaypointTracker) that does not stop at every waypoint.
//
// Path. The start pose and the waypoints form a polygon. Every corner is
// blended by a circular arc tangent to both neighbouring segments, of radius
//   r = min(corner_radius, (shorter neighbouring segment / 2) / tan(phi / 2),
//           corner_tolerance / (1 / cos(phi/2) - 1))
// (phi: the corner's deflection), so each arc uses at most half of either
// segment and the path passes the corner's waypoint at
// r (1 / cos(phi/2) - 1) <= corner_tolerance (corner_cut()). The path is broken (the robot stops) only where
// a motion cannot be blended:
//   - a cusp: deflection above kCuspDeflection (the path reverses);
//   - a spin: a waypoint closer than kMinSectionLength to the previous one
//     (a heading change with no room to blend it): stop, turn on the spot
//     (trapezoid at yaw_rate_max / yaw_accel_max), go on.
//   - a waypoint with a shape column: the robot stops on it to transform,
//     and restart_from() plans the rest from the new centroid.
// The pieces between breaks are "legs".
//
// Heading. Between consecutive waypoints the heading follows a smoothstep in
// arc length s: theta(s) = theta_a + dtheta (3u^2 - 2u^3), u = (s - s_a)/(s_b - s_a),
// reaching each waypoint's heading where the path passes it (the arc's
// midpoint) with zero heading rate there, so the ICR never jumps.
//
// Speed. Sampled every kSampleStep metres of s, v(s) is the largest speed
// within: speed_max; lateral acceleration v^2 |kappa| <= lateral_accel_max;
// yaw rate v |theta'| <= yaw_rate_max; steering rate v |d beta_i / ds| <=
// limit_margin steer_rate_max for every module i of the shape (beta_i: the
// direction of module i's velocity in the body, from the path tangent, the
// heading and theta', so a curvature or heading-rate change costs steering in
// proportion to the module's distance from the centroid); wheel rates
// v (|u_i| + d |d beta_i/ds|) / r_w <= limit_margin wheel_rate_max. Then
// accel_max forwards and backwards, v = 0 at each leg's ends; t(s) follows.
//
// Control: every leg begins with Align (the modules pre-steer with a creep
// twist in the leg's first direction, as the segment tracker does), then
// Track (the reference runs along the timetable); the last leg ends with
// Settle (position_tolerance, heading_tolerance). Layer 1 is the segment
// tracker's: layer1_command on the same pose estimate (layer1_feedback.hpp).
#pragma once

#include <vector>

#include "htetro_host/path_follower.hpp"
#include "htetro_host/trapezoid.hpp"

namespace htetro::host {

/// Deflection above which a corner is a cusp (stop there) [rad] (150 deg).
constexpr double kCuspDeflection = 2.6179938779914944;
/// Waypoints closer than this to the previous one are reached by a spin [m].
constexpr double kMinSectionLength = 0.02;
/// Arc-length step of the sampled path [m].
constexpr double kSampleStep = 0.002;

class ContinuousFollower final : public FollowerBase {
 public:
  ContinuousFollower(const Course& course, const Pose2& start, htetro::Shape shape,
                     const htetro::RobotParams<double>& params, const TrackerConfig& config);

  // PathFollower. segment(): the path's tangent at the sample nearest the
  // estimate (within 0.3 m of the reference), 0.5 m either way, cut at the
  // leg's ends; a spin's: its point. waypoint_index(): the waypoints whose
  // place on the path the reference has passed.
  const Segment& segment() const override { return segment_; }
  size_t waypoint_count() const override { return waypoint_count_; }
  size_t waypoint_index() const override;
  Reference reference(double now) const override;
  /// A transformation: new geometry and estimate, and a new path from
  /// `pose` through the waypoints not yet reached (Align first). The path
  /// stops on every waypoint with a shape column, so the robot transforms
  /// there and not on a blended corner.
  void restart_from(const Pose2& pose, double now, htetro::Shape shape) override;
  htetro::BodyTwist<double> on_pose(const PoseMeasurement& pose, double now,
                                    const ModuleTelemetry* telemetry) override;

  /// Planned duration of all Track phases (no Align, no Settle) [s].
  double planned_time() const;
  /// Largest distance between the path and a waypoint it blends past [m].
  double corner_cut() const { return corner_cut_; }
  /// Number of legs (1 + stops at cusps and spins).
  size_t leg_count() const { return legs_.size(); }

  /// One sample of a leg's path.
  struct Sample {
    double s = 0.0, t = 0.0;              ///< arc length [m], time from the leg's start [s]
    double x = 0.0, y = 0.0, psi = 0.0;   ///< position [m], path tangent [rad]
    double kappa = 0.0;                   ///< path curvature [1/m]
    double theta = 0.0, dtheta_ds = 0.0;  ///< heading [rad], its rate per metre [rad/m]
    double v = 0.0;                       ///< planned speed [m/s]
  };
  struct Leg {
    bool spin = false;
    std::vector<Sample> path;                      ///< run legs: the sampled path
    Pose2 at;                                      ///< spin legs: where [m], heading at the start
    double turn = 0.0;                             ///< spin legs: heading change [rad]
    Trapezoid spin_profile;                        ///< spin legs: in the heading
    std::vector<std::pair<double, size_t>> marks;  ///< (time in leg [s], waypoints reached after it)
    double duration() const { return spin ? spin_profile.duration() : path.empty() ? 0.0 : path.back().t; }
  };
  const std::vector<Leg>& legs() const { return legs_; }

 private:
  /// Plans legs_ from start through course.waypoints[first..].
  void plan(const Course& course, const Pose2& start, size_t first);
  void time_parameterise(Leg& leg) const;
  Reference leg_reference(const Leg& leg, double t) const;
  htetro::BodyTwist<double> leg_creep(const Leg& leg, double theta) const;
  void update_segment(const Pose2& p, double t);

  htetro::RobotParams<double> params_;
  htetro::ShapeGeometry<double> geometry_;
  TrackerConfig config_;
  Course course_;
  std::vector<Leg> legs_;
  size_t leg_ = 0;
  size_t waypoint_count_ = 0;
  size_t first_ = 0;       ///< waypoints reached before the current plan began
  double leg_time_ = 0.0;  ///< time into the current leg at the last pose [s]
  double corner_cut_ = 0.0;
  Pose2 goal_;
  Segment segment_;
};

}  // namespace htetro::host
