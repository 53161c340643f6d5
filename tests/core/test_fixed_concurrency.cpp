// The fixed-point non-concurrency (htetro/fixed/fixed_concurrency.hpp)
// against the double reference normals_concurrency on random headings over
// every shape: concurrent headings (from a random ICR), the same with
// encoder-sized noise, nearly parallel ones, and arbitrary ones; random
// module subsets; the parallel tolerance at its default and over its whole
// range. The reference is fed exactly what the fixed code sees (the angles
// and the Q14 positions as their integers decode).
//
// Bar: within 1e-4 rad (one LSB of the telemetry's residual_rad) of the
// reference. A case outside it counts as a boundary case only when the two
// decide "at infinity" differently with the heading spread within 1e-6 rad
// of the tolerance, or when the case is ill-conditioned (an ICR next to a
// steering axis, or nearly parallel lines through collinear axes: the
// reference with its headings nudged by up to 5e-5 rad, 1/30 of an encoder
// count, spans the fixed result); boundary cases stay below 0.1 %.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "fixed_test_support.hpp"
#include "htetro/concurrency.hpp"
#include "htetro/fixed/fixed_concurrency.hpp"
#include "htetro/fixed/fixed_controller.hpp"
#include "test_support.hpp"

namespace {

using namespace htetro;
using htetro::fixed::Angle;

using htetro::fixed_test::angle_rad;
using htetro::fixed_test::kPi;

constexpr double kBar = 1e-4;    // [rad]
constexpr double kNudge = 5e-5;  // [rad]

Angle angle_of(double rad) {
  return fixed::angle_from_rad_q16(static_cast<int32_t>(std::lround(rad * 65536.0)));
}

TEST(FixedConcurrency, MatchesTheDoubleReferenceOnRandomHeadings) {
  htetro_test::Rng rng(20261215);
  const RobotParams<double> params;
  constexpr int kCases = 200000;
  long boundary = 0, ill = 0, at_infinity = 0, finite_icr = 0;
  double worst = 0.0;
  for (int n = 0; n < kCases; ++n) {
    const Shape shape = static_cast<Shape>(n % 7);
    const ShapeGeometry<double> g = shape_geometry<double>(shape, params.block_side);
    const fixed::FixedGeometry fg = fixed::fixed_geometry(g);
    ShapeGeometry<double> gd = g;  // positions as the fixed code decodes them
    for (uint8_t i = 0; i < kModuleCount; ++i) {
      gd.axis[i].x = fg.x[i] / 16384.0;
      gd.axis[i].y = fg.y[i] / 16384.0;
    }
    const double tol_rad = (n % 3 == 0) ? rng.uniform(0.001, 0.2) : 0.035;
    const Angle tol = angle_of(tol_rad);
    const double tol_d = angle_rad(tol);
    bool use[kModuleCount];
    int used = 0;
    for (uint8_t i = 0; i < kModuleCount; ++i) {
      use[i] = (n % 4 != 0) || rng.uniform(0.0, 1.0) < 0.7;
      used += use[i] ? 1 : 0;
    }
    const int kind = n % 5;
    const double qx = rng.uniform(-3.0, 3.0) * (kind == 1 ? 20.0 : 1.0);
    const double qy = rng.uniform(-3.0, 3.0) * (kind == 1 ? 20.0 : 1.0);
    const double common = rng.uniform(-kPi, kPi);
    Angle phi[kModuleCount];
    double phi_d[kModuleCount];
    for (uint8_t i = 0; i < kModuleCount; ++i) {
      // kind 0: concurrent at q; 1: a far ICR; 2: concurrent plus noise;
      // 3: nearly parallel; 4: arbitrary.
      double a = std::atan2(qx - gd.axis[i].x, -(qy - gd.axis[i].y));
      if (kind == 2) a += rng.uniform(-0.05, 0.05);
      if (kind == 3) a = common + rng.uniform(-0.1, 0.1) * rng.uniform(0.0, 1.0);
      if (kind == 4) a = rng.uniform(-kPi, kPi);
      if (rng.uniform(0.0, 1.0) < 0.3) a += kPi;  // reversed wheels: the same line
      phi[i] = angle_of(a);
      phi_d[i] = angle_rad(phi[i]);
    }
    const Concurrency<double> ref = normals_concurrency(gd, phi_d, use, tol_d);
    const double fx = angle_rad(fixed::residual_angle(fg.x, fg.y, phi, use, tol));
    const double diff = std::fabs(fx - ref.residual_rad);
    if (ref.at_infinity) {
      ++at_infinity;
    } else {
      ++finite_icr;
    }
    if (diff > kBar) {
      const double spread = heading_spread(phi_d, use);
      const bool near_tolerance = std::fabs(spread - tol_d) <= 1e-6;
      // Ill-conditioned: the reference itself, its headings nudged by up to
      // 5e-5 rad (1/30 of an AMT20x count: the headings are known no better),
      // spans the fixed result.
      double lo = ref.residual_rad, hi = ref.residual_rad;
      for (int trial = 0; trial < 64 && !near_tolerance; ++trial) {
        double nudged[kModuleCount];
        for (uint8_t i = 0; i < kModuleCount; ++i) nudged[i] = phi_d[i] + rng.uniform(-kNudge, kNudge);
        const double r = normals_concurrency(gd, nudged, use, tol_d).residual_rad;
        lo = std::min(lo, r);
        hi = std::max(hi, r);
      }
      const bool ill_conditioned = fx >= lo - kBar && fx <= hi + kBar;
      if (ill_conditioned && !near_tolerance) ++ill;
      ASSERT_TRUE(near_tolerance || ill_conditioned)
          << "case " << n << " shape " << shape_letter(shape) << " kind " << kind << " used " << used
          << ": fixed " << fx << " rad, reference " << ref.residual_rad << " rad (at infinity "
          << ref.at_infinity << ", spread " << spread << ", tolerance " << tol_d << "; nudged reference "
          << lo << " .. " << hi << ") phi " << phi[0] << " " << phi[1] << " " << phi[2] << " " << phi[3]
          << " use " << use[0] << use[1] << use[2] << use[3] << " tol " << tol;
      ++boundary;
      continue;
    }
    worst = std::max(worst, diff);
  }
  std::printf(
      "fixed vs double residual: %d cases (%ld at infinity, %ld with an ICR); worst %.3g rad; "
      "boundary cases %ld (%ld of them ill-conditioned)\n",
      kCases, at_infinity, finite_icr, worst, boundary, ill);
  EXPECT_GE(at_infinity, 10000);
  EXPECT_GE(finite_icr, 100000);
  EXPECT_LE(boundary * 1000, kCases);
}

TEST(FixedConcurrency, ConcurrentHeadingsHaveNoResidualAndParallelOnesMeasureTheirSpread) {
  const RobotParams<double> params;
  const ShapeGeometry<double> g = shape_geometry<double>(Shape::T, params.block_side);
  const fixed::FixedGeometry fg = fixed::fixed_geometry(g);
  const bool all[kModuleCount] = {true, true, true, true};
  Angle phi[kModuleCount];
  // About a point 1 m ahead of the origin: every normal passes through it.
  for (uint8_t i = 0; i < kModuleCount; ++i) {
    phi[i] = angle_of(std::atan2(1.0 - fg.x[i] / 16384.0, fg.y[i] / 16384.0));
  }
  EXPECT_LT(angle_rad(fixed::residual_angle(fg.x, fg.y, phi, all, angle_of(0.035))), 1e-4);
  // Parallel within the tolerance: measured against the mean line, here
  // headings 0, 0, 0.01, -0.01 (and one reversed: the same line).
  const double p[kModuleCount] = {0.0, kPi, 0.01, -0.01};
  for (uint8_t i = 0; i < kModuleCount; ++i) phi[i] = angle_of(p[i]);
  EXPECT_NEAR(angle_rad(fixed::residual_angle(fg.x, fg.y, phi, all, angle_of(0.035))), 0.01, 1e-4);
  // One line alone is concurrent with itself.
  const bool one[kModuleCount] = {false, false, true, false};
  EXPECT_LT(angle_rad(fixed::residual_angle(fg.x, fg.y, phi, one, angle_of(0.035))), 1e-6);
}

}  // namespace
