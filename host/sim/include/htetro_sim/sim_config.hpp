// Every disturbance and rate of the simulated hTetro in one place.
//
// Three named profiles (profile_by_name): "ideal" switches every
// disturbance off (no noise, no latency, no encoder error, no quantisation,
// no motor lag or acceleration limit); "default" is the disturbed simulation
// of issue 3 (motor lag and limits, encoder noise/nonlinearity/quantisation,
// pose latency and noise; the effects added later stay off); "hardware"
// switches every effect on at a level a real hTetro plausibly shows
// (docs/simulation.md says where each level comes from). Loop rates are not
// disturbances and stay as they are. scaled_disturbances() multiplies every
// effect's magnitude (htetro experiment --sweep). SI units, radians.
#pragma once

#include <algorithm>
#include <array>
#include <cstdint>
#include <string>

namespace htetro::host {

struct MotorConfig {
  double time_constant = 0.06;  ///< first-order lag of the RoboClaw velocity loop [s]; 0 = instant
  double rate_max =
      16.0;  ///< |wheel rate| the motor can reach on a full battery [rad/s] (controller caps at 15)
  double accel_max = 80.0;  ///< |wheel acceleration| limit [rad/s^2]; 0 = unlimited
  /// Battery sag: the reachable wheel rate falls as the battery discharges,
  /// rate_max(t) = rate_max * max(0, 1 - battery_sag * t / 60) [fraction per minute]; 0 = none.
  double battery_sag = 0.0;
};

struct EncoderConfig {
  int bits = 12;                    ///< absolute encoder resolution; 0 = no quantisation
  double noise_sigma = 0.0035;      ///< white noise per reading [rad] (0.2 deg)
  double nonlinearity_amp = 0.042;  ///< once-per-turn error amplitude A [rad] (2.4 deg)
  /// Phase of the once-per-turn error per module [rad]: the reading is
  /// beta + o_i + A sin(beta + o_i + phase_i) + noise, then quantised (o_i: mount_offset).
  std::array<double, 4> nonlinearity_phase = {0.0, 1.5707963267948966, 3.141592653589793,
                                              -1.5707963267948966};
  /// Mounting offset o_i per module [rad]: where the encoder's zero sits
  /// against the module's true zero. The firmware's calibration removes it.
  std::array<double, 4> mount_offset = {0.0, 0.0, 0.0, 0.0};
  /// Run the steering calibration (steering_calibration.hpp) at boot, with
  /// the modules at beta = 0, before the run starts.
  bool calibrate = false;
};

struct PoseSensorConfig {
  double rate_hz = 10.0;                 ///< LIDAR/SLAM pose rate [Hz] (layer 1 runs at this rate)
  double latency = 0.05;                 ///< age of a pose when it arrives [s]
  double noise_xy_sigma = 0.01;          ///< position noise per axis [m]
  double noise_theta_sigma = 0.0104720;  ///< heading noise [rad] (0.6 deg)
  /// Localiser jumps (a scan-matcher relocalising): at each sample a jump
  /// starts with probability jump_rate / rate_hz; it adds N(0, sigma^2) per
  /// axis to an offset that decays as exp(-t / jump_decay).
  double jump_rate = 0.0;         ///< [1/s]; 0 = no jumps
  double jump_xy_sigma = 0.0;     ///< [m]
  double jump_theta_sigma = 0.0;  ///< [rad]
  double jump_decay = 1.0;        ///< time constant of the decay [s]
  /// Dropouts: at each sample one starts with probability dropout_rate /
  /// rate_hz; no sample taken within dropout_duration of its start arrives.
  double dropout_rate = 0.0;      ///< [1/s]; 0 = none
  double dropout_duration = 0.3;  ///< [s]
};

/// Wheel-floor contact of each module.
struct TractionConfig {
  /// Ground speed / wheel rim speed of module i (both wheels, so the
  /// module's speed and yaw rate): 1 = no longitudinal slip.
  std::array<double, 4> factor = {1.0, 1.0, 1.0, 1.0};
  /// Slip noise: relative, time-correlated (Ornstein-Uhlenbeck) variation of
  /// each module's factor: sigma (stationary, relative) and correlation time [s].
  double slip_noise = 0.0;
  double slip_noise_time = 0.5;
  /// Lateral skid: module i pushes on the body with c * (its velocity - the
  /// body's velocity at its axis) [N], c = contact_damping; the force cannot
  /// exceed mu * normal_force, beyond that the module slides (the body
  /// follows the other modules). mu = 0: no friction limit.
  double mu = 0.0;
  double normal_force = 14.7;      ///< per module [N] (6 kg robot on four modules)
  double contact_damping = 750.0;  ///< [N s/m]
};

/// The plant's true geometry against the controller's (RobotParams).
struct GeometryConfig {
  std::array<double, 4> wheel_radius_scale = {1.0, 1.0, 1.0, 1.0};  ///< true r / nominal, module i
  /// Relative difference right - left of module i's wheel radii:
  /// r_R = r s (1 + lr/2), r_L = r s (1 - lr/2).
  std::array<double, 4> wheel_radius_lr = {0.0, 0.0, 0.0, 0.0};
  double block_side_scale = 1.0;  ///< true block side / nominal
};

struct HingeConfig {
  /// Play of a locked hinge [rad]: it turns freely (moved by the modules)
  /// within +-play of the angle it locked at, and is rigid at the stops. 0 = rigid.
  double play = 0.0;
};

struct SimConfig {
  double physics_dt = 0.001;     ///< plant integration step [s]
  double firmware_rate_hz = 50;  ///< module-controller (layer 2) rate [Hz]
  uint64_t seed = 1;             ///< PRNG seed: same seed, same run
  MotorConfig motor;
  EncoderConfig encoder;
  PoseSensorConfig pose;
  TractionConfig traction;
  GeometryConfig geometry;
  HingeConfig hinge;

