// Shape transformations end to end in the in-process simulator: the real
// firmware on the SITL board executes each hinge move of the core's plan
// (steer, release, turn, confirm by the limit switch, re-latch), the
// articulated plant turns the hinge. Every one of the 42 transitions, ideal
// and default disturbed.
#include <gtest/gtest.h>

#include <cmath>
#include <sstream>

#include "../support/all_shapes.hpp"
#include "htetro/htetro.hpp"
#include "htetro_host/runner.hpp"
#include "htetro_host/transformer.hpp"
#include "htetro_sim/sim_robot.hpp"

using namespace htetro::host;
using htetro::Shape;

namespace {

using htetro_test::kAllShapes;
constexpr double kAnchorDriftMax = 0.01;         // [m] (issue 9: block 2 moves <= 1 cm)
constexpr double kAnchorTurnMax = M_PI / 180.0;  // [rad] (<= 1 deg)

struct Outcome {
  TransformResult result;
  double drift = 0.0, turn = 0.0;
  uint32_t collisions = 0;
  uint8_t switches = 0, magnets = 0;
  Shape shape = Shape::O;
};

Outcome run(Shape from, Shape to, const SimConfig& sim) {
  SimRobot robot(from, htetro::RobotParams<double>(), sim, Pose2{1.0, 2.0, 0.3});
  const Pose2 b2 = robot.plant().block_pose(1);
  Outcome o;
  o.result = transform_robot(robot, from, to, nullptr);
  const Pose2 b2_after = robot.plant().block_pose(1);
  o.drift = std::hypot(b2_after.x - b2.x, b2_after.y - b2.y);
  o.turn = std::fabs(htetro::sm::wrap_pi(b2_after.theta - b2.theta));
  o.collisions = robot.plant().collision_steps();
  o.switches = robot.board().devices().switches_closed();
  o.magnets = robot.board().devices().magnets();
  o.shape = robot.firmware().lock().shape();
  return o;
}

}  // namespace

class Transformations : public ::testing::TestWithParam<bool> {};

TEST_P(Transformations, AllFortyTwoCompleteLatchedWithTheAnchorStill) {
  SimConfig sim = GetParam() ? SimConfig::ideal() : SimConfig::disturbed();
  for (Shape a : kAllShapes) {
    for (Shape b : kAllShapes) {
      if (a == b) continue;
      const std::string name = std::string(1, htetro::shape_letter(a)) + " -> " + htetro::shape_letter(b);
      const Outcome o = run(a, b, sim);
      ASSERT_TRUE(o.result.ok) << name << ": " << o.result.error;
      EXPECT_EQ(o.result.steps_done, o.result.plan.step_count) << name;
      const uint8_t target = htetro::lock_mask(htetro::hinge_angles_deg(b));
      EXPECT_EQ(o.switches & target, target) << name << ": every switch of the target confirms";
      EXPECT_EQ(o.magnets & target, target) << name << ": and its magnets hold";
      EXPECT_EQ(o.shape, b) << name;
      EXPECT_EQ(o.collisions, 0u) << name;
      EXPECT_LE(o.drift, kAnchorDriftMax) << name;
      EXPECT_LE(o.turn, kAnchorTurnMax) << name;
    }
  }
}

// Under the hardware-like profile (hinge play, traction loss, skid, geometry
// errors) every transition still completes and latches without overlap.
// Regression: the latch held a hinge wherever its switch closed (up to 1 deg
// off the lattice angle) and play then opened that switch mid-move
// (morphology), and the wheel-based estimate ran past the fixed 8 deg
// margin under traction loss (stall): 17 of 42 completed.
TEST(TransformationsHardware, AllFortyTwoCompleteUnderTheHardwareProfile) {
  bool ok = false;
  const SimConfig sim = profile_by_name("hardware", &ok);
  ASSERT_TRUE(ok);
  for (Shape a : kAllShapes) {
    for (Shape b : kAllShapes) {
      if (a == b) continue;
      const Outcome o = run(a, b, sim);
      const std::string name = std::string(1, htetro::shape_letter(a)) + " -> " + htetro::shape_letter(b);
      EXPECT_TRUE(o.result.ok) << name << ": " << o.result.error;
      EXPECT_EQ(o.collisions, 0u) << name;
      EXPECT_LE(o.drift, 0.02) << name;  // 2 cm: the plausible-hardware bound (ideal/default: 1 cm)
    }
  }
}

// A course that changes shape twice (become I for the corridor, O after it):
// it completes and the RMS bars of the course runs (test_course_runs.cpp:
// 0.015 m disturbed) hold between the transformations.
TEST(TransformationsOnACourse, TwoTransformationsAtWaypoints) {
  RunOptions o;
  Course c;
  c.waypoints = {{{0.0, 1.2, 0.0}},
                 {{0.5, 1.2, 0.0}, true, Shape::I},
                 {{0.8, 2.5, 0.0}},
                 {{0.3, 2.5, 0.0}, true, Shape::O},
                 {{0.0, 5.0, 0.0}}};
  o.course = c;
  o.shape = Shape::O;
  o.timeout = 150.0;
  SimConfig sim = SimConfig::disturbed();
  sim.seed = 1;
  const RunSummary s = run_simulation(o, sim);
  ASSERT_TRUE(s.completed) << s.transform_error;
  EXPECT_EQ(s.transformations, 2);
  EXPECT_EQ(s.final_shape, Shape::O);
  EXPECT_LT(s.rms_x, 0.015);
  EXPECT_LT(s.rms_y, 0.015);
  EXPECT_GT(s.transform_seconds, 5.0);  // two 180 deg moves
}

INSTANTIATE_TEST_SUITE_P(IdealAndDisturbed, Transformations, ::testing::Values(true, false),
                         [](const ::testing::TestParamInfo<bool>& i) {
                           return i.param ? "ideal" : "disturbed";
                         });
