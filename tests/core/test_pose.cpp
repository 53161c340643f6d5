// htetro/pose.hpp: body <-> world transforms and the midpoint integration of
// a body twist, against closed forms.
#include <gtest/gtest.h>

#include <cmath>

#include "htetro/pose.hpp"

namespace {

using htetro::BodyTwist;
using htetro::Pose2;
using htetro::Vec2;

constexpr double kExact = 1e-12;  ///< round-off only [m], [rad]

TEST(Pose, BodyToWorldAndBackRoundTrip) {
  const Pose2<double> p = {1.0, -2.0, 0.7};
  const Vec2<double> b = {0.3, -0.1};
  const Vec2<double> w = htetro::body_to_world(p, b);
  EXPECT_NEAR(w.x, 1.0 + std::cos(0.7) * 0.3 + std::sin(0.7) * 0.1, kExact);
  EXPECT_NEAR(w.y, -2.0 + std::sin(0.7) * 0.3 - std::cos(0.7) * 0.1, kExact);
  const Vec2<double> back = htetro::world_to_body(p, w);
  EXPECT_NEAR(back.x, b.x, kExact);
  EXPECT_NEAR(back.y, b.y, kExact);
}

TEST(Pose, RotateByAQuarterTurn) {
  const Vec2<double> r = htetro::rotate(Vec2<double>{1.0, 0.0}, M_PI / 2);
  EXPECT_NEAR(r.x, 0.0, kExact);
  EXPECT_NEAR(r.y, 1.0, kExact);
}

TEST(Pose, AStraightTwistMovesAlongTheHeading) {
  const Pose2<double> p = {0.5, 0.5, M_PI / 3};
  const Pose2<double> q = htetro::integrate_twist(p, BodyTwist<double>{0.2, -0.1, 0.0}, 2.0);
  EXPECT_NEAR(q.x, 0.5 + 2.0 * (std::cos(M_PI / 3) * 0.2 + std::sin(M_PI / 3) * 0.1), kExact);
  EXPECT_NEAR(q.y, 0.5 + 2.0 * (std::sin(M_PI / 3) * 0.2 - std::cos(M_PI / 3) * 0.1), kExact);
  EXPECT_NEAR(q.theta, M_PI / 3, kExact);
}

TEST(Pose, SmallStepsFollowTheExactArc) {
  // v = 0.3 m/s forward, omega = 0.5 rad/s: a circle of radius 0.6 m about
  // (0, 0.6) from the origin. After 2 s (1 rad): (R sin 1, R (1 - cos 1)).
  Pose2<double> p;
  const BodyTwist<double> t = {0.3, 0.0, 0.5};
  const int steps = 100;
  for (int k = 0; k < steps; ++k) p = htetro::integrate_twist(p, t, 2.0 / steps);
  const double r = 0.6;
  EXPECT_NEAR(p.x, r * std::sin(1.0), 1e-5);
  EXPECT_NEAR(p.y, r * (1.0 - std::cos(1.0)), 1e-5);
  EXPECT_NEAR(p.theta, 1.0, kExact);
}

TEST(Pose, HeadingIsWrapped) {
  const Pose2<double> p = {0.0, 0.0, 3.0};
  const Pose2<double> q = htetro::integrate_twist(p, BodyTwist<double>{0.0, 0.0, 1.0}, 0.5);
  EXPECT_NEAR(q.theta, 3.5 - 2 * M_PI, kExact);
}

TEST(Pose, DefaultPoseIsTheOrigin) {
  const Pose2<float> p;
  EXPECT_EQ(p.x, 0.0f);
  EXPECT_EQ(p.y, 0.0f);
  EXPECT_EQ(p.theta, 0.0f);
}

}  // namespace
