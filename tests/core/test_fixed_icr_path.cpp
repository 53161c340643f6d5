// The ICR path's fixed-point tick (htetro/fixed/fixed_icr_path.hpp) against
// the double reference IcrPathTransient<double> on random cases: every
// shape; start and target ICRs finite, at infinity and near a module;
// with and without the supervisor's slew; short sequences so the flip,
// continuity and lagging-module memory are exercised. The reference is fed
// exactly the values the fixed tick sees (angles, twist, dt, slew and
// parameters as their integers decode).
//
// Bars (issue 13): steering (targets and this tick's steps) within 0.05 deg,
// wheel rates within 0.1 % of full scale (wheel_rate_max), and every set the
// fixed tick commands with propulsion concurrent within the steering bar
// (the fixed non-concurrency check, fixed_concurrency.hpp). A tick where
// the two differ beyond the bars counts as a boundary case (the reference
// ill-conditioned there: a branch - wait, flip, bisection, held module -
// taken on a rounding) only if the reference itself, its inputs moved by at
// most 2e-5 (rad, m/s, rad/s; the slew's wheel rates by 1e-3 rad/s), agrees
// with the fixed result; boundary cases must stay below 0.5 % of the ticks.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "fixed_test_support.hpp"
#include "htetro/fixed/fixed_icr_path.hpp"
#include "htetro/icr_path_transient.hpp"
#include "test_support.hpp"

