// The core's contract for any caller: non-finite and extreme inputs never
// produce a non-finite command. Every core function is fed NaN, +-inf, huge
// and tiny values (float and double), alone and mixed with sane values.
#include <gtest/gtest.h>

#include <cmath>
#include <htetro/htetro.hpp>
#include <limits>
#include <vector>

#include "../support/tolerances.hpp"
#include "test_support.hpp"

namespace {

using namespace htetro;

template <typename T>
std::vector<T> nasty() {
  const T inf = std::numeric_limits<T>::infinity();
  return {std::numeric_limits<T>::quiet_NaN(),
          inf,
          -inf,
          std::numeric_limits<T>::max(),
          -std::numeric_limits<T>::max(),
          static_cast<T>(1e30),
          static_cast<T>(-1e30),
          static_cast<T>(1e-30),
          static_cast<T>(0),
          static_cast<T>(0.3),
          static_cast<T>(-2)};
}

template <typename T>
bool finite(T x) {
  return std::isfinite(static_cast<double>(x));
}

template <typename T>
class NonFinite : public ::testing::Test {};
using Scalars = ::testing::Types<float, double>;
TYPED_TEST_SUITE(NonFinite, Scalars);

TYPED_TEST(NonFinite, ClampAlwaysReturnsAValueInItsRange) {
  using T = TypeParam;
  for (T x : nasty<T>()) {
    const T c = sm::clamp(x, static_cast<T>(-2), static_cast<T>(3));
    EXPECT_TRUE(c >= static_cast<T>(-2) && c <= static_cast<T>(3)) << x << " -> " << c;
    const T p = sm::clamp(x, static_cast<T>(1), static_cast<T>(3));
    EXPECT_TRUE(p >= static_cast<T>(1) && p <= static_cast<T>(3)) << x << " -> " << p;
  }
  // NaN goes to zero when zero is in range: a NaN rate request means "stop".
  EXPECT_EQ(sm::clamp(std::numeric_limits<T>::quiet_NaN(), static_cast<T>(-5), static_cast<T>(5)),
            static_cast<T>(0));
}

TYPED_TEST(NonFinite, HypotDoesNotOverflowAndMatchesTheTrueLength) {
  using T = TypeParam;
  const T big = std::numeric_limits<T>::max() / static_cast<T>(4);
  EXPECT_NEAR(static_cast<double>(sm::hypot(big, big)) / (static_cast<double>(big) * std::sqrt(2.0)), 1.0,
              htetro_test::kFloatRoundoff);
  EXPECT_NEAR(static_cast<double>(sm::hypot(static_cast<T>(3), static_cast<T>(-4))), 5.0,
              htetro_test::kFloatRoundoff);
  EXPECT_EQ(sm::hypot(static_cast<T>(0), static_cast<T>(0)), static_cast<T>(0));
  const T tiny = std::numeric_limits<T>::min();
  EXPECT_GT(sm::hypot(tiny, tiny), static_cast<T>(0));
  EXPECT_FALSE(finite(sm::hypot(std::numeric_limits<T>::infinity(), static_cast<T>(1))));
}

TYPED_TEST(NonFinite, ModuleTargetIsFiniteAndHoldsOnBadInput) {
  using T = TypeParam;
  const ShapeGeometry<T> g = shape_geometry<T>(Shape::T, static_cast<T>(0.25));
  for (T a : nasty<T>()) {
    for (T b : nasty<T>()) {
      for (T beta_now : {static_cast<T>(0.2), std::numeric_limits<T>::quiet_NaN()}) {
        for (T eps : {static_cast<T>(0), static_cast<T>(1e-4)}) {
          const BodyTwist<T> twists[3] = {
              {a, b, static_cast<T>(0.1)}, {static_cast<T>(0.1), a, b}, {a, a, b}};
          for (const BodyTwist<T>& t : twists) {
            for (uint8_t i = 0; i < kModuleCount; ++i) {
              const ModuleTarget<T> m = module_target(t, g.axis[i], g.alpha[i], beta_now, eps);
              ASSERT_TRUE(finite(m.beta_d) && finite(m.speed) && finite(m.dir.x) && finite(m.dir.y))
                  << "twist " << t.vx << ' ' << t.vy << ' ' << t.omega << " beta " << beta_now << " eps "
                  << eps;
              const double len = std::hypot(static_cast<double>(m.dir.x), static_cast<double>(m.dir.y));
              EXPECT_NEAR(len, 1.0, 1e-5);
              const bool sane = finite(t.vx) && finite(t.vy) && finite(t.omega);
              if (!sane) {
                EXPECT_FALSE(m.moving);
              }
              if (!m.moving) {
                EXPECT_EQ(m.speed, static_cast<T>(0));
              }
            }
          }
        }
      }
    }
  }
}

TYPED_TEST(NonFinite, ModuleAtTheIcrWithZeroEpsilonHoldsItsAngle) {
  using T = TypeParam;
  const ShapeGeometry<T> g = shape_geometry<T>(Shape::O, static_cast<T>(0.25));
  const BodyTwist<T> about_module_0 = twist_from_icr_point(g.axis[0], static_cast<T>(0.5));
  const ModuleTarget<T> m =
      module_target(about_module_0, g.axis[0], g.alpha[0], static_cast<T>(0.3), static_cast<T>(0));
  EXPECT_FALSE(m.moving);
  EXPECT_TRUE(finite(m.dir.x) && finite(m.dir.y));
  EXPECT_NEAR(static_cast<double>(m.beta_d), 0.3, htetro_test::kFloatRoundoff);
}

TYPED_TEST(NonFinite, ForwardKinematicsNeverReportsANonFiniteTwist) {
  using T = TypeParam;
  const ShapeGeometry<T> g = shape_geometry<T>(Shape::L, static_cast<T>(0.25));
  for (T x : nasty<T>()) {
    for (size_t slot = 0; slot < 8; ++slot) {
      T phi[kModuleCount] = {static_cast<T>(0.1), static_cast<T>(0.2), static_cast<T>(0.3),
                             static_cast<T>(0.4)};
      T v[kModuleCount] = {static_cast<T>(0.1), static_cast<T>(0.1), static_cast<T>(0.1),
                           static_cast<T>(0.1)};
      (slot < 4 ? phi[slot] : v[slot - 4]) = x;
      BodyTwist<T> out{static_cast<T>(7), static_cast<T>(7), static_cast<T>(7)};
      const bool ok = forward_kinematics(g, phi, v, &out);
      EXPECT_TRUE(finite(out.vx) && finite(out.vy) && finite(out.omega)) << x << " in slot " << slot;
      if (!ok) {
        EXPECT_TRUE(out.vx == 0 && out.vy == 0 && out.omega == 0);
      }
    }
  }
}

TYPED_TEST(NonFinite, WheelRatesStayFiniteAndWithinTheLimit) {
  using T = TypeParam;
  const RobotParams<T> p{};
  for (T x : nasty<T>()) {
    for (size_t slot = 0; slot < 9; ++slot) {
      T v[kModuleCount] = {static_cast<T>(0.1), static_cast<T>(-0.1), static_cast<T>(0.2), static_cast<T>(0)};
      T bd[kModuleCount] = {static_cast<T>(0.5), static_cast<T>(0), static_cast<T>(-0.5), static_cast<T>(0)};
      T omega = static_cast<T>(0.2);
      if (slot < 4)
        v[slot] = x;
      else if (slot < 8)
        bd[slot - 4] = x;
      else
        omega = x;
      const WheelRates<T> w = constrained_wheel_rates(v, bd, omega, p);
      EXPECT_TRUE(finite(w.propulsion_scale) && w.propulsion_scale >= 0 && w.propulsion_scale <= 1) << x;
      for (uint8_t i = 0; i < kModuleCount; ++i) {
        ASSERT_TRUE(finite(w.left[i]) && finite(w.right[i])) << x << " in slot " << slot;
        EXPECT_LE(std::fabs(static_cast<double>(w.left[i])), static_cast<double>(p.wheel_rate_max));
        EXPECT_LE(std::fabs(static_cast<double>(w.right[i])), static_cast<double>(p.wheel_rate_max));
      }
    }
  }
}

TYPED_TEST(NonFinite, ConcurrencyIsFiniteOrAtInfinity) {
  using T = TypeParam;
  const ShapeGeometry<T> g = shape_geometry<T>(Shape::S, static_cast<T>(0.25));
  const bool use[kModuleCount] = {true, true, true, true};
  for (T x : nasty<T>()) {
    for (uint8_t slot = 0; slot < kModuleCount; ++slot) {
      T phi[kModuleCount] = {static_cast<T>(0.1), static_cast<T>(0.7), static_cast<T>(-0.4),
                             static_cast<T>(1.0)};
      phi[slot] = x;
      const Concurrency<T> c = normals_concurrency(g, phi, use);
      EXPECT_TRUE(finite(c.residual_m) && finite(c.residual_rad)) << x;
      if (!c.at_infinity) {
        EXPECT_TRUE(finite(c.icr.x) && finite(c.icr.y)) << x;
      }
      if (!finite(x)) {
        EXPECT_TRUE(c.at_infinity || !finite(c.residual_m)) << x;
      }
    }
  }
}

TYPED_TEST(NonFinite, FourExactlyParallelHeadingsAreParallel) {
  using T = TypeParam;
  htetro_test::Rng rng(11);
  const bool use[kModuleCount] = {true, true, true, true};
  int bad = 0;
  for (htetro::Shape s : htetro_test::kAllShapes) {
    const ShapeGeometry<T> g = shape_geometry<T>(s, static_cast<T>(0.25));
    for (int k = 0; k < 2000; ++k) {
      const T h = static_cast<T>(rng.uniform(-M_PI, M_PI));
      const T phi[kModuleCount] = {h, h, h, h};
      const Concurrency<T> c = normals_concurrency(g, phi, use);
      if (!c.at_infinity) ++bad;
    }
  }
  EXPECT_EQ(bad, 0);
}

TYPED_TEST(NonFinite, IcrLocatorGivesAFiniteTwist) {
  using T = TypeParam;
  const RobotParams<T> p{};
  for (T a : nasty<T>()) {
    for (T b : nasty<T>()) {
      const IcrCommand<T> c = locate_icr_from_error(Vec2<T>{a, b}, b, p.k_theta, static_cast<T>(0.2), p);
      EXPECT_TRUE(finite(c.twist.vx) && finite(c.twist.vy) && finite(c.twist.omega)) << a << ' ' << b;
      const IcrCommand<T> d = locate_icr(Vec2<T>{a, static_cast<T>(0.1)}, b, p);
      EXPECT_TRUE(finite(d.twist.vx) && finite(d.twist.vy) && finite(d.twist.omega)) << a << ' ' << b;
    }
  }
}

TYPED_TEST(NonFinite, PidOutputStaysFiniteAfterANonFiniteError) {
  using T = TypeParam;
  const PidGains<T> g{static_cast<T>(1), static_cast<T>(0.5), static_cast<T>(0), static_cast<T>(1)};
  Pid<T> pid;
  for (T x : nasty<T>()) {
    pid.step(x, static_cast<T>(0.02), g);
    EXPECT_TRUE(finite(pid.integral())) << x;
  }
}

}  // namespace
