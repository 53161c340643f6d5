// The simulated hTetro body: four blocks joined by three hinges, each block
// carrying a differential-drive module whose heading is free against it.
//
// Hinges (chain model of docs/kinematics.md: hinge k turns blocks k+1..4
// about the upper corner of the edge blocks k and k+1 share) are state: a
// locked hinge (set_locked_hinges(), from the magnets and switches) is
// rigid, a released one free. With every hinge locked the body is one rigid
// chassis (steps 3-4 below). With a hinge released, each block moves as the
// rigid motion that best fits its own module's velocity, subject to the
// joints: the blocks on both sides of a hinge share the hinge point's
// velocity, and a locked (or jammed) hinge also makes them turn together —
// an equality-constrained least-squares problem solved each step. The hinge
// angles integrate the relative yaw rates; the body frame F_b follows block
// 2's axes and the centroid of the four axes, as in the rigid case.
//
// Per physics step dt [s]:
//   1. each wheel follows its commanded rate through a first-order lag with a
//      rate limit (falling with battery sag) and an acceleration limit (the
//      RoboClaw velocity loop);
//   2. module i moves along its wheel heading psi_i (world) at
//      v_i = f_i (r_L w_L + r_R w_R)/2 and turns in the world at
//      f_i (r_R w_R - r_L w_L)/(2 d)  (docs/kinematics.md, E1, E2), i.e. psi_i
//      integrates from the wheel difference; r_L, r_R are the true wheel
//      radii (GeometryConfig), f_i the traction factor with its slip noise
//      (TractionConfig);
//   3. the body twist is the least-squares fit of the four module velocity
//      vectors (core forward_kinematics); each module's slip velocity is its
//      own velocity minus the fitted body's velocity at its axis. With a
//      friction limit (TractionConfig::mu > 0) a module's contact force
//      c |slip| is capped at mu N: the fit is the Huber M-estimate (iteratively
//      reweighted, weight mu N / (c |slip|) for a sliding module), so a module
//      beyond the limit slides and the body follows the others;
//   4. the pose integrates the fitted twist (midpoint rule on theta).
// beta_i = psi_i - theta - alpha_i, wrapped to (-pi, pi]. The geometry is
// the true one (block side times GeometryConfig::block_side_scale); params()
// stays the nominal one the controller believes.
//
// Hinge play (HingeConfig::play > 0): a locked hinge is free within +-play
// of the angle it locked at and rigid at the stops, so the articulated
// solver runs whenever a hinge is inside its play; the rigid fit is kept
// (exactly) while every such hinge is pushed into a stop.
#pragma once

#include <array>

#include "htetro/htetro.hpp"
#include "htetro_host/pose.hpp"
#include "htetro_sim/rng.hpp"
#include "htetro_sim/sim_config.hpp"

namespace htetro::host {

/// One wheel motor: first-order lag + rate and acceleration limits.
class WheelMotor {
 public:
  void set_command(double rate) { command_ = rate; }  ///< [rad/s]
  void step(double dt, const MotorConfig& c) { step(dt, c, c.rate_max); }
  /// The same with the reachable rate `rate_limit` [rad/s] in place of c.rate_max.
  void step(double dt, const MotorConfig& c, double rate_limit);
  double rate() const { return rate_; }  ///< actual wheel rate [rad/s]
  double command() const { return command_; }

 private:
  double command_ = 0.0;
  double rate_ = 0.0;
};

struct ModuleState {
  double heading = 0.0;                 ///< psi_i: wheel heading in the world [rad]
  double speed = 0.0;                   ///< v_i along the heading [m/s]
  double yaw_rate = 0.0;                ///< psi_i dot [rad/s]
  htetro::Vec2<double> slip{0.0, 0.0};  ///< module velocity minus body velocity at the axis, world [m/s]
};

class Plant {
 public:
  /// A plant with the given motors and no other disturbance.
  Plant(htetro::Shape shape, const htetro::RobotParams<double>& params, const MotorConfig& motor);
  /// A plant with every plant-side effect of `config` (motor, traction,
  /// geometry, hinge play; slip noise seeded by config.seed).
  Plant(htetro::Shape shape, const htetro::RobotParams<double>& params, const SimConfig& config);

  /// Places the body at pose with steering angles beta[i] [rad]; wheels at rest.
  void reset(const Pose2& pose, const std::array<double, 4>& beta);
  /// Wheel commands [rad/s], positive drives forward.
  void set_wheel_commands(const std::array<double, 4>& left, const std::array<double, 4>& right);
  void step(double dt);
  /// Time since reset [s] (the battery discharges over it).
  double time() const { return time_; }
  /// |wheel rate| the motors can reach now [rad/s] (battery sag applied).
  double rate_limit() const;
  /// Module i's traction factor now (TractionConfig, slip noise included).
  double traction(int i) const { return traction_now_[static_cast<size_t>(i)]; }
  /// Slip speed at which a module's contact force reaches mu N [m/s];
  /// infinite without a friction limit.
  double skid_threshold() const { return skid_threshold_; }

