// The fixed-point tick (htetro/fixed/fixed_controller.hpp) against the
// double reference ModuleController<double> on random cases: every shape,
// every transient mode, short sequences so the PID, mode and reference
// memory are exercised. The reference is fed exactly the values the fixed
// tick sees (angles, twist, dt and parameters as their integers decode).
//
// Bars (issue 12): steering (targets and this tick's steps) within 0.05 deg,
// wheel rates within 0.1 % of full scale (wheel_rate_max). A case where the
// two take different branches (mode, reference module, forward/reverse,
// settle) only counts as a boundary case if the reference itself, with its
// inputs moved by at most 2e-5 (rad or m/s), agrees with the fixed result;
// boundary cases must stay below 0.1 % of the ticks and every other tick
// must meet the bars.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>

#include "fixed_test_support.hpp"
#include "htetro/fixed/fixed_controller.hpp"
#include "test_support.hpp"

namespace {

using namespace htetro;
using htetro::fixed::Angle;

using htetro::fixed_test::angle_rad;
using htetro::fixed_test::kPi;
using htetro::fixed_test::kSteerTol;
using htetro::fixed_test::q16;
using htetro::fixed_test::wrap;

/// The parameters as the fixed tick decodes them, in double.
RobotParams<double> decoded_params(const RobotParams<double>& p, const fixed::FixedParams& f) {
  RobotParams<double> d = p;
  d.wheel_radius = 1.0 / q16(f.inv_wheel_radius);
  d.wheel_to_centre = q16(f.k_steer) * d.wheel_radius;
  d.wheel_rate_max = q16(f.wheel_rate_max);
  d.steer_rate_max = q16(f.steer_rate_max);
  d.steer_kp = q16(f.kp);
  d.steer_ki = q16(f.ki);
  d.steer_kd = q16(f.kd);
  d.steer_integral_max = angle_rad(f.integral_max);
  d.steer_settle = angle_rad(f.steer_settle);
  d.parallel_tolerance = angle_rad(f.parallel_tolerance);
  d.speed_epsilon = static_cast<double>(f.speed_epsilon_q24) / 16777216.0;
  return d;
}

struct Diff {
  double steer = 0.0;  ///< worst steering difference [rad]
  double wheel = 0.0;  ///< worst wheel-rate difference [rad/s]
  bool same_branch = true;
};

Diff compare(const ModuleCommand<double>& r, const fixed::FixedCommand& f, double dt) {
  Diff d;
  d.same_branch = r.transient.mode == f.mode;
  for (uint8_t i = 0; i < kModuleCount; ++i) {
    d.same_branch = d.same_branch && r.target[i].moving == f.moving[i];
    if (r.target[i].moving) {
      d.steer = std::max(d.steer, std::fabs(wrap(r.target[i].beta_d - angle_rad(f.beta_d[i]))));
    }
    d.steer = std::max(d.steer, std::fabs(r.transient.beta_dot[i] * dt - angle_rad(f.delta[i])));
    d.wheel = std::max(d.wheel, std::fabs(r.wheels.left[i] - q16(f.left[i])));
    d.wheel = std::max(d.wheel, std::fabs(r.wheels.right[i] - q16(f.right[i])));
  }
  return d;
}

bool within(const Diff& d, double wheel_tol) {
  return d.steer <= kSteerTol && d.wheel <= wheel_tol;
}

struct Case {
  Shape shape;
  fixed::FixedTwist twist;
  Angle beta[kModuleCount];
};

class Generator {
 public:
  explicit Generator(uint64_t seed) : rng_(seed) {}
  double u(double lo, double hi) { return rng_.uniform(lo, hi); }
  Angle angle(double rad) {
    return fixed::angle_from_rad_q16(static_cast<int32_t>(std::lround(rad * 65536.0)));
  }
  int32_t q(double x) { return static_cast<int32_t>(std::lround(x * 65536.0)); }

