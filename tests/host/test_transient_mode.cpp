// The transient mode reaches the firmware in the simulation: from the
// config file ([robot] transient_mode) through SimRobot's parameter
// interface, and the firmware's telemetry then reports the ICR-path mode.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "htetro_host/config_file.hpp"
#include "htetro_host/course.hpp"
#include "htetro_host/runner.hpp"
#include "htetro_sim/sim_robot.hpp"

namespace htetro::host {
namespace {

uint8_t mode_after_a_few_ticks(const RunConfig& cfg) {
  SimRobot robot(htetro::Shape::O, cfg.robot, cfg.sim, Pose2{});
  EXPECT_TRUE(robot.error().empty()) << robot.error();
  uint8_t mode = 0xFF;
  for (int k = 0; k < 20; ++k) {
    robot.send_twist({0.1, 0.05, 0.2});
    robot.wait_for(0.02);
    if (const auto t = robot.receive_telemetry()) mode = t->frame.transient;
  }
  return mode;
}

/// The paper's course in shape `shape` with the transients `mode` (0 lambda,
/// 1 ICR path), everything else from cfg.
RunOptions papers_course(const RunConfig& cfg, htetro::Shape shape, double mode) {
  RunOptions o;
  o.course = default_course();
  o.shape = shape;
  o.params = cfg.robot;
  o.params.transient_mode = mode;
  o.tracker = cfg.tracker;
  return o;
}

TEST(TransientMode, TheConfigFileSelectsTheIcrPathInTheFirmware) {
  RunConfig cfg;
  std::string e;
  ASSERT_TRUE(load_config_text("[robot]\ntransient_mode = 1\n", "t.toml", "ideal", &cfg, &e)) << e;
  EXPECT_EQ(cfg.robot.transient_mode, 1.0);
  EXPECT_EQ(mode_after_a_few_ticks(cfg), static_cast<uint8_t>(htetro::TransientMode::IcrPath));
}

TEST(TransientMode, TheDefaultIsTheLambdaRule) {
  RunConfig cfg;
  std::string e;
  ASSERT_TRUE(load_config_text("", "t.toml", "ideal", &cfg, &e)) << e;
  EXPECT_EQ(cfg.robot.transient_mode, 0.0);
  EXPECT_NE(mode_after_a_few_ticks(cfg), static_cast<uint8_t>(htetro::TransientMode::IcrPath));
}

TEST(TransientMode, TheConfigFileRefusesAModeOutsideTheTable) {
  RunConfig cfg;
  std::string e;
  EXPECT_FALSE(load_config_text("[robot]\ntransient_mode = 2\n", "t.toml", "ideal", &cfg, &e));
  EXPECT_NE(e.find("transient_mode"), std::string::npos) << e;
}

TEST(TransientMode, TheIcrPathCompletesThePapersCourse) {
  RunConfig cfg;
  ASSERT_TRUE(config_for_profile("default", &cfg));
  RunOptions o;
  o.course = default_course();
  o.shape = htetro::Shape::S;
  o.params = cfg.robot;
  o.params.transient_mode = 1.0;
  o.tracker = cfg.tracker;
  const RunSummary s = run_simulation(o, cfg.sim);
  EXPECT_TRUE(s.completed);
  EXPECT_LT(s.time, 40.0);
  EXPECT_LT(s.rms_x, 0.01);
  EXPECT_LT(s.rms_y, 0.01);
}

/// Only the ICR path takes the looser aligned test (icr_align_tolerance):
/// the lambda rule's modules push across their wheels until aligned.
TEST(TransientMode, OnlyTheIcrPathEndsAlignWithTheLooserTolerance) {
  RunConfig cfg;
  std::string e;
  ASSERT_TRUE(load_config_text("[tracker]\nalign_tolerance = 0.05\nicr_align_tolerance = 0.5\n", "t.toml",
                               "default", &cfg, &e))
      << e;
  htetro::RobotParams<double> p = cfg.robot;
  p.transient_mode = 0.0;
  EXPECT_DOUBLE_EQ(align_tolerance(cfg.tracker, p), 0.05);
  p.transient_mode = 1.0;
  EXPECT_DOUBLE_EQ(align_tolerance(cfg.tracker, p), 0.5);
  EXPECT_FALSE(load_config_text("[tracker]\nicr_align_tolerance = 2\n", "t.toml", "default", &cfg, &e));
  EXPECT_NE(e.find("icr_align_tolerance"), std::string::npos) << e;
}

/// The paper's course, default disturbances: the ICR path takes no longer
/// than the lambda rule (issue 13), its tracking within 15 % of the lambda
/// rule's (shape I excepted: README, the core's fit of the collinear modules'
/// ICR). Before the ICR path ended Align at the lambda rule's 4 deg (the
/// core's slow last degrees, with the body waiting): I 40.45 against 39.05 s,
/// Z 38.65/38.55, O 38.65/38.55, S 39.35/39.05. Shape T is not here: its
/// first Align (the core's wait leg from the start's non-concurrent lines)
/// still costs 0.5 s (README).
class IcrPathCourseTime : public testing::TestWithParam<htetro::Shape> {};

TEST_P(IcrPathCourseTime, IsNoLongerThanTheLambdaRules) {
  RunConfig cfg;
  ASSERT_TRUE(config_for_profile("default", &cfg));
  RunSummary s[2];
  for (int mode = 0; mode < 2; ++mode) {
    s[mode] = run_simulation(papers_course(cfg, GetParam(), mode), cfg.sim);
    ASSERT_TRUE(s[mode].completed) << "transient_mode " << mode;
  }
  EXPECT_LE(s[1].time, s[0].time);
  if (GetParam() != htetro::Shape::I) {
    EXPECT_LE(std::hypot(s[1].rms_track_x, s[1].rms_track_y),
              1.15 * std::hypot(s[0].rms_track_x, s[0].rms_track_y));
  }
}

INSTANTIATE_TEST_SUITE_P(AllButT, IcrPathCourseTime,
                         testing::Values(htetro::Shape::I, htetro::Shape::L, htetro::Shape::Z,
                                         htetro::Shape::O, htetro::Shape::S, htetro::Shape::J),
                         [](const testing::TestParamInfo<htetro::Shape>& i) {
                           return std::string(1, htetro::shape_letter(i.param));
                         });

/// Where the course's slip comes from (README, "Steering transients"): on
/// the paper's course in the default simulation, shape L, either rule, the
/// encoders' once-per-turn error (a module truly off the line it reads) is
/// most of the true module slip: with it off the slip RMS falls below a
/// quarter (measured: lambda 0.0045 -> 0.0007, ICR path 0.0051 -> 0.0005 m/s).
TEST(TransientMode, TheEncodersOncePerTurnErrorIsMostOfTheCourseSlip) {
  RunConfig cfg;
  ASSERT_TRUE(config_for_profile("default", &cfg));
  ASSERT_GT(cfg.sim.encoder.nonlinearity_amp, 0.0);
  for (double mode : {0.0, 1.0}) {
    RunOptions o;
    o.course = default_course();
    o.shape = htetro::Shape::L;
    o.params = cfg.robot;
    o.params.transient_mode = mode;
    o.tracker = cfg.tracker;
    const RunSummary with_error = run_simulation(o, cfg.sim);
    SimConfig exact = cfg.sim;
    exact.encoder.nonlinearity_amp = 0.0;
    const RunSummary without = run_simulation(o, exact);
    ASSERT_TRUE(with_error.completed && without.completed);
    EXPECT_LT(without.slip_rms, 0.25 * with_error.slip_rms) << "transient_mode " << mode;
  }
}

/// The slip energy (RunSummary::slip_energy) is the sum over the four modules
/// of slip^2 dt: on the 50 Hz ticks of a whole course it is 4 slip_rms^2
/// times the course time, to the one tick the RMS counts without a dt.
TEST(TransientMode, TheSlipEnergyIsTheModulesSlipSquaredOverTime) {
  RunConfig cfg;
  ASSERT_TRUE(config_for_profile("default", &cfg));
  const RunSummary s = run_simulation(papers_course(cfg, htetro::Shape::O, 0.0), cfg.sim);
  ASSERT_TRUE(s.completed);
  ASSERT_GT(s.slip_rms, 0.0);
  EXPECT_NEAR(s.slip_energy, 4.0 * s.slip_rms * s.slip_rms * s.time, 0.01 * s.slip_energy);
}

/// The ICR path on the paper's course, default disturbances: the steering
/// set that reaches the wheels (the supervisor's output: measured angle plus
/// the rate its wheels carry, SimRobot::on_tick) is concurrent within 1 mm on
/// every tick a module drives, every shape. Before the core planned within
/// the supervisor's slew limit the supervisor spread the core's steering
/// changes over several ticks and carried propulsion into ticks the core had
/// stopped it: 0.049 to 0.25 m on every shape.
class IcrPathCourse : public testing::TestWithParam<htetro::Shape> {};

TEST_P(IcrPathCourse, TheSetThatReachesTheWheelsIsConcurrent) {
  RunConfig cfg;
  ASSERT_TRUE(config_for_profile("default", &cfg));
  RunOptions o;
  o.course = default_course();
  o.shape = GetParam();
  o.params = cfg.robot;
  o.params.transient_mode = 1.0;
  o.tracker = cfg.tracker;
  const RunSummary s = run_simulation(o, cfg.sim);
  ASSERT_TRUE(s.completed);
  EXPECT_LE(s.residual_max_m, 1e-3);
}

INSTANTIATE_TEST_SUITE_P(AllShapes, IcrPathCourse,
                         testing::Values(htetro::Shape::I, htetro::Shape::L, htetro::Shape::Z,
                                         htetro::Shape::O, htetro::Shape::T, htetro::Shape::S,
                                         htetro::Shape::J),
                         [](const testing::TestParamInfo<htetro::Shape>& i) {
                           return std::string(1, htetro::shape_letter(i.param));
                         });

}  // namespace
}  // namespace htetro::host