  /// The default disturbed configuration.
  static SimConfig disturbed() { return SimConfig{}; }
  /// Every disturbance off; rates unchanged.
  static SimConfig ideal() {
    SimConfig c;
    c.motor.time_constant = 0.0;
    c.motor.accel_max = 0.0;
    c.encoder.bits = 0;
    c.encoder.noise_sigma = 0.0;
    c.encoder.nonlinearity_amp = 0.0;
    c.pose.latency = 0.0;
    c.pose.noise_xy_sigma = 0.0;
    c.pose.noise_theta_sigma = 0.0;
    return c;
  }
  /// Every effect at a plausible level for the real robot (docs/simulation.md,
  /// "The hardware profile", gives the source of each number).
  static SimConfig hardware() {
    constexpr double kDeg = 0.017453292519943295;
    SimConfig c;
    c.motor.time_constant = 0.06;
    c.motor.accel_max = 80.0;
    c.motor.battery_sag = 0.02;
    c.encoder.noise_sigma = 0.1 * kDeg;
    c.encoder.nonlinearity_amp = 1.0 * kDeg;
    c.encoder.mount_offset = {3.0 * kDeg, -2.0 * kDeg, 1.5 * kDeg, -4.0 * kDeg};
    c.encoder.calibrate = true;
    c.pose.latency = 0.08;
    c.pose.noise_xy_sigma = 0.01;
    c.pose.noise_theta_sigma = 0.6 * kDeg;
    c.pose.jump_rate = 0.05;
    c.pose.jump_xy_sigma = 0.03;
    c.pose.jump_theta_sigma = 1.0 * kDeg;
    c.pose.jump_decay = 1.0;
    c.pose.dropout_rate = 0.05;
    c.pose.dropout_duration = 0.3;
    c.traction.factor = {0.98, 0.97, 0.99, 0.96};
    c.traction.slip_noise = 0.02;
    c.traction.slip_noise_time = 0.5;
    c.traction.mu = 0.7;
    c.geometry.wheel_radius_scale = {1.01, 0.99, 1.005, 0.995};
    c.geometry.wheel_radius_lr = {0.005, -0.005, 0.003, -0.003};
    c.geometry.block_side_scale = 1.004;
    c.hinge.play = 0.2 * kDeg;
    return c;
  }
};

/// c with every disturbance's magnitude multiplied by k >= 0, measured from
/// "no effect": lags, latencies, noise and jump sigmas, offsets, sag, slip
/// noise, hinge play and dropout durations times k; traction and geometry
/// scale factors 1 - k (1 - f); the acceleration limit and the friction
/// coefficient divided by k (k = 0: unlimited). Rates, resolutions and the
/// seed stay. k = 1 returns c.
inline SimConfig scaled_disturbances(const SimConfig& c, double k) {
  if (k == 1.0) return c;
  SimConfig s = c;
  const auto from_one = [k](double f) { return std::max(0.05, 1.0 - k * (1.0 - f)); };
  s.motor.time_constant *= k;
  s.motor.accel_max = k > 0.0 ? c.motor.accel_max / k : 0.0;
  s.motor.battery_sag *= k;
  s.encoder.noise_sigma *= k;
  s.encoder.nonlinearity_amp *= k;
  for (double& o : s.encoder.mount_offset) o *= k;
  s.pose.latency *= k;
  s.pose.noise_xy_sigma *= k;
  s.pose.noise_theta_sigma *= k;
  s.pose.jump_xy_sigma *= k;
  s.pose.jump_theta_sigma *= k;
  s.pose.dropout_duration *= k;
  for (double& f : s.traction.factor) f = from_one(f);
  s.traction.slip_noise *= k;
  s.traction.mu = k > 0.0 ? c.traction.mu / k : 0.0;
  for (double& f : s.geometry.wheel_radius_scale) f = from_one(f);
  for (double& d : s.geometry.wheel_radius_lr) d *= k;
  s.geometry.block_side_scale = from_one(c.geometry.block_side_scale);
  s.hinge.play *= k;
  return s;
}

/// The named profiles of `--profile NAME` and a config file's `profile = `:
/// "default" (SimConfig::disturbed()), "ideal" (SimConfig::ideal()) and
/// "hardware" (SimConfig::hardware()). A new profile is one more branch here
/// (and a line in profile_names()). Unknown name: *ok = false and the default profile.
inline SimConfig profile_by_name(const std::string& name, bool* ok) {
  *ok = true;
  if (name == "default") return SimConfig::disturbed();
  if (name == "ideal") return SimConfig::ideal();
  if (name == "hardware") return SimConfig::hardware();
  *ok = false;
  return SimConfig::disturbed();
}
/// The names profile_by_name() knows, for messages ("default|ideal|hardware").
inline const char* profile_names() {
  return "default|ideal|hardware";
}

}  // namespace htetro::host