  Case next() {
    Case c;
    c.shape = static_cast<Shape>(static_cast<int>(u(0, 7)) % 7);
    const int kind = static_cast<int>(u(0, 10));
    double vx = u(-0.6, 0.6), vy = u(-0.6, 0.6), w = u(-1.5, 1.5);
    if (kind == 0) w = 0.0;            // translation: parallel targets
    if (kind == 1) vx = vy = 0.0;      // rotation in place
    if (kind == 2) vx = vy = w = 0.0;  // idle
    if (kind == 3) {
      vx *= 1e-3;
      vy *= 1e-3;
      w *= 1e-3;
    }  // around speed_epsilon
    c.twist = {q(vx), q(vy), q(w)};
    const int beta_kind = static_cast<int>(u(0, 4));
    const double common = u(-kPi, kPi);
    for (uint8_t i = 0; i < kModuleCount; ++i) {
      double b = u(-kPi, kPi);
      if (beta_kind == 0) b = common + u(-0.01, 0.01);  // parallel now
      if (beta_kind == 1) b = common + u(-0.3, 0.3);
      c.beta[i] = angle(b);
    }
    return c;
  }

 private:
  htetro_test::Rng rng_;
};

TEST(FixedController, MatchesTheDoubleReferenceOnRandomCasesInEveryMode) {
  Generator gen(20261215);
  const RobotParams<double> base;
  constexpr int kCases = 40000;
  constexpr int kTicksPerCase = 4;  // 160,000 ticks
  long ticks = 0, boundary = 0;
  long per_mode[5] = {0, 0, 0, 0, 0};
  double worst_steer = 0.0, worst_wheel = 0.0;
  for (int n = 0; n < kCases; ++n) {
    Case c = gen.next();
    RobotParams<double> p = base;
    if (n % 5 == 4) {  // the integral and derivative terms too
      p.steer_ki = gen.u(0.0, 3.0);
      p.steer_kd = gen.u(0.0, 0.05);
    }
    if (n % 11 == 10) p.steer_kp = gen.u(0.0, 50.0);  // the parameter's whole range
    const fixed::FixedParams fp = fixed::fixed_params(p);
    const RobotParams<double> rp = decoded_params(p, fp);
    ModuleController<double> ref;
    ref.set_params(rp);
    ref.set_shape(c.shape);
    ref.set_measure_concurrency(false);
    fixed::FixedController fx;
    fx.set_params(fp);
    fx.set_geometry(fixed::fixed_geometry(ref.geometry()));
    ASSERT_EQ(fx.geometry().alpha[1], 0);
    // 0.02 s, 0.04 s (two ticks) or 0.1 s (the firmware's five-tick cap)
    const int32_t dt_q16 = (n % 13 == 12) ? 6554 : ((n % 7 == 6) ? 2621 : 1311);
    const double dt = q16(dt_q16);
    const double wheel_tol = 1e-3 * rp.wheel_rate_max;
    const BodyTwist<double> twist = {q16(c.twist.vx), q16(c.twist.vy), q16(c.twist.omega)};
    for (int k = 0; k < kTicksPerCase; ++k) {
      double beta[kModuleCount];
      for (uint8_t i = 0; i < kModuleCount; ++i) beta[i] = angle_rad(c.beta[i]);
      const ModuleController<double> ref_before = ref;
      const fixed::FixedController fx_before = fx;
      const ModuleCommand<double> r = ref.step(twist, beta, dt);
      fixed::FixedCommand f;
      fx.step(c.twist, c.beta, dt_q16, &f);
      ++ticks;
      ++per_mode[static_cast<int>(r.transient.mode)];
      const Diff d = compare(r, f, dt);
      if (!d.same_branch || !within(d, wheel_tol)) {
        // A boundary case? The reference with its inputs nudged.
        bool explained = false;
        for (int trial = 0; trial < 64 && !explained; ++trial) {
          ModuleController<double> again = ref_before;
          double b2[kModuleCount];
          for (uint8_t i = 0; i < kModuleCount; ++i) b2[i] = beta[i] + gen.u(-2e-5, 2e-5);
          const BodyTwist<double> t2 = {twist.vx + gen.u(-2e-5, 2e-5), twist.vy + gen.u(-2e-5, 2e-5),
                                        twist.omega + gen.u(-2e-5, 2e-5)};
          const Diff d2 = compare(again.step(t2, b2, dt), f, dt);
          explained = d2.same_branch && within(d2, wheel_tol);
        }
        if (!explained && std::getenv("FIXED_DEBUG")) {
          for (uint8_t i = 0; i < kModuleCount; ++i) {
            std::printf(
                "m%d use %d/%d beta %.5f betad %.5f/%.5f err %.5f/%.5f step %.5f/%.5f L %.4f/%.4f R "
                "%.4f/%.4f\n",
                i, r.target[i].moving, f.moving[i], beta[i], r.target[i].beta_d, angle_rad(f.beta_d[i]),
                r.transient.beta_error[i], angle_rad(f.beta_error[i]), r.transient.beta_dot[i] * dt,
                angle_rad(f.delta[i]), r.wheels.left[i], q16(f.left[i]), r.wheels.right[i], q16(f.right[i]));
          }
          std::printf("ref %d/%d progress %.5f\n", r.transient.reference, f.reference, r.transient.progress);
        }
        ASSERT_TRUE(explained) << "case " << n << " tick " << k << " shape " << shape_letter(c.shape)
                               << " mode ref " << int(r.transient.mode) << " fixed " << int(f.mode)
                               << ": steering diff " << d.steer * 180.0 / kPi << " deg, wheel diff "
                               << d.wheel << " rad/s";
        ++boundary;
        // Both continue from the reference's state and the same angles.
        fx = fx_before;
        fx.reset();
        ref = ref_before;
        ref.reset();
        break;
      }
      worst_steer = std::max(worst_steer, d.steer);
      worst_wheel = std::max(worst_wheel, d.wheel);
      // Next tick from the reference's commanded steering (both see the same angles).
      for (uint8_t i = 0; i < kModuleCount; ++i) {
        c.beta[i] = fixed::angle_add(c.beta[i], gen.angle(r.transient.beta_dot[i] * dt));
      }
    }
  }
  std::printf(
      "fixed vs double: %ld ticks (idle %ld, parallel %ld, lambda_tan %ld, lambda_cot %ld, proportional "
      "%ld); "
      "worst steering %.6f deg, worst wheel %.6f rad/s (%.4f %% of full scale); boundary cases %ld\n",
      ticks, per_mode[0], per_mode[1], per_mode[2], per_mode[3], per_mode[4], worst_steer * 180.0 / kPi,
      worst_wheel, 100.0 * worst_wheel / base.wheel_rate_max, boundary);
  EXPECT_GE(ticks, 100000);
  for (int m = 0; m < 5; ++m) EXPECT_GE(per_mode[m], 200) << "mode " << m << " barely exercised";
  EXPECT_LE(boundary * 1000, ticks) << "more than 0.1 % boundary cases";
}

TEST(FixedMath, SinCosAndAtan2AgreeWithLibm) {
  htetro_test::Rng rng(7);
  double worst_sc = 0.0, worst_at = 0.0;
  for (int n = 0; n < 200000; ++n) {
    const Angle a = static_cast<Angle>(static_cast<uint32_t>(rng.uniform(0.0, 4294967296.0)));
    int32_t s, c;
    fixed::sincos(a, &s, &c);
    worst_sc = std::max(worst_sc, std::fabs(s / 1073741824.0 - std::sin(angle_rad(a))));
    worst_sc = std::max(worst_sc, std::fabs(c / 1073741824.0 - std::cos(angle_rad(a))));
    const double mag = std::pow(10.0, rng.uniform(-3.0, 9.0));
    const double y = rng.uniform(-1.0, 1.0) * mag, x = rng.uniform(-1.0, 1.0) * mag;
    const int32_t yi = static_cast<int32_t>(std::max(-2.1e9, std::min(2.1e9, y)));
    const int32_t xi = static_cast<int32_t>(std::max(-2.1e9, std::min(2.1e9, x)));
    if (xi == 0 && yi == 0) continue;
    worst_at = std::max(worst_at, std::fabs(wrap(angle_rad(fixed::atan2(yi, xi)) - std::atan2(yi, xi))));
  }
  std::printf("sincos worst %.3g, atan2 worst %.3g rad\n", worst_sc, worst_at);
  EXPECT_LT(worst_sc, 5e-6);
  EXPECT_LT(worst_at, 3e-6);
  EXPECT_EQ(fixed::atan2(0, 0), 0);
  EXPECT_EQ(fixed::atan2(0, 5), 0);
  EXPECT_EQ(fixed::atan2(5, 0), fixed::kAngleQuarter);
  EXPECT_EQ(fixed::atan2(0, -5), fixed::kInt32Min);  // pi == -pi
}

// The 16 x 16 partial-product multiply against 64-bit arithmetic.
TEST(FixedMath, MultipliesEqualSixtyFourBitArithmetic) {
  htetro_test::Rng rng(11);
  for (int n = 0; n < 500000; ++n) {
    const int32_t a = static_cast<int32_t>(static_cast<uint32_t>(rng.uniform(0.0, 4294967296.0)));
    const int32_t b = static_cast<int32_t>(static_cast<uint32_t>(rng.uniform(0.0, 4294967296.0))) >> (n % 16);
    const int64_t p = static_cast<int64_t>(a) * b;
    const uint64_t up = static_cast<uint64_t>(p < 0 ? -p : p);
    uint32_t hi, lo;
    fixed::umul32(fixed::magnitude(a), fixed::magnitude(b), &hi, &lo);
    ASSERT_EQ((static_cast<uint64_t>(hi) << 32) | lo, up) << a << " * " << b;
    const int64_t q32 = p / 4294967296LL;  // toward zero
    ASSERT_EQ(fixed::mul_shift<32>(a, b), q32);
    const int64_t q30 = p / 1073741824LL;
    if (q30 >= -2147483647LL && q30 <= 2147483647LL) {
      ASSERT_EQ(fixed::mul_shift<30>(a, b), q30) << a << " * " << b;
      ASSERT_EQ(fixed::mul_shift_sat<30>(a, b), q30);
    } else {
      ASSERT_EQ(fixed::mul_shift_sat<30>(a, b), q30 > 0 ? 2147483647 : -2147483647);
    }
    const uint32_t c = static_cast<uint32_t>(rng.uniform(0.0, 4294967296.0)),
                   d = static_cast<uint32_t>(rng.uniform(0.0, 4294967296.0));
    ASSERT_EQ(fixed::product_less(fixed::magnitude(a), fixed::magnitude(b), c, d),
              static_cast<unsigned __int128>(fixed::magnitude(a)) * fixed::magnitude(b) <
                  static_cast<unsigned __int128>(c) * d);
  }
}

// The inline multiplies and helpers of the tick against 64-bit arithmetic
// (on the host; tests/avr hashes the same functions on the AVR, where they
// are inline asm, against this build).
TEST(FixedMath, FastMultipliesAndByteShiftsEqualPlainArithmetic) {
  htetro_test::Rng rng(13);
  for (int n = 0; n < 500000; ++n) {
    const int32_t a = static_cast<int32_t>(static_cast<uint32_t>(rng.uniform(0.0, 4294967296.0))) >> (n % 31);
    const int32_t b =
        static_cast<int32_t>(static_cast<uint32_t>(rng.uniform(0.0, 4294967296.0))) >> ((n / 31) % 31);
    const int16_t h = static_cast<int16_t>(b);
    const int64_t p = static_cast<int64_t>(a) * h;
    ASSERT_EQ(fixed::mul_s16<16>(a, h), static_cast<int32_t>(p >> 16)) << a << " * " << h;  // floor
    ASSERT_EQ(fixed::mul_s16<15>(a >> 1, h), static_cast<int32_t>((static_cast<int64_t>(a >> 1) * h) >> 15));
    ASSERT_EQ(fixed::mul_s16<14>(a >> 2, h), static_cast<int32_t>((static_cast<int64_t>(a >> 2) * h) >> 14));
    ASSERT_EQ(fixed::mul_s32<32>(a, b), fixed::mul_shift<32>(a, b));
    ASSERT_EQ(fixed::mul_s32<16>(a >> 16, b), fixed::mul_shift<16>(a >> 16, b));
    if (std::llabs((static_cast<int64_t>(a) * b) >> 30) < 2147483647LL) {
      ASSERT_EQ(fixed::mul_s32<30>(a, b), fixed::mul_shift<30>(a, b));
    }
    const int64_t sum = static_cast<int64_t>(a) + b;
    ASSERT_EQ(fixed::sat_add32(a, b),
              sum > 2147483647LL ? 2147483647 : (sum < -2147483647LL ? -2147483647 : sum));
    const uint32_t u = static_cast<uint32_t>(a);
    ASSERT_EQ(fixed::bits16<0>(u), static_cast<uint16_t>(u));
    ASSERT_EQ(fixed::bits16<6>(u), static_cast<uint16_t>(u >> 6));
    ASSERT_EQ(fixed::bits16<12>(u), static_cast<uint16_t>(u >> 12));
    ASSERT_EQ(fixed::bits16<22>(u), static_cast<uint16_t>(u >> 22));
    ASSERT_EQ(fixed::bits16<30>(u), static_cast<uint16_t>(u >> 30));
  }
  EXPECT_EQ(fixed::q15(fixed::kQ30One), 32767);
  EXPECT_EQ(fixed::q15(-fixed::kQ30One), -32768);
  EXPECT_EQ(fixed::q15(fixed::kQ30One / 2), 16384);
}

// atan2_unit: the angle of atan2 and a unit vector at that angle.
TEST(FixedMath, Atan2UnitGivesTheAngleAndItsUnitVector) {
  htetro_test::Rng rng(17);
  double worst = 0.0;
  for (int n = 0; n < 200000; ++n) {
    const double mag = std::pow(10.0, rng.uniform(-3.0, 9.0));
    const int32_t y = static_cast<int32_t>(std::max(-2.1e9, std::min(2.1e9, rng.uniform(-1.0, 1.0) * mag)));
    const int32_t x = static_cast<int32_t>(std::max(-2.1e9, std::min(2.1e9, rng.uniform(-1.0, 1.0) * mag)));
    if (x == 0 && y == 0) continue;
    int32_t c, s;
    const Angle a = fixed::atan2_unit(y, x, &c, &s);
    ASSERT_EQ(a, fixed::atan2(y, x));
    const double t = std::atan2(static_cast<double>(y), static_cast<double>(x));
    worst = std::max(worst, std::fabs(c / 1073741824.0 - std::cos(t)));
    worst = std::max(worst, std::fabs(s / 1073741824.0 - std::sin(t)));
  }
  std::printf("atan2_unit worst component %.3g\n", worst);
  EXPECT_LT(worst, 5e-6);
}

// The boundary's power-of-two scaling by exponent bits equals the float
// multiply bit for bit, on every kind of float (zero, denormal, normal,
// huge, infinite, NaN).
TEST(FixedConversions, ScalePow2EqualsTheFloatMultiply) {
  uint32_t x = 7;
  auto same = [](float a, float b) {
    return std::memcmp(&a, &b, sizeof a) == 0 || (std::isnan(a) && std::isnan(b));
  };
  for (int n = 0; n < 2000000; ++n) {
    x ^= x << 13;
    x ^= x >> 17;
    x ^= x << 5;
    float f;
    std::memcpy(&f, &x, sizeof f);
    ASSERT_TRUE(same(fixed::scale_pow2<16>(f), f * 65536.0f)) << f;
    ASSERT_TRUE(same(fixed::scale_pow2<-16>(f), f * (1.0f / 65536.0f))) << f;
    ASSERT_TRUE(same(fixed::scale_pow2<-30>(f), f * (1.0f / 1073741824.0f))) << f;
  }
  EXPECT_EQ(fixed::to_q16(0.5f), 32768);
  EXPECT_EQ(fixed::to_q16(-1.25f), -81920);
  EXPECT_EQ(fixed::from_q16(-98304), -1.5f);
  EXPECT_EQ(fixed::from_q16(0), 0.0f);
}

// The boundary's float -> Q16 in integers: x 2^16 (exact in double) rounded
// half away from zero, on random bit patterns of every exponent, the
// saturation beyond 2^15 and the ties; Q16 -> float equals the float
// conversion and division bit for bit.
TEST(FixedConversions, Q16FromFloatBitsIsExactlyRounded) {
  uint32_t x = 11;
  long checked = 0;
  for (int n = 0; n < 2000000; ++n) {
    x ^= x << 13;
    x ^= x >> 17;
    x ^= x << 5;
    float f;
    std::memcpy(&f, &x, sizeof f);
    if (std::isnan(f)) continue;
    const double scaled = static_cast<double>(f) * 65536.0;
    int32_t want;
    if (std::fabs(f) >= 32768.0f)
      want = f < 0.0f ? -fixed::kInt32Max : fixed::kInt32Max;
    else
      want = static_cast<int32_t>(scaled >= 0.0 ? std::floor(scaled + 0.5) : -std::floor(-scaled + 0.5));
    ASSERT_EQ(fixed::to_q16(f), want) << f;
    ++checked;
  }
  EXPECT_GT(checked, 1900000);
  // Ties and the edges of the Q16 range.
  EXPECT_EQ(fixed::to_q16(0.5f / 65536.0f), 1);
  EXPECT_EQ(fixed::to_q16(-0.5f / 65536.0f), -1);
  EXPECT_EQ(fixed::to_q16(0.49999997f / 65536.0f), 0);
  EXPECT_EQ(fixed::to_q16(1.5f / 65536.0f), 2);
  EXPECT_EQ(fixed::to_q16(32767.998f), 2147483520);
  EXPECT_EQ(fixed::to_q16(-0.0f), 0);
  EXPECT_EQ(fixed::to_q16(1e-40f), 0);
  EXPECT_EQ(fixed::to_q16(INFINITY), fixed::kInt32Max);
  EXPECT_EQ(fixed::to_q16(-INFINITY), -fixed::kInt32Max);
}

TEST(FixedConversions, FloatFromQ16EqualsTheFloatDivision) {
  auto same = [](float a, float b) { return std::memcmp(&a, &b, sizeof a) == 0; };
  uint32_t x = 5;
  for (int n = 0; n < 2000000; ++n) {
    x ^= x << 13;
    x ^= x >> 17;
    x ^= x << 5;
    const int32_t q = static_cast<int32_t>(x) >> (n % 32);  // every magnitude
    ASSERT_TRUE(same(fixed::from_q16(q), static_cast<float>(q) / 65536.0f)) << q;
  }
  const int32_t edges[] = {0,
                           1,
                           -1,
                           (1L << 23) - 1,
                           1L << 23,
                           (1L << 24) - 1,
                           1L << 24,
                           -(1L << 24),
                           fixed::kInt32Max,
                           fixed::kInt32Min};
  for (int32_t q : edges) EXPECT_TRUE(same(fixed::from_q16(q), static_cast<float>(q) / 65536.0f)) << q;
}

// The lambda rule's shared Q30 multiply rounds down (floor), on operands
// of every size and sign whose result fits (the AVR build's bits equal
// these: tests/avr/fixed_vectors.hpp hashes it).
TEST(FixedMath, MulQ30SharedIsTheFlooredProduct) {
  uint32_t x = 17;
  for (int n = 0; n < 1000000; ++n) {
    x ^= x << 13;
    x ^= x >> 17;
    x ^= x << 5;
    const int32_t a = static_cast<int32_t>(x) >> (1 + n % 31);
    x ^= x << 13;
    x ^= x >> 17;
    x ^= x << 5;
    const int32_t b = static_cast<int32_t>(x) >> 1;
    const int64_t p = static_cast<int64_t>(a) * b;
    const int64_t want = p >= 0 ? p / (1LL << 30) : -((-p + (1LL << 30) - 1) / (1LL << 30));
    ASSERT_EQ(fixed::mul_q30_shared(a, b), want) << a << " " << b;
  }
  EXPECT_EQ(fixed::mul_q30_shared(-1, 1), -1);  // down, not toward zero
  EXPECT_EQ(fixed::mul_q30_shared(fixed::kQ30One, -5), -5);
  EXPECT_EQ(fixed::mul_q30_shared(fixed::kQ30One >> 1, fixed::kQ30One >> 1), fixed::kQ30One >> 2);
}

TEST(FixedConversions, AngleFromE4IsTheCalibrationUnitRoundedDown) {
  // Every calibrated angle: e4 2^32 / (2 pi 1e4) rounded down, within the
  // constant's rounding (+3e-5 units per e4, +0.95 at pi), modulo 2^32
  // (+-31416 is just past +-pi and wraps, as angles do): within two units.
  for (int32_t e4 = -31416; e4 <= 31416; ++e4) {
    const double exact = static_cast<double>(e4) * 4294967296.0 / (2.0 * kPi * 1e4);
    const double got = static_cast<double>(fixed::angle_from_e4(static_cast<int16_t>(e4)));
    const double diff = std::remainder(got - exact, 4294967296.0);
    ASSERT_LT(diff, 1.0) << e4;
    ASSERT_GT(diff, -2.0) << e4;
  }
}

TEST(FixedMath, AnglesWrapAndFoldToLines) {
  EXPECT_EQ(fixed::angle_add(fixed::kInt32Max, 1), fixed::kInt32Min);
  EXPECT_EQ(fixed::angle_half_wrap(fixed::kAngleQuarter + 5), -fixed::kAngleQuarter + 5);
  EXPECT_EQ(fixed::angle_half_wrap(-fixed::kAngleQuarter - 5), fixed::kAngleQuarter - 5);
  EXPECT_NEAR(angle_rad(fixed::angle_from_e4(10000)), 1.0, 1e-8);
  EXPECT_NEAR(angle_rad(fixed::angle_from_rad(-0.5f)), -0.5, 2e-5);
}

}  // namespace
