// Every shape on the paper's course, ideal and default disturbed, in-process.
//
// Bounds (RMS error against the reference segment, per axis):
//  - disturbed: 0.015 m. The target is 0.03 m; the runs measure
//    0.004-0.0055 m (seed 1), so 0.015 m leaves room for other seeds while a
//    regression of 2x (e.g. lost latency compensation, ~0.012 m) is close and
//    a broken steering loop (>= 0.03 m) fails.
//  - ideal: 0.005 m. With no noise or lag the error comes from the tracker's
//    own lag at the segment ends and starts (measured 0.0016-0.0017 m).
//  - hardware (every effect of the hardware profile, seed 1): 0.05 m, the
//    issue's bar. Measured 0.005-0.009 m (X), 0.005-0.006 m (Y); even 4x
//    the profile stays near 0.02 m. The position feedback hides a missing
//    calibration (O uncalibrated: 0.009 / 0.006 m), so test_disturbances
//    checks the calibration itself.
// Completion within 60 s: the profile alone needs ~33 s (6.06 m at 0.2 m/s
// plus ramps); alignment and settling add a few seconds.
#include <gtest/gtest.h>

#include "../support/all_shapes.hpp"
#include "htetro_host/runner.hpp"

using namespace htetro::host;
using htetro::Shape;

namespace {
constexpr double kRmsBoundDisturbed = 0.015;  // [m]
constexpr double kRmsBoundIdeal = 0.005;      // [m]
constexpr double kRmsBoundHardware = 0.05;    // [m]
constexpr double kTimeBound = 60.0;           // [s]
// Max module slip speed: measured <= 0.003 m/s ideal (transients happen while
// aligning, at creep speed) and <= 0.015 m/s disturbed (encoder error and
// pose noise). Bounds: 0.01 and 0.04 m/s (20 % of the 0.2 m/s cruise speed).
constexpr double kSlipMaxBoundIdeal = 0.01;      // [m/s]
constexpr double kSlipMaxBoundDisturbed = 0.04;  // [m/s]
}  // namespace

class CourseRun : public ::testing::TestWithParam<std::tuple<Shape, bool>> {};

TEST_P(CourseRun, CompletesThePapersCourseWithinBounds) {
  const Shape shape = std::get<0>(GetParam());
  const bool ideal = std::get<1>(GetParam());
  RunOptions o;
  o.course = default_course();
  o.shape = shape;
  o.timeout = 120.0;
  SimConfig sim = ideal ? SimConfig::ideal() : SimConfig::disturbed();
  sim.seed = 1;
  const RunSummary s = run_simulation(o, sim);
  ASSERT_TRUE(s.completed) << "reached " << s.waypoints_reached << " of 5 by t = " << s.time;
  EXPECT_EQ(s.waypoints_reached, 5u);
  EXPECT_LT(s.time, kTimeBound);
  const double bound = ideal ? kRmsBoundIdeal : kRmsBoundDisturbed;
  EXPECT_LT(s.rms_x, bound);
  EXPECT_LT(s.rms_y, bound);
  EXPECT_GT(s.rms_x + s.rms_y, 0.0);  // the metric is computed at all
  EXPECT_LT(s.slip_max, ideal ? kSlipMaxBoundIdeal : kSlipMaxBoundDisturbed);
  EXPECT_LE(s.wheel_rate_peak, 15.0 + 1e-6);  // the controller's wheel_rate_max
  EXPECT_GT(s.ticks, 1000);
}

TEST(CourseRun, OtherSeedsStayUnderTheTarget) {
  for (uint64_t seed : {2u, 3u}) {
    RunOptions o;
    o.course = default_course();
    o.shape = Shape::S;
    SimConfig sim = SimConfig::disturbed();
    sim.seed = seed;
    const RunSummary s = run_simulation(o, sim);
    EXPECT_TRUE(s.completed);
    EXPECT_LT(s.rms_x, kRmsBoundDisturbed) << "seed " << seed;
    EXPECT_LT(s.rms_y, kRmsBoundDisturbed) << "seed " << seed;
  }
}

class HardwareCourseRun : public ::testing::TestWithParam<Shape> {};

TEST_P(HardwareCourseRun, CompletesThePapersCourseUnderTheHardwareProfile) {
  RunOptions o;
  o.course = default_course();
  o.shape = GetParam();
  o.timeout = 120.0;
  const RunSummary s = run_simulation(o, SimConfig::hardware());
  ASSERT_TRUE(s.completed) << "reached " << s.waypoints_reached << " of 5 by t = " << s.time;
  EXPECT_LT(s.time, kTimeBound);
  EXPECT_LE(s.rms_x, kRmsBoundHardware);
  EXPECT_LE(s.rms_y, kRmsBoundHardware);
  EXPECT_GT(s.rms_x, 0.0);
  EXPECT_LE(s.wheel_rate_peak, 15.0 + 1e-6);
}

INSTANTIATE_TEST_SUITE_P(AllShapes, HardwareCourseRun, ::testing::ValuesIn(htetro_test::kAllShapes),
                         htetro_test::shape_name);

INSTANTIATE_TEST_SUITE_P(AllShapes, CourseRun,
                         ::testing::Combine(::testing::ValuesIn(htetro_test::kAllShapes), ::testing::Bool()),
                         [](const ::testing::TestParamInfo<std::tuple<Shape, bool>>& i) {
                           return std::string(1, htetro::shape_letter(std::get<0>(i.param))) +
                                  (std::get<1>(i.param) ? "_ideal" : "_disturbed");
                         });
