// A planar pose in the world frame, the body <-> world transforms of points
// and vectors, and the integration of a body twist over a step: the one copy
// the plant, the tracker's pose predictor and the hardware odometry share.
//
// Frames (docs/kinematics.md): world F_w; body F_b at the centroid O_b,
// x forward, rotated by theta (CCW) from F_w. Units: [m], [rad], [s].
// C++14, no standard-library headers: compiles for the ATmega2560.
#pragma once

#include "htetro/scalar_math.hpp"
#include "htetro/shape.hpp"
#include "htetro/twist.hpp"

namespace htetro {

template <typename T>
struct Pose2 {
  T x = static_cast<T>(0);      ///< O_b in F_w [m]
  T y = static_cast<T>(0);      ///< [m]
  T theta = static_cast<T>(0);  ///< yaw of F_b in F_w, CCW [rad]
};

/// Vector v rotated by angle [rad] (CCW): a body-frame vector of a robot at
/// yaw angle in world axes.
template <typename T>
Vec2<T> rotate(Vec2<T> v, T angle) {
  const T c = sm::cos(angle), s = sm::sin(angle);
  return {c * v.x - s * v.y, s * v.x + c * v.y};
}

/// A world-frame vector in F_b axes, for a robot at yaw theta [rad]
/// (R(-theta) w; eq. (error) of the paper prints R(theta), the inverse is meant).
template <typename T>
Vec2<T> world_to_body(Vec2<T> w, T theta) {
  const T c = sm::cos(theta);
  const T s = sm::sin(theta);
  return {c * w.x + s * w.y, -s * w.x + c * w.y};
}

/// Point p of F_b in world coordinates [m].
template <typename T>
Vec2<T> body_to_world(const Pose2<T>& pose, Vec2<T> p) {
  const T c = sm::cos(pose.theta), s = sm::sin(pose.theta);
  return {pose.x + c * p.x - s * p.y, pose.y + s * p.x + c * p.y};
}

/// World point w in F_b coordinates [m].
template <typename T>
Vec2<T> world_to_body(const Pose2<T>& pose, Vec2<T> w) {
  return world_to_body(Vec2<T>{w.x - pose.x, w.y - pose.y}, pose.theta);
}

/// Pose after moving with body twist t for dt [s], the midpoint rule:
/// the centroid velocity is rotated by the heading at the middle of the step
/// (exact for a constant twist when omega dt is small; second-order
/// otherwise). theta is wrapped to (-pi, pi].
template <typename T>
Pose2<T> integrate_twist(const Pose2<T>& pose, const BodyTwist<T>& t, T dt) {
  const T mid = pose.theta + static_cast<T>(0.5) * t.omega * dt;
  const T c = sm::cos(mid), s = sm::sin(mid);
  Pose2<T> out;
  out.x = pose.x + (c * t.vx - s * t.vy) * dt;
  out.y = pose.y + (s * t.vx + c * t.vy) * dt;
  out.theta = sm::wrap_pi(pose.theta + t.omega * dt);
  return out;
}

}  // namespace htetro
