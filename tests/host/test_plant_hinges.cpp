// The articulated plant: hinges as state, locked hinges rigid, a released
// hinge turned by its moving modules as the core's hinge-move kinematics
// command them (hinge_move.hpp), the anchor at rest, overlap detected.
#include <gtest/gtest.h>

#include <cmath>

#include "../support/tolerances.hpp"
#include "htetro/htetro.hpp"
#include "htetro_sim/plant.hpp"

using namespace htetro::host;
using htetro::Shape;

namespace {

constexpr double kDt = 0.001;

/// Drives hinge `k` of `plant` at omega_h for `seconds` with the core's
/// hinge-move command (steering already on target, as after the pre-steer).
void drive_hinge(Plant& plant, uint8_t k, double omega_h, double seconds) {
  const htetro::RobotParams<double> p = plant.params();
  const long steps = std::lround(seconds / kDt);
  for (long n = 0; n < steps; ++n) {
    double h[3] = {plant.hinge(0), plant.hinge(1), plant.hinge(2)};
    double beta[4];
    for (int i = 0; i < 4; ++i) beta[i] = plant.beta(i);
    const htetro::HingeMoveCommand<double> c = htetro::hinge_move_command(h, k, omega_h, beta, p);
    std::array<double, 4> l{}, r{};
    for (size_t i = 0; i < 4; ++i) {
      l[i] = c.left[i];
      r[i] = c.right[i];
    }
    plant.set_wheel_commands(l, r);
    plant.step(kDt);
  }
}

/// A plant in `shape` whose modules already point where the hinge move of
/// hinge k asks (the firmware steers them there before the hinge turns).
Plant presteered(Shape shape, uint8_t k) {
  MotorConfig instant;
  instant.time_constant = 0.0;
  instant.accel_max = 0.0;
  Plant plant(shape, htetro::RobotParams<double>(), instant);
  double h[3] = {plant.hinge(0), plant.hinge(1), plant.hinge(2)};
  double zero[4] = {0, 0, 0, 0};
  const htetro::HingeMoveCommand<double> c = htetro::hinge_move_command(h, k, 1.0, zero, plant.params());
  plant.reset(Pose2{0.3, -0.2, 0.4}, {c.beta_d[0], c.beta_d[1], c.beta_d[2], c.beta_d[3]});
  plant.set_locked_hinges(static_cast<uint8_t>(0x7 & ~(1u << k)));
  return plant;
}

}  // namespace

TEST(PlantHinges, NamedShapesStartAtTheirLatticeAngles) {
  const Plant t(Shape::T, htetro::RobotParams<double>(), MotorConfig{});
  EXPECT_NEAR(t.hinge(0), M_PI / 2, htetro_test::kDoubleRoundoff);
  EXPECT_NEAR(t.hinge(1), M_PI / 2, htetro_test::kDoubleRoundoff);
  EXPECT_NEAR(t.hinge(2), M_PI, htetro_test::kDoubleRoundoff);
}

TEST(PlantHinges, ReleasedHingeTurnsAboutItsPivotWithTheAnchorAtRest) {
  for (uint8_t k = 0; k < 3; ++k) {
    Plant plant = presteered(Shape::I, k);
    const Pose2 b2 = plant.block_pose(1);
    const htetro::Vec2<double> pivot = plant.hinge_point(static_cast<int>(k));
    const double omega = 0.4;  // [rad/s]
    drive_hinge(plant, k, omega, 1.0);
    EXPECT_NEAR(plant.hinge(static_cast<int>(k)), omega * 1.0, 2e-3) << "hinge " << int(k);
    const Pose2 b2_after = plant.block_pose(1);
    EXPECT_NEAR(b2_after.x, b2.x, 1e-4);  // the anchor stays (<= 0.1 mm)
    EXPECT_NEAR(b2_after.y, b2.y, 1e-4);
    EXPECT_NEAR(b2_after.theta, b2.theta, 1e-4);
    const htetro::Vec2<double> pivot_after = plant.hinge_point(static_cast<int>(k));
    EXPECT_NEAR(pivot_after.x, pivot.x, 1e-4);
    EXPECT_NEAR(pivot_after.y, pivot.y, 1e-4);
    for (int i = 0; i < 4; ++i) {  // kinematically consistent wheels: no scrubbing
      const htetro::Vec2<double> s = plant.module(i).slip;
      EXPECT_LT(std::hypot(s.x, s.y), 1e-3) << "hinge " << int(k) << " module " << i;
    }
    // The other hinges stayed locked at their angles.
    for (int j = 0; j < 3; ++j) {
      if (j != k) {
        EXPECT_NEAR(plant.hinge(j), 0.0, htetro_test::kDoubleAccumulated);
      }
    }
    EXPECT_EQ(plant.collision_steps(), 0u);
  }
}

TEST(PlantHinges, LockedHingesKeepTheBodyRigidWhateverTheWheels) {
  Plant plant = presteered(Shape::O, 1);
  plant.set_locked_hinges(0x7);
  drive_hinge(plant, 1, 0.4, 0.5);
  EXPECT_NEAR(plant.hinge(1), M_PI, htetro_test::kDoubleRoundoff);
}

TEST(PlantHinges, JammedHingeDoesNotTurn) {
  Plant plant = presteered(Shape::I, 1);
  plant.set_jammed_hinges(0x2);
  drive_hinge(plant, 1, 0.4, 0.5);
  EXPECT_NEAR(plant.hinge(1), 0.0, htetro_test::kDoubleAccumulated);
  // The wheels now fight the jam: the moving modules slip.
  EXPECT_GT(std::hypot(plant.module(2).slip.x, plant.module(2).slip.y), 0.01);
}

TEST(PlantHinges, FoldingPastTheOtherBlocksIsACollision) {
  // O is (0, 180, 0): turning hinge 2 further folds blocks 3-4 into block 1-2.
  Plant plant = presteered(Shape::O, 1);
  drive_hinge(plant, 1, 0.4, 0.5);  // +11 deg past 180
  EXPECT_GT(plant.collision_steps(), 0u);
}
