#include "htetro_sim/sim_robot.hpp"

#include <cmath>

#include "htetro/link/param_binding.hpp"
#include "htetro_sim/steering_calibration.hpp"

namespace htetro::host {

namespace {

constexpr double kTwistResend = 0.1;   ///< [s], as SerialRobot (watchdog 0.25 s)
constexpr double kLockTimeout = 3.0;   ///< [s] of simulated time
constexpr int kPollsPerStep = 2;       ///< main-loop passes per physics step (as htetro-fw-sim)
constexpr int kCalibrationTicks = 50;  ///< ticks averaged by the boot calibration (1 s)

/// The firmware's refusal in the wire's words, with the state it names:
/// "refused: WrongState (mode Twist)", "refused: NoFreeMove (the blocks would collide)".
std::string refusal_text(const fw::Firmware& firmware, link::Error r) {
  std::string s = std::string("refused: ") + link::error_name(r);
  if (r == link::Error::WrongState) {
    s += std::string(" (mode ") + link::mode_name(firmware.link_mode()) + ")";
  } else if (r == link::Error::NoFreeMove) {
    s += " (the blocks would collide)";
  }
  return s;
}

}  // namespace

SimRobot::SimRobot(htetro::Shape shape, const htetro::RobotParams<double>& params, const SimConfig& config,
                   const Pose2& start)
    : config_(config),
      params_(params),
      board_(shape, params, config, start),
      firmware_(board_.hal(), board_.encoder()),
      pose_sensor_(config.pose, config.seed),
      geometry_(htetro::shape_geometry<double>(shape, params.block_side)),
      geometry_shape_(shape) {
  firmware_.begin();
  for (uint8_t id = 0; id < link::kParamIdLimit; ++id) {
    float v = 0.0f;
    if (!link::read_robot_param(params, id, &v)) continue;
    float now_v = 0.0f;
    if (firmware_.get_param(static_cast<link::ParamId>(id), &now_v) == link::Error::Ok && now_v == v)
      continue;
    const link::Error r = firmware_.set_param(static_cast<link::ParamId>(id), v);
    if (r != link::Error::Ok)
      error_ = std::string("parameter ") + link::param_name(id) + " " + refusal_text(firmware_, r);
  }
  if (config.encoder.calibrate) {  // the modules stand at beta = 0 (PlantDevices' start)
    const sim::SteeringCalibration cal = sim::calibrate_steering_offsets(
        firmware_, [this] { physics_step(); }, {0.0, 0.0, 0.0, 0.0}, kCalibrationTicks);
    if (cal.result != link::Error::Ok && error_.empty()) {
      error_ = std::string("steering calibration ") + refusal_text(firmware_, cal.result);
    }
  }
  set_shape(shape);
  // Wait for the lock, feeding the watchdog with Stop as `htetro track` does.
  double keep_alive = 0.0;
  while (board_.time() < kLockTimeout && !firmware_.lock().locked_in(shape)) {
    if (board_.time() - keep_alive >= kTwistResend) {
      keep_alive = board_.time();
      firmware_.stop();
    }
    physics_step();
  }
  if (!firmware_.lock().locked_in(shape) && error_.empty()) {
    error_ = std::string("the simulated robot did not lock in shape ") + htetro::shape_letter(shape);
  }
  t0_ = board_.time();
  last_tick_ = firmware_.tick_count();
  pose_sensor_.update(0.0, plant().pose());
}

LinkStatus SimRobot::set_shape(htetro::Shape shape) {
  link::Error r = firmware_.set_active_shape(shape);
  if (r == link::Error::Ok && !firmware_.lock().locked_in(shape)) r = firmware_.confirm_shape(shape);
  if (r != link::Error::Ok) {
    error_ = std::string("set-shape ") + refusal_text(firmware_, r);
    return LinkStatus::Rejected;
  }
  geometry_ = htetro::shape_geometry<double>(shape, params_.block_side);
  geometry_shape_ = shape;
  return LinkStatus::Ok;
}

LinkStatus SimRobot::stop() {
  twist_ = {0.0f, 0.0f, 0.0f};
  firmware_.stop();
  return LinkStatus::Ok;
}

LinkStatus SimRobot::move_hinge(uint8_t hinge, int16_t to_deg) {
  const link::Error r = firmware_.move_hinge(hinge, to_deg);
  if (r != link::Error::Ok) {
    error_ = std::string("move hinge ") + std::to_string(hinge + 1) + " to " + std::to_string(to_deg) +
             " deg " + refusal_text(firmware_, r);
    return LinkStatus::Rejected;
  }
  return LinkStatus::Ok;
}

LinkStatus SimRobot::send_twist(const htetro::BodyTwist<double>& t) {
  twist_ = {static_cast<float>(t.vx), static_cast<float>(t.vy), static_cast<float>(t.omega)};
  return send_held_twist();
}

LinkStatus SimRobot::send_held_twist() {
  last_twist_sent_ = now();
  const link::Error r = firmware_.set_twist(twist_);
  if (r != link::Error::Ok) {
    error_ = std::string("twist ") + refusal_text(firmware_, r);
    return LinkStatus::Rejected;
  }
  return LinkStatus::Ok;
}

std::optional<PoseMeasurement> SimRobot::receive_pose() {
  return pose_sensor_.take();
}

std::optional<ModuleTelemetry> SimRobot::receive_telemetry() {
  std::optional<ModuleTelemetry> t = telemetry_;
  telemetry_.reset();
  return t;
}

void SimRobot::physics_step() {
  board_.advance(config_.physics_dt);
  for (int k = 0; k < kPollsPerStep; ++k) firmware_.poll();
}

void SimRobot::on_tick() {
  const link::Telemetry frame = link_telemetry();
  fw::Diagnostics d{};
  firmware_.diagnostics(&d);
  ModuleTelemetry t = module_telemetry_from(frame, now(), params_.wheel_radius);
  // The firmware measures the commanded non-concurrency one tick in ten and
  // only as an angle; the host measures it in metres on every tick, from the
  // heading the core commanded for the end of this tick (as the core's own
  // residual measures it): measured angle plus one tick of steering rate.
  double phi[4];
  bool use[4];
  for (size_t i = 0; i < 4; ++i) {
    // The heading that reaches the wheels for the end of this tick: measured
    // angle plus one tick of the steering rate the supervisor's output
    // carries, the core's rate plus what the supervisor changed in the
    // wheels' difference (r_w (dR - dL) / (2 d); the body yaw rate is the
    // same in both and cancels).
    const fw::WheelRates& asked = firmware_.core_target();
    const double changed =
        ((frame.wheel_mrad[2 * i + 1] - frame.wheel_mrad[2 * i]) - (asked.right[i] - asked.left[i])) * 1e-3 *
        params_.wheel_radius / (2.0 * params_.wheel_to_centre);
    const double rate =
        static_cast<double>(d.beta_dot[i]) + (firmware_.mode() == link::RunMode::Twist ? changed : 0.0);
    phi[i] = geometry_.alpha[i] + t.beta(i) + rate / config_.firmware_rate_hz;
    use[i] = std::fabs(t.speed[i]) > 1e-6;
  }
  const htetro::Concurrency<double> c =
      htetro::normals_concurrency(geometry_, phi, use, params_.parallel_tolerance);
  t.residual_m = c.residual_m;
  t.residual_rad = c.residual_rad;
  if (frame.shape != geometry_shape_) {  // a transformation ended in another shape
    geometry_shape_ = frame.shape;
    geometry_ = htetro::shape_geometry<double>(frame.shape, params_.block_side);
  }
  telemetry_ = t;
}

LinkStatus SimRobot::wait_for(double seconds) {
  const long steps = std::lround(seconds / config_.physics_dt);
  for (long k = 0; k < steps; ++k) {
    if (firmware_.mode() == link::RunMode::Twist && now() - last_twist_sent_ >= kTwistResend - 1e-9) {
      if (send_held_twist() != LinkStatus::Ok) return LinkStatus::Rejected;
    }
    physics_step();
    pose_sensor_.update(now(), plant().pose());
    if (firmware_.tick_count() != last_tick_) {
      last_tick_ = firmware_.tick_count();
      on_tick();
    }
    if (firmware_.faults() != 0) {
      error_ = "the firmware latched faults 0x" + std::to_string(firmware_.faults());
      return LinkStatus::Rejected;
    }
  }
  return LinkStatus::Ok;
}

link::Telemetry SimRobot::link_telemetry() const {
  link::Telemetry t{};
  firmware_.telemetry(&t);
  t.flags = static_cast<uint8_t>(t.flags | link::flag::kHandshake);  // the in-process link is always up
  return t;
}

}  // namespace htetro::host