namespace {

using namespace htetro;
using htetro::fixed::Angle;

using htetro::fixed_test::angle_rad;
using htetro::fixed_test::kPi;
using htetro::fixed_test::kSteerTol;
using htetro::fixed_test::q16;
using htetro::fixed_test::wrap;
int32_t to_q(double x) {
  return static_cast<int32_t>(std::lround(x * 65536.0));
}

/// The parameters as the fixed tick decodes them, in double.
RobotParams<double> decoded_params(const RobotParams<double>& p, const fixed::FixedIcrParams& f) {
  RobotParams<double> d = p;
  d.block_side = q16(f.L);
  d.wheel_radius = 1.0 / q16(f.inv_wheel_radius);
  d.wheel_to_centre = q16(f.k_steer) * d.wheel_radius;
  d.wheel_rate_max = q16(f.wheel_rate_max);
  d.steer_rate_max = q16(f.steer_rate_max);
  d.steer_kp = q16(f.kp);
  d.steer_settle = std::asin(static_cast<double>(f.sin_settle) / 1073741824.0);
  d.speed_epsilon = q16(f.speed_epsilon);
  return d;
}

struct Ref {
  TransientOutput<double> out;
  ModuleTarget<double> target[kModuleCount];
  BodyTwist<double> executed;
  double speed[kModuleCount];
  WheelRates<double> wheels;
};

struct Diff {
  double steer = 0.0;  ///< worst steering difference [rad]
  double wheel = 0.0;  ///< worst wheel-rate difference [rad/s]
  bool same_branch = true;
};

Diff compare(const Ref& r, const fixed::FixedIcrCommand& f, double dt) {
  Diff d;
  d.same_branch = r.out.mode == f.mode;
  for (uint8_t i = 0; i < kModuleCount; ++i) {
    d.same_branch = d.same_branch && r.target[i].moving == f.moving[i];
    if (r.target[i].moving) {
      // Targets as lines' ends: the same heading (mod 2 pi).
      d.steer = std::max(d.steer, std::fabs(wrap(r.target[i].beta_d - angle_rad(f.beta_d[i]))));
    }
    d.steer = std::max(d.steer, std::fabs(r.out.beta_dot[i] * dt - angle_rad(f.delta[i])));
    d.wheel = std::max(d.wheel, std::fabs(r.wheels.left[i] - q16(f.wheels.left[i])));
    d.wheel = std::max(d.wheel, std::fabs(r.wheels.right[i] - q16(f.wheels.right[i])));
  }
  return d;
}

/// The reference against itself (the same fields as compare).
Diff compare_ref(const Ref& r, const Ref& q, double dt) {
  Diff d;
  d.same_branch = r.out.mode == q.out.mode;
  for (uint8_t i = 0; i < kModuleCount; ++i) {
    d.same_branch = d.same_branch && r.target[i].moving == q.target[i].moving;
    if (r.target[i].moving)
      d.steer = std::max(d.steer, std::fabs(wrap(r.target[i].beta_d - q.target[i].beta_d)));
    d.steer = std::max(d.steer, std::fabs(r.out.beta_dot[i] - q.out.beta_dot[i]) * dt);
    d.wheel = std::max(d.wheel, std::fabs(r.wheels.left[i] - q.wheels.left[i]));
    d.wheel = std::max(d.wheel, std::fabs(r.wheels.right[i] - q.wheels.right[i]));
  }
  return d;
}

bool within(const Diff& d, double wheel_tol) {
  return d.same_branch && d.steer <= kSteerTol && d.wheel <= wheel_tol;
}

/// A random ICR as a scaled twist direction (v_x, v_y, omega L) of a given
/// kind: 0 finite within 3 m, 1 at infinity, 2 2-30 mm from a module's axis.
struct IcrGen {
  htetro_test::Rng* rng;
  double u(double lo, double hi) { return rng->uniform(lo, hi); }
  void twist(int kind, const ShapeGeometry<double>& g, double speed, double* vx, double* vy, double* w) {
    if (kind == 1) {
      const double a = u(-kPi, kPi);
      *vx = speed * std::cos(a);
      *vy = speed * std::sin(a);
      *w = 0.0;
      return;
    }
    double cx = u(-3.0, 3.0), cy = u(-3.0, 3.0);
    if (kind == 2) {
      const int m = static_cast<int>(u(0, 4)) % 4;
      const double r = u(0.002, 0.03), a = u(-kPi, kPi);
      cx = g.axis[m].x + r * std::cos(a);
      cy = g.axis[m].y + r * std::sin(a);
    }
    // Twist about (cx, cy): v = omega (cy, -cx).
    const double om = (u(0, 1) < 0.5 ? -1.0 : 1.0) * speed / std::max(0.3, std::hypot(cx, cy));
    *vx = om * cy;
    *vy = -om * cx;
    *w = om;
  }
};

TEST(FixedIcrPath, MatchesTheDoubleReferenceOnRandomCases) {
  htetro_test::Rng rng(20261215);
  IcrGen icr{&rng};
  const RobotParams<double> base;
  const int cases = 26000;  // x 4 ticks (some end early): > 100,000
  constexpr int kTicksPerCase = 4;
  long ticks = 0, boundary = 0, ill_conditioned = 0, measure_boundary = 0, with_slew = 0, driving = 0,
       waits = 0;
  long per_shape[7] = {0, 0, 0, 0, 0, 0, 0};
  double worst_steer = 0.0, worst_wheel = 0.0, worst_residual = 0.0;
  const fixed::FixedIcrParams fp = fixed::fixed_icr_params(base);
  const RobotParams<double> rp = decoded_params(base, fp);
  const double wheel_tol = 1e-3 * rp.wheel_rate_max;
  for (int n = 0; n < cases; ++n) {
    const Shape shape = static_cast<Shape>(n % 7);
    const ShapeGeometry<double> g0 = shape_geometry<double>(shape, rp.block_side);
    const fixed::FixedIcrGeometry fg = fixed::fixed_icr_geometry(fixed::fixed_geometry(g0), fp.L);
    // The geometry as the fixed tick decodes it (positions over L, Q28).
    ShapeGeometry<double> g = g0;
    for (uint8_t i = 0; i < kModuleCount; ++i) {
      g.axis[i] = {fg.px[i] / 268435456.0 * rp.block_side, fg.py[i] / 268435456.0 * rp.block_side};
      g.alpha[i] = wrap(angle_rad(fg.g.alpha[i]));
    }
    fixed::FixedIcrPath fx;
    fx.set_params(fp);
    fx.set_geometry(fg);
    IcrPathTransient<double> ref;
    ref.set_measure_concurrency(false);
    const bool slewed = (n % 2) == 1;
    const int32_t dt_q16 = (n % 7 == 6) ? 2621 : 1311;
    const double dt = q16(dt_q16);
    // Start lines from a start ICR (concurrent, with some noise or lag), or random.
    double svx, svy, sw;
    icr.twist(static_cast<int>(icr.u(0, 3)), g, 0.3, &svx, &svy, &sw);
    const BodyTwist<double> st = {svx, svy, sw};
    Angle beta[kModuleCount];
    const int start_kind = static_cast<int>(icr.u(0, 4));
    for (uint8_t i = 0; i < kModuleCount; ++i) {
      const Vec2<double> v = point_velocity(st, g.axis[i]);
      double b = std::atan2(v.y, v.x) - g.alpha[i] + (icr.u(0, 1) < 0.5 ? 0.0 : kPi);
      if (start_kind == 1) b += icr.u(-0.02, 0.02);
      if (start_kind == 2) b = icr.u(-kPi, kPi);
      beta[i] = fixed::angle_from_rad_q16(to_q(wrap(b)));
    }
    double tvx, tvy, tw;
    icr.twist(static_cast<int>(icr.u(0, 3)), g, icr.u(0.05, 0.6), &tvx, &tvy, &tw);
    fixed::FixedTwist cmd = {to_q(tvx), to_q(tvy), to_q(tw)};
    fixed::FixedSlew slew = {{0, 0, 0, 0}, {0, 0, 0, 0}, to_q(rp.wheel_rate_max * 0.2)};
    for (int k = 0; k < kTicksPerCase; ++k) {
      if (k == 2 && icr.u(0, 1) < 0.3) {  // a target jump mid-way
        icr.twist(static_cast<int>(icr.u(0, 3)), g, icr.u(0.05, 0.6), &tvx, &tvy, &tw);
        cmd = {to_q(tvx), to_q(tvy), to_q(tw)};
      }
      double b[kModuleCount];
      for (uint8_t i = 0; i < kModuleCount; ++i) b[i] = angle_rad(beta[i]);
      const BodyTwist<double> twist = {q16(cmd.vx), q16(cmd.vy), q16(cmd.omega)};
      WheelSlew<double> ws;
      for (uint8_t i = 0; i < kModuleCount; ++i) {
        ws.left[i] = q16(slew.left[i]);
        ws.right[i] = q16(slew.right[i]);
      }
      ws.step = q16(slew.step);
      const IcrPathTransient<double> ref_before = ref;
      Ref r;
      ref.step(twist, g, b, dt, rp, slewed ? &ws : nullptr, &r.out, r.target, &r.executed, r.speed,
               &r.wheels);
      fixed::FixedIcrCommand f;
      fx.step(cmd, beta, dt_q16, slewed ? &slew : nullptr, &f);
      ++ticks;
      ++per_shape[n % 7];
      if (slewed) ++with_slew;
      const Diff d = compare(r, f, dt);
      if (!within(d, wheel_tol)) {
        // Ill-conditioned? The reference against itself with its inputs
        // moved by 1e-6 (rad, m/s, rad/s) and the slew's wheel rates by
        // 5e-4 rad/s: moving by more than a tenth of a bar, the reference
        // does not fix the result to the bars' precision (e.g. a bisection
        // step decided by less than the fixed speeds' resolution).
        bool ill = false;
        for (int trial = 0; trial < 8 && !ill; ++trial) {
          IcrPathTransient<double> again = ref_before;
          double b2[kModuleCount];
          for (uint8_t i = 0; i < kModuleCount; ++i) b2[i] = b[i] + icr.u(-1e-6, 1e-6);
          const BodyTwist<double> t2 = {twist.vx + icr.u(-1e-6, 1e-6), twist.vy + icr.u(-1e-6, 1e-6),
                                        twist.omega + icr.u(-1e-6, 1e-6)};
          // and the slew's wheel rates by 5e-4 rad/s: the fixed speeds' Q16
          // step (1.5e-5 m/s) over the wheel radius, 1/30 of the wheel bar.
          // The first two trials move the step only (+-, feasibility is
          // monotonic in it), the others the applied wheel rates.
          WheelSlew<double> ws2 = ws;
          if (trial < 2) {
            ws2.step += trial == 0 ? 5e-4 : -5e-4;
          } else {
            for (uint8_t i = 0; i < kModuleCount; ++i) {
              ws2.left[i] += icr.u(-5e-4, 5e-4);
              ws2.right[i] += icr.u(-5e-4, 5e-4);
            }
          }
          Ref r2;
          again.step(t2, g, b2, dt, rp, slewed ? &ws2 : nullptr, &r2.out, r2.target, &r2.executed, r2.speed,
                     &r2.wheels);
          const Diff self = compare_ref(r, r2, dt);
          ill = !self.same_branch || self.steer > 0.1 * kSteerTol || self.wheel > 0.1 * wheel_tol;
        }
        if (ill) {
          ++ill_conditioned;
          break;
        }
        bool explained = false;
        for (int trial = 0; trial < 64 && !explained; ++trial) {
          IcrPathTransient<double> again = ref_before;
          double b2[kModuleCount];
          for (uint8_t i = 0; i < kModuleCount; ++i) b2[i] = b[i] + icr.u(-2e-5, 2e-5);
          const BodyTwist<double> t2 = {twist.vx + icr.u(-2e-5, 2e-5), twist.vy + icr.u(-2e-5, 2e-5),
                                        twist.omega + icr.u(-2e-5, 2e-5)};
          WheelSlew<double> ws2 = ws;  // and the slew's step or wheel rates by 1e-3 rad/s
          if (trial % 2 == 0) {
            ws2.step += icr.u(-1e-3, 1e-3);
          } else {
            for (uint8_t i = 0; i < kModuleCount; ++i) {
              ws2.left[i] += icr.u(-1e-3, 1e-3);
              ws2.right[i] += icr.u(-1e-3, 1e-3);
            }
          }
          Ref r2;
          again.step(t2, g, b2, dt, rp, slewed ? &ws2 : nullptr, &r2.out, r2.target, &r2.executed, r2.speed,
                     &r2.wheels);
          explained = within(compare(r2, f, dt), wheel_tol);
        }
        if (!explained && std::getenv("FIXED_DEBUG")) {
          for (uint8_t i = 0; i < kModuleCount; ++i) {
            std::printf("m%d mv %d/%d beta %.5f betad %.5f/%.5f step %.6f/%.6f L %.4f/%.4f R %.4f/%.4f\n", i,
                        r.target[i].moving, f.moving[i], b[i], r.target[i].beta_d, angle_rad(f.beta_d[i]),
                        r.out.beta_dot[i] * dt, angle_rad(f.delta[i]), r.wheels.left[i],
                        q16(f.wheels.left[i]), r.wheels.right[i], q16(f.wheels.right[i]));
          }
          std::printf("progress %.6f/%.6f ref %d/%d scale %.4f/%.4f\n", r.out.progress,
                      f.progress / 1073741824.0, r.out.reference, f.reference, r.wheels.propulsion_scale,
                      f.wheels.propulsion_scale / 1073741824.0);
        }
        ASSERT_TRUE(explained) << "case " << n << " tick " << k << " shape " << shape_letter(shape)
                               << (slewed ? " slew" : "") << ": steering diff " << d.steer * 180.0 / kPi
                               << " deg, wheel diff " << d.wheel << " rad/s, branch " << d.same_branch;
        ++boundary;
        break;
      }
      worst_steer = std::max(worst_steer, d.steer);
      worst_wheel = std::max(worst_wheel, d.wheel);
      // The ICR path's own property: the set commanded with propulsion is concurrent.
      int used = 0;
      for (uint8_t i = 0; i < kModuleCount; ++i) used += f.use[i] ? 1 : 0;
      if (used == 0) ++waits;
      if (used >= 3) {
        ++driving;
        // The same check on the reference's lines: nearly parallel sets
        // (within parallel_tolerance) count against their mean heading
        // there, so the reference's own value is not 0.
        Angle phr[kModuleCount];
        for (uint8_t i = 0; i < kModuleCount; ++i)
          phr[i] = fixed::angle_from_rad_q16(to_q(wrap(b[i] + g.alpha[i] + r.out.beta_dot[i] * dt)));
        const double res =
            angle_rad(fixed::residual_angle(fg.g.x, fg.g.y, f.phi_next, f.use, fp.parallel_tolerance));
        const double res_ref =
            angle_rad(fixed::residual_angle(fg.g.x, fg.g.y, phr, f.use, fp.parallel_tolerance));
        // The check switches from the meeting point to the mean heading at
        // a spread of parallel_tolerance (a jump): sets whose spread is
        // within 1 mrad of it are counted, not judged.
        const double spread = angle_rad(fixed::heading_spread(f.phi_next, f.use));
        bool judged = std::fabs(spread - angle_rad(fp.parallel_tolerance)) >= 1e-3;
        // Nor sets where the check itself is ill-conditioned (nearly
        // parallel lines, collinear modules): its value on the reference's
        // lines moved by 1e-5 rad changes by more than half the bar.
        for (int trial = 0; trial < 4 && judged; ++trial) {
          Angle moved[kModuleCount];
          for (uint8_t i = 0; i < kModuleCount; ++i)
            moved[i] = fixed::angle_add(phr[i], fixed::angle_from_rad_q16(to_q(icr.u(-1e-5, 1e-5))));
          const double rm =
              angle_rad(fixed::residual_angle(fg.g.x, fg.g.y, moved, f.use, fp.parallel_tolerance));
          judged = std::fabs(rm - res_ref) <= 0.5 * kSteerTol;
        }
        if (!judged) ++measure_boundary;
        if (judged) worst_residual = std::max(worst_residual, res - res_ref);
        if (judged) {
          ASSERT_LE(res - res_ref, kSteerTol)
              << "case " << n << " tick " << k << ": commanded set not concurrent (" << res
              << " rad against the reference's " << res_ref << ")";
        }
      }
      // Next tick: the modules where the reference sent them, the wheels as applied.
      for (uint8_t i = 0; i < kModuleCount; ++i) {
        beta[i] = fixed::angle_add(beta[i], fixed::angle_from_rad_q16(to_q(r.out.beta_dot[i] * dt)));
        slew.left[i] = to_q(r.wheels.left[i]);
        slew.right[i] = to_q(r.wheels.right[i]);
      }
    }
  }
  std::printf(
      "fixed ICR path vs double: %ld ticks (%ld with the slew; shapes I L Z O T S J %ld %ld %ld %ld %ld %ld "
      "%ld; "
      "%ld driving >= 3 modules, %ld waiting); worst steering %.6f deg, worst wheel %.6f rad/s (%.4f %% of "
      "full "
      "scale), worst commanded non-concurrency above the reference's lines' %.3g rad; boundary cases %ld, "
      "ill-conditioned %ld; concurrency not judged (the check ill-conditioned) %ld\n",
      ticks, with_slew, per_shape[0], per_shape[1], per_shape[2], per_shape[3], per_shape[4], per_shape[5],
      per_shape[6], driving, waits, worst_steer * 180.0 / kPi, worst_wheel,
      100.0 * worst_wheel / rp.wheel_rate_max, worst_residual, boundary, ill_conditioned, measure_boundary);
  EXPECT_GE(ticks, 100000);
  EXPECT_LE(boundary * 200, ticks) << "more than 0.5 % boundary cases";
  EXPECT_LE(ill_conditioned * 100, ticks) << "more than 1 % ill-conditioned ticks";
  EXPECT_GE(driving * 4, ticks) << "too few ticks drive";
}

// The shortcut emit takes (fixes_the_icr): for lines through one point -
// every shape, the point finite within 3 m, at infinity or 2-30 mm from a
// module (no module nearer than 1e-3 L) - where the test says the lines
// fix it, the full fit from any start is that point within 2e-6; and the
// test does say so for most such sets.
TEST(FixedIcrPath, FitOfConcurrentLinesIsTheirPointWhereTheyFixIt) {
  htetro_test::Rng rng(20261216);
  IcrGen icr{&rng};
  const RobotParams<double> base;
  const fixed::FixedIcrParams fp = fixed::fixed_icr_params(base);
  long sets = 0, fixed_sets = 0;
  double worst = 0.0;
  for (int n = 0; n < 14000; ++n) {
    const Shape shape = static_cast<Shape>(n % 7);
    const ShapeGeometry<double> g0 = shape_geometry<double>(shape, base.block_side);
    const fixed::FixedIcrGeometry fg = fixed::fixed_icr_geometry(fixed::fixed_geometry(g0), fp.L);
    fixed::FixedIcrPath fx;
    fx.set_params(fp);
    fx.set_geometry(fg);
    double vx, vy, w;
    icr.twist(static_cast<int>(icr.u(0, 3)), g0, 0.3, &vx, &vy, &w);
    // X = (v_x, v_y, omega L) / |.|, positions over L as the fixed tick has them.
    const double L = q16(fp.L);
    const double xn = std::sqrt(vx * vx + vy * vy + w * L * w * L);
    const double X[3] = {vx / xn, vy / xn, w * L / xn};
    fixed::FixedVec2 h[kModuleCount];
    bool near = false;
    for (uint8_t i = 0; i < kModuleCount; ++i) {
      const double px = fg.px[i] / 268435456.0, py = fg.py[i] / 268435456.0;
      const double ux = X[0] - X[2] * py, uy = X[1] + X[2] * px;  // u_i(X)
      const double un = std::hypot(ux, uy);
      near = near || un < 1e-3;
      const double sgn = icr.u(0, 1) < 0.5 ? -1.0 : 1.0;  // a line, either way
      h[i] = {static_cast<int32_t>(std::lround(sgn * ux / un * 1073741824.0)),
              static_cast<int32_t>(std::lround(sgn * uy / un * 1073741824.0))};
    }
    if (near) continue;
    ++sets;
    if (!fx.lines_fix_their_icr(h)) continue;
    ++fixed_sets;
    double f[3] = {icr.u(-1, 1), icr.u(-1, 1), icr.u(-1, 1)};
    const double fn = std::sqrt(f[0] * f[0] + f[1] * f[1] + f[2] * f[2]);
    const fixed::FixedVec3 from = {static_cast<int32_t>(f[0] / fn * 1e9),
                                   static_cast<int32_t>(f[1] / fn * 1e9),
                                   static_cast<int32_t>(f[2] / fn * 1e9)};
    const fixed::FixedVec3 x = fx.fit_of_lines(h, from);
    const double r[3] = {x.x / 1073741824.0, x.y / 1073741824.0, x.z / 1073741824.0};
    // The direction's error (the angle between the fit and the point's X;
    // the fit's length, a unit vector by sqrt_q's table, is within 4e-6).
    const double c[3] = {r[1] * X[2] - r[2] * X[1], r[2] * X[0] - r[0] * X[2], r[0] * X[1] - r[1] * X[0]};
    const double err = std::sqrt(c[0] * c[0] + c[1] * c[1] + c[2] * c[2]) /
                       std::sqrt(r[0] * r[0] + r[1] * r[1] + r[2] * r[2]);
    worst = std::max(worst, err);
    ASSERT_LE(err, 2e-6) << "case " << n << " shape " << shape_letter(shape);
  }
  std::printf(
      "concurrent line sets: %ld, %ld fix their point (the fit skipped), worst angle between the fit and the "
      "point %.3g rad\n",
      sets, fixed_sets, worst);
  EXPECT_GE(sets, 10000);
  EXPECT_GE(fixed_sets * 2, sets) << "the shortcut applies to fewer than half the sets";
}

TEST(FixedIcrPath, AModuleBeyondItsBrakingStepButWithinTheRateLimitDoesNotStopTheBody) {
  // The reference's case (test_icr_path_transient.cpp) on the fixed tick:
  // straight along +x at the slew's wheel rates (6 rad/s step), one module
  // 0.8 of steer_rate_max dt off its line. No wait: every module drives,
  // within the slew, on a concurrent set (fails before the braking bound's
  // hold: the tick waited).
  const RobotParams<double> base;
  const fixed::FixedIcrParams fp = fixed::fixed_icr_params(base);
  const ShapeGeometry<double> g0 = shape_geometry<double>(Shape::T, base.block_side);
  const fixed::FixedIcrGeometry fg = fixed::fixed_icr_geometry(fixed::fixed_geometry(g0), fp.L);
  fixed::FixedIcrPath fx;
  fx.set_params(fp);
  fx.set_geometry(fg);
  const double dt = q16(1311);
  Angle beta[kModuleCount];
  for (uint8_t i = 0; i < kModuleCount; ++i) {
    double b = -g0.alpha[i];
    if (i == 1) b += 0.8 * base.steer_rate_max * dt;
    beta[i] = fixed::angle_from_rad_q16(to_q(wrap(b)));
  }
  const fixed::FixedTwist cmd = {to_q(0.2), 0, 0};
  const int32_t wheel = to_q(0.2 / base.wheel_radius);
  const fixed::FixedSlew slew = {{wheel, wheel, wheel, wheel}, {wheel, wheel, wheel, wheel}, to_q(6.0)};
  fixed::FixedIcrCommand f;
  fx.step(cmd, beta, 1311, &slew, &f);
  EXPECT_EQ(fx.slew_waits(), 0u);
  EXPECT_EQ(fx.infeasible_ticks(), 0u);
  for (uint8_t i = 0; i < kModuleCount; ++i) {
    EXPECT_TRUE(f.use[i]) << "module " << int(i);
    EXPECT_LE(std::abs(f.wheels.left[i] - slew.left[i]), slew.step);
    EXPECT_LE(std::abs(f.wheels.right[i] - slew.right[i]), slew.step);
    EXPECT_GT(f.wheels.left[i] + f.wheels.right[i], wheel);  // driving forward, more than half the rate
  }
  const double residual =
      angle_rad(fixed::residual_angle(fg.g.x, fg.g.y, f.phi_next, f.use, fp.parallel_tolerance));
  EXPECT_LE(residual, kSteerTol);
}

}  // namespace
