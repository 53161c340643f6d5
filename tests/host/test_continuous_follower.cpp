// The continuous follower (host/tracking/include/htetro_host/continuous_follower.hpp):
// its plan (blended corners, limits, no stall) and complete runs in-process
// on the paper's course and on courses/*.csv for every shape.
//
// Bounds for the runs (default disturbed profile, seed 1, cross-track error
// per axis against the follower's own path, as RunSummary reports it):
// RMS 0.008 m per axis. Measured 0.002-0.006 m; without the steering lead
// (feed-forward of the reference 1 / steer_kp ahead) the paper's course
// measures 0.007-0.009 m in X, so a lost lead or a broken corner blend
// (an unblended 90 deg corner at 0.2 m/s: > 0.02 m) fails.
// Time: the paper's course must take at most 27.0 s with the default
// options (30 % below the segment tracker's 38.6 s; cruise speed from the
// limits, 0.2625 m/s: measured 25.55-25.65 s; at 0.2 m/s it took 30.1 s).
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "../support/all_shapes.hpp"
#include "../support/tolerances.hpp"
#include "htetro_host/config_file.hpp"
#include "htetro_host/continuous_follower.hpp"
#include "htetro_host/runner.hpp"
#include "htetro_host/tracker.hpp"

using namespace htetro::host;
using htetro::Shape;

namespace {
constexpr double kRmsBound = 0.008;        // [m], per axis
constexpr double kPaperCourseTime = 27.0;  // [s]
using htetro_test::kAllShapes;
const char* kCourses[] = {"zigzag.csv", "heading_on_the_move.csv", "spin_on_the_spot.csv"};

Course course_file(const std::string& name) {
  const CourseResult c = load_course(std::string(HTETRO_COURSES_DIR) + "/" + name);
  EXPECT_TRUE(c.ok) << c.error;
  return c.course;
}

TrackerConfig continuous() {
  TrackerConfig c;
  c.follower = 1;
  return c;
}
}  // namespace

TEST(ContinuousFollowerPlan, CornersAreBlendedWithinHalfTheShorterSegment) {
  // A 90 deg corner between 1 m legs: arc radius 0.25 m, cut 0.25 (sqrt 2 - 1).
  Course c;
  c.waypoints = {{{1.0, 0.0, 0.0}}, {{1.0, 1.0, 0.0}}};
  ContinuousFollower f(c, Pose2{}, Shape::I, htetro::RobotParams<double>{}, continuous());
  ASSERT_EQ(f.leg_count(), 1u);
  EXPECT_NEAR(f.corner_cut(), 0.25 * (std::sqrt(2.0) - 1.0), htetro_test::kDoubleAccumulated);
  double kappa_max = 0.0;
  for (const auto& q : f.legs()[0].path) kappa_max = std::max(kappa_max, std::fabs(q.kappa));
  EXPECT_NEAR(kappa_max, 4.0, htetro_test::kDoubleAccumulated);
  // Short legs (0.2 m): the tangent length is 0.1 m, the radius 0.1 m.
  c.waypoints = {{{0.2, 0.0, 0.0}}, {{0.2, 0.2, 0.0}}};
  ContinuousFollower g(c, Pose2{}, Shape::I, htetro::RobotParams<double>{}, continuous());
  EXPECT_NEAR(g.corner_cut(), 0.1 * (std::sqrt(2.0) - 1.0), htetro_test::kDoubleAccumulated);
  // A corner tolerance of 2 cm cuts the radius of the 1 m corner to 0.02 / (sqrt 2 - 1).
  c.waypoints = {{{1.0, 0.0, 0.0}}, {{1.0, 1.0, 0.0}}};
  TrackerConfig tight = continuous();
  tight.corner_tolerance = 0.02;
  ContinuousFollower h(c, Pose2{}, Shape::I, htetro::RobotParams<double>{}, tight);
  EXPECT_NEAR(h.corner_cut(), 0.02, htetro_test::kDoubleAccumulated);
  double kappa_tight = 0.0;
  for (const auto& q : h.legs()[0].path) kappa_tight = std::max(kappa_tight, std::fabs(q.kappa));
  EXPECT_NEAR(kappa_tight, (std::sqrt(2.0) - 1.0) / 0.02, 1e-6);
}

