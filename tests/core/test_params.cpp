#include <gtest/gtest.h>

#include "test_support.hpp"

namespace {

// RobotParams and params_cast are generated from the parameter list
// (param_list.hpp); this size check tells when a field was added or removed
// (then update the count here and in the test below).
static_assert(sizeof(htetro::RobotParams<double>) == 17 * sizeof(double),
              "RobotParams changed: update the field count of these tests");

TEST(RobotParams, CastCopiesEveryField) {
  htetro::RobotParams<double> p;
  double* fields = reinterpret_cast<double*>(&p);
  for (int i = 0; i < 17; ++i) fields[i] = 1.5 + i;  // distinct, exact in float
  const auto f = htetro::params_cast<float>(p);
  const float* out = reinterpret_cast<const float*>(&f);
  for (int i = 0; i < 17; ++i) EXPECT_EQ(out[i], static_cast<float>(1.5 + i)) << "field " << i;
}

TEST(RobotParams, DefaultsAreConsistent) {
  const htetro::RobotParams<double> p;
  // Steering alone never saturates a wheel (docs/kinematics.md).
  EXPECT_LT(p.wheel_to_centre * p.steer_rate_max / p.wheel_radius, p.wheel_rate_max);
  // R_max resolves one encoder LSB at the I shape's outer module.
  EXPECT_LE(1.5 * p.block_side / p.radius_max, 2 * 3.14159265358979 / 4096 * 1.01);
  EXPECT_GT(p.steer_settle, 0.0);
  EXPECT_LT(p.steer_settle, p.parallel_tolerance);
}

}  // namespace
