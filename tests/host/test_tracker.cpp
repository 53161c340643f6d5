#include <gtest/gtest.h>

#include <cmath>

#include "../support/tolerances.hpp"
#include "htetro_host/tracker.hpp"

using namespace htetro::host;

TEST(Trapezoid, RespectsLimitsAndEndsAtRest) {
  const Trapezoid t(1.3, 0.2, 0.25);
  double prev_v = 0, prev_s = 0;
  const double dt = 0.001;
  for (double s = 0; s <= t.duration() + 0.1; s += dt) {
    const ProfilePoint p = t.at(s);
    EXPECT_LE(p.speed, 0.2 + 1e-12);
    EXPECT_LE(std::fabs(p.speed - prev_v), 0.25 * dt + 1e-9);
    EXPECT_GE(p.position, prev_s - 1e-12);
    prev_v = p.speed;
    prev_s = p.position;
  }
  EXPECT_NEAR(t.at(t.duration()).position, 1.3, htetro_test::kDoubleRoundoff);
  EXPECT_NEAR(t.duration(), 1.3 / 0.2 + 0.2 / 0.25,
              htetro_test::kDoubleRoundoff);  // cruise time + one ramp time
}

TEST(Trapezoid, ShortDistanceIsTriangular) {
  const Trapezoid t(0.04, 0.2, 0.25);
  EXPECT_NEAR(t.at(t.duration() / 2).speed, std::sqrt(0.04 * 0.25), htetro_test::kDoubleRoundoff);
  EXPECT_NEAR(t.at(t.duration()).position, 0.04, htetro_test::kDoubleRoundoff);
}

TEST(CrossTrackError, IsTheOffsetToTheNearestPointOfTheSegment) {
  Segment s{{{0, 0, 0}}, {{0, 1.2, 0}}};
  auto e = cross_track_error(s, 0.05, 0.6);
  EXPECT_NEAR(e.x, 0.05, htetro_test::kDoubleRoundoff);
  EXPECT_NEAR(e.y, 0.0, htetro_test::kDoubleRoundoff);
  e = cross_track_error(s, 0.0, 1.3);  // past the end: distance to the end point
  EXPECT_NEAR(e.y, 0.1, htetro_test::kDoubleRoundoff);
}

TEST(WaypointTracker, AdvancesOnlyWithinPositionAndHeadingTolerance) {
  Course c;
  c.waypoints = {{{1.0, 0.0, 0.0}}, {{2.0, 0.0, 0.0}}};
  TrackerConfig cfg;
  WaypointTracker tr(c, Pose2{}, htetro::Shape::O, htetro::RobotParams<double>{}, cfg);
  ModuleTelemetry aligned;  // beta == beta_d
  PoseMeasurement m;
  m.pose = {0, 0, 0};
  tr.on_pose(m, 0.1, &aligned);
  EXPECT_EQ(tr.phase(), TrackerPhase::Align) << "telemetry older than the creep command";
  aligned.stamp = 0.15;
  tr.on_pose(m, 0.2, &aligned);
  EXPECT_EQ(tr.phase(), TrackerPhase::Track);
  const double after = 0.3 + 10.0;  // profile over
  m.stamp = after;
  m.pose = {1.0, 0.0, 0.1};  // position fine, heading 5.7 deg off
  for (int k = 0; k < 5; ++k) tr.on_pose(m, after, &aligned);
  EXPECT_EQ(tr.waypoint_index(), 0u);
  EXPECT_EQ(tr.phase(), TrackerPhase::Settle);
  m.pose = {1.0, 0.0, 0.0};
  for (int k = 0; k < 20; ++k) tr.on_pose(m, after + 0.1 * k, &aligned);  // filter converges
  EXPECT_EQ(tr.waypoint_index(), 1u);
}

TEST(WaypointTracker, ReferenceFollowsTheStraightSegmentWithOrientation) {
  Course c;
  c.waypoints = {{{1.0, 1.0, M_PI / 2}}};
  WaypointTracker tr(c, Pose2{}, htetro::Shape::I, htetro::RobotParams<double>{}, TrackerConfig{});
  ModuleTelemetry aligned;
  aligned.stamp = 1.0;
  PoseMeasurement m;
  tr.on_pose(m, 0.0, &aligned);
  for (double t = 0.0; t < 5.0; t += 0.1) {
    const Reference r = tr.reference(t);
    EXPECT_NEAR(r.x, r.y, htetro_test::kDoubleRoundoff);  // on the diagonal
    EXPECT_NEAR(r.theta, r.x / 1.0 * M_PI / 2,
                htetro_test::kDoubleAccumulated);  // orientation in step with progress
    EXPECT_LE(std::hypot(r.vx, r.vy), TrackerConfig{}.speed_max + 1e-12);
    EXPECT_LE(std::fabs(r.omega), TrackerConfig{}.yaw_rate_max + 1e-12);
  }
}