TEST(ContinuousFollowerPlan, SpinsAndCuspsBreakThePathElseItIsOneLeg) {
  const ContinuousFollower paper(default_course(), Pose2{}, Shape::O, htetro::RobotParams<double>{},
                                 continuous());
  EXPECT_EQ(paper.leg_count(), 1u);
  const ContinuousFollower spin(course_file("spin_on_the_spot.csv"), Pose2{}, Shape::O,
                                htetro::RobotParams<double>{}, continuous());
  ASSERT_EQ(spin.leg_count(), 4u);  // run, spin, run, spin
  EXPECT_TRUE(spin.legs()[1].spin);
  EXPECT_NEAR(std::fabs(spin.legs()[1].turn), M_PI, htetro_test::kDoubleAccumulated);
  const ContinuousFollower zig(course_file("zigzag.csv"), Pose2{}, Shape::O, htetro::RobotParams<double>{},
                               continuous());
  EXPECT_EQ(zig.leg_count(), 2u);  // one cusp (the 160 deg corner)
}

TEST(ContinuousFollowerPlan, TimetableRespectsTheLimitsAndNeverStalls) {
  const htetro::RobotParams<double> p{};
  const TrackerConfig cfg = continuous();
  for (const Shape shape : kAllShapes) {
    for (const char* name : kCourses) {
      const ContinuousFollower f(course_file(name), Pose2{}, shape, p, cfg);
      for (const auto& leg : f.legs()) {
        if (leg.spin) continue;
        for (size_t j = 1; j < leg.path.size(); ++j) {
          const auto& a = leg.path[j - 1];
          const auto& b = leg.path[j];
          ASSERT_LT(b.t - a.t, 0.2) << name << " shape " << htetro::shape_letter(shape)
                                    << " stalls at s = " << a.s;
          EXPECT_LE(a.v, continuous_cruise_speed(cfg, p.wheel_rate_max, p.wheel_radius) + 1e-12);
          EXPECT_LE(a.v * a.v * std::fabs(a.kappa), cfg.lateral_accel_max + 1e-9);
          EXPECT_LE(a.v * std::fabs(a.dtheta_ds), cfg.yaw_rate_max + 1e-9);
        }
      }
    }
  }
}

TEST(ContinuousFollowerPlan, TheDefaultCruiseSpeedComesFromTheWheelLimit) {
  const htetro::RobotParams<double> p{};
  TrackerConfig cfg = continuous();
  EXPECT_NEAR(continuous_cruise_speed(cfg, p.wheel_rate_max, p.wheel_radius),
              cfg.limit_margin * p.wheel_rate_max * p.wheel_radius, htetro_test::kDoubleRoundoff);
  cfg.cruise_speed = 0.15;
  EXPECT_EQ(continuous_cruise_speed(cfg, p.wheel_rate_max, p.wheel_radius), 0.15);
}

TEST(ContinuousFollowerPlan, AWaypointWithAShapeColumnIsAStop) {
  // Without a shape column the corner at (1, 0) is blended: one leg. With
  // one the path stops on the waypoint (two legs, the first ending there).
  Course c;
  c.waypoints = {{{1.0, 0.0, 0.0}}, {{1.0, 1.0, 0.0}}};
  const htetro::RobotParams<double> p{};
  EXPECT_EQ(ContinuousFollower(c, Pose2{}, Shape::O, p, continuous()).leg_count(), 1u);
  c.waypoints[0].has_shape = true;
  c.waypoints[0].shape = Shape::I;
  const ContinuousFollower f(c, Pose2{}, Shape::O, p, continuous());
  ASSERT_EQ(f.leg_count(), 2u);
  EXPECT_NEAR(f.legs()[0].path.back().x, 1.0, htetro_test::kDoubleAccumulated);
  EXPECT_NEAR(f.legs()[0].path.back().y, 0.0, htetro_test::kDoubleAccumulated);
  EXPECT_EQ(f.legs()[0].path.back().v, 0.0);
}