  const Pose2& pose() const { return pose_; }
  const htetro::BodyTwist<double>& twist() const { return twist_; }  ///< fitted twist, F_b
  const ModuleState& module(int i) const { return modules_[static_cast<size_t>(i)]; }
  const WheelMotor& left(int i) const { return left_[static_cast<size_t>(i)]; }
  const WheelMotor& right(int i) const { return right_[static_cast<size_t>(i)]; }
  /// True steering angle beta_i [rad], (-pi, pi].
  double beta(int i) const;
  /// Module i's steering-axis position in the world [m].
  htetro::Vec2<double> axis_world(int i) const;
  const htetro::ShapeGeometry<double>& geometry() const { return geometry_; }

  // --- hinges (transformation) ---
  /// Hinge angle h_{k+1}, k = 0..2 [rad].
  double hinge(int k) const { return hinge_[static_cast<size_t>(k)]; }
  /// Bit k: hinge k+1 is held (its magnet holds). Default: all locked. A
  /// hinge that becomes locked remembers its angle: with play it stays
  /// within +-play of it. Without play, a held hinge is rigid except that
  /// the magnet pulls it onto its latch angle (set_latch_angle; the switch
  /// closes up to a degree short of it) at up to kLatchPullRate, as a real
  /// latch closes its last gap.
  void set_locked_hinges(uint8_t mask);
  /// The lattice angle the magnet of hinge k+1 pulls it to while held [rad].
  void set_latch_angle(int k, double rad) { latch_[static_cast<size_t>(k)] = rad; }
  static constexpr double kLatchPullRate = 0.2;   ///< [rad/s]
  static constexpr double kLatchPullTime = 0.05;  ///< time constant of the pull [s]
  uint8_t locked_hinges() const { return locked_; }
  /// The angle hinge k+1 locked at [rad] (its shape's angle at construction).
  double hinge_lock_angle(int k) const { return lock_angle_[static_cast<size_t>(k)]; }
  /// Bit k: hinge k+1 cannot turn (blocked by an obstacle; tests), locked or not.
  void set_jammed_hinges(uint8_t mask) { jammed_ = static_cast<uint8_t>(mask & 0x7); }
  /// Block i's centre [m] and chassis heading [rad] in the world.
  Pose2 block_pose(int i) const;
  /// Hinge k+1's pivot in the world [m].
  htetro::Vec2<double> hinge_point(int k) const;
  /// Physics steps in which two blocks overlapped by more than
  /// kOverlapTolerance (a collision), since reset.
  uint32_t collision_steps() const { return collision_steps_; }
  /// Physics steps solved by the articulated solver (not the rigid fast path), since reset.
  uint32_t articulated_steps() const { return articulated_steps_; }
  /// Penetration two blocks may show before it counts as a collision [m].
  static constexpr double kOverlapTolerance = 0.002;
  const htetro::RobotParams<double>& params() const { return params_; }

 private:
  void init(htetro::Shape shape);
  void update_module_kinematics();
  /// Module i's ground speed along its heading [m/s] and yaw rate [rad/s].
  void module_motion(size_t i, double* speed, double* yaw_rate) const;
  void update_traction(double dt);
  /// Huber weight of a module with slip speed s (1 below the friction limit).
  double skid_weight(double s) const { return s > skid_threshold_ ? skid_threshold_ / s : 1.0; }
  void articulated_step(double dt);
  /// A held hinge (no play) is short of its latch angle.
  bool latch_pulling() const;
  /// Rate the latch pulls held hinge k with this step [rad/s] (0: not pulling).
  double latch_pull(size_t k, double dt) const;
  /// All hinges locked or jammed, play > 0: true when the rigid fit just
  /// made is the exact solution (every play hinge held at a stop).
  bool play_hinges_held() const;
  void count_collisions();

  htetro::RobotParams<double> params_;  ///< nominal (the controller's)
  MotorConfig motor_;
  TractionConfig traction_;
  GeometryConfig true_geometry_;
  double play_ = 0.0;
  double block_side_ = 0.25;                              ///< true block side [m]
  std::array<double, 4> radius_left_{}, radius_right_{};  ///< true wheel radii [m]
  std::array<double, 4> traction_now_{1.0, 1.0, 1.0, 1.0};
  std::array<double, 4> slip_noise_{};                ///< OU state per module (relative)
  std::array<htetro::Vec2<double>, 4> slip_body_{};   ///< rigid fit's slips in F_b [m/s]
  std::array<double, 4> weight_{1.0, 1.0, 1.0, 1.0};  ///< their Huber weights
  double skid_threshold_ = 0.0;
  Rng rng_;
  double time_ = 0.0;
  std::array<double, 3> lock_angle_{};
  htetro::ShapeGeometry<double> geometry_;
  Pose2 pose_;
  htetro::BodyTwist<double> twist_{0.0, 0.0, 0.0};
  std::array<ModuleState, 4> modules_{};
  std::array<WheelMotor, 4> left_{};
  std::array<WheelMotor, 4> right_{};
  std::array<double, 3> hinge_{};
  std::array<double, 3> latch_{};
  uint8_t locked_ = 0x7;
  uint8_t jammed_ = 0;
  uint32_t collision_steps_ = 0;
  uint32_t articulated_steps_ = 0;
};

/// The same least-squares body twist by Eigen's QR on the 8x3 system, for
/// cross-checking the core's closed form. phi in F_b [rad], v [m/s].
htetro::BodyTwist<double> fit_twist_eigen(const htetro::ShapeGeometry<double>& g,
                                          const std::array<double, 4>& phi, const std::array<double, 4>& v);

}  // namespace htetro::host