// Regression: the follower went on along its old path after a
// transformation (the centroid had moved with the geometry): corridor.csv
// measured RMS 0.065 m. It now stops on the waypoint and re-plans from the
// new centroid.
TEST(ContinuousFollowerRun, ReplansAfterATransformationAtAWaypoint) {
  RunOptions o;
  o.course = course_file("corridor.csv");
  o.shape = Shape::O;
  o.tracker = continuous();
  o.timeout = 150.0;
  SimConfig sim = SimConfig::disturbed();
  sim.seed = 1;
  const RunSummary s = run_simulation(o, sim);
  ASSERT_TRUE(s.completed) << s.transform_error << " reached " << s.waypoints_reached;
  EXPECT_EQ(s.transformations, 2);
  EXPECT_EQ(s.final_shape, Shape::O);
  EXPECT_LE(std::hypot(s.rms_x, s.rms_y), 0.01);
  EXPECT_LE(s.err_max, 0.03);
}

class ContinuousRun : public ::testing::TestWithParam<std::tuple<Shape, int>> {};

TEST_P(ContinuousRun, CompletesWithinBounds) {
  const Shape shape = std::get<0>(GetParam());
  const int course = std::get<1>(GetParam());  // -1: the paper's course
  RunOptions o;
  o.course = course < 0 ? default_course() : course_file(kCourses[course]);
  o.shape = shape;
  o.tracker = continuous();
  o.timeout = 120.0;
  SimConfig sim = SimConfig::disturbed();
  sim.seed = 1;
  const RunSummary s = run_simulation(o, sim);
  ASSERT_TRUE(s.completed) << "reached " << s.waypoints_reached << " of " << s.waypoint_count
                           << " by t = " << s.time;
  EXPECT_EQ(s.waypoints_reached, o.course.waypoints.size());
  EXPECT_LT(s.rms_x, kRmsBound);
  EXPECT_LT(s.rms_y, kRmsBound);
  EXPECT_GT(s.rms_x + s.rms_y, 0.0);
  EXPECT_LE(s.wheel_rate_peak, 15.0 + 1e-6);
  if (course < 0) {
    EXPECT_LT(s.time, kPaperCourseTime);
  }
}

INSTANTIATE_TEST_SUITE_P(AllShapesAllCourses, ContinuousRun,
                         ::testing::Combine(::testing::ValuesIn(kAllShapes), ::testing::Values(-1, 0, 1, 2)));

TEST(FollowerSelection, TheConfigFileKeyPicksTheFollower) {
  RunConfig c;
  std::string e;
  ASSERT_TRUE(load_config_text("[tracker]\nfollower = 1\n", "f.toml", "default", &c, &e)) << e;
  EXPECT_EQ(c.tracker.follower, 1);
  const auto f = make_path_follower(default_course(), Pose2{}, Shape::O, c.robot, c.tracker);
  EXPECT_NE(dynamic_cast<const ContinuousFollower*>(f.get()), nullptr);
  ASSERT_TRUE(load_config_text("[tracker]\nfollower = 0\n", "f.toml", "default", &c, &e)) << e;
  const auto g = make_path_follower(default_course(), Pose2{}, Shape::O, c.robot, c.tracker);
  EXPECT_NE(dynamic_cast<const WaypointTracker*>(g.get()), nullptr);
  EXPECT_FALSE(load_config_text("[tracker]\nfollower = 2\n", "f.toml", "default", &c, &e));
  int v = -1;
  EXPECT_TRUE(parse_follower_name("continuous", &v));
  EXPECT_EQ(v, 1);
  EXPECT_FALSE(parse_follower_name("pure-pursuit", &v));
}
