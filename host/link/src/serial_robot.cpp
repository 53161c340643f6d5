#include "htetro_host/serial_robot.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <thread>

namespace htetro::host {

namespace hl = htetro::link;
namespace sm = htetro::sm;

Odometry::Odometry(htetro::Shape shape, const htetro::RobotParams<double>& params,
                   double counts_per_wheel_rev, const Pose2& start)
    : params_(params),
      geometry_(htetro::shape_geometry<double>(shape, params.block_side)),
      counts_per_rev_(counts_per_wheel_rev),
      pose_(start) {}

bool Odometry::update(const hl::Telemetry& t) {
  if (!have_last_) {
    have_last_ = true;
    last_time_us_ = t.time_us;
    for (size_t w = 0; w < hl::kWheels; ++w) last_counts_[w] = t.encoder[w];
    return false;
  }
  const double dt = static_cast<double>(static_cast<uint32_t>(t.time_us - last_time_us_)) * 1e-6;
  last_time_us_ = t.time_us;
  if (t.shape != geometry_.shape && t.mode != hl::RunMode::Transform) {
    // A transformation ended in another shape: block 2 (the anchor) kept its
    // pose, the centroid F_b's origin moved with the new geometry.
    const htetro::ShapeGeometry<double> g = htetro::shape_geometry<double>(t.shape, params_.block_side);
    const htetro::Vec2<double> b2 = htetro::body_to_world(pose_, geometry_.axis[1]);
    const htetro::Vec2<double> to_b2 = htetro::rotate(g.axis[1], pose_.theta);
    pose_.x = b2.x - to_b2.x;
    pose_.y = b2.y - to_b2.y;
    geometry_ = g;
  }
  if (t.mode == hl::RunMode::Transform) {
    // A hinge move: the anchor stands still and the body is not rigid, so
    // the rigid-body fit of the wheels means nothing; keep the counts only.
    for (size_t w = 0; w < hl::kWheels; ++w) last_counts_[w] = t.encoder[w];
    twist_ = {0.0, 0.0, 0.0};
    return false;
  }
  double dphi[hl::kWheels];
  for (size_t w = 0; w < hl::kWheels; ++w) {
    const int32_t d =
        static_cast<int32_t>(static_cast<uint32_t>(t.encoder[w]) - static_cast<uint32_t>(last_counts_[w]));
    dphi[w] = 2.0 * M_PI * static_cast<double>(d) / counts_per_rev_;  // wheel angle increment [rad]
    last_counts_[w] = t.encoder[w];
  }
  if (!(dt > 0.0) || dt > 1.0) return false;
  double phi[4], v[4];
  for (size_t i = 0; i < 4; ++i) {
    const double beta = t.beta_e4[i] != hl::kNotAvailable ? t.beta(static_cast<uint8_t>(i)) : 0.0;
    phi[i] = geometry_.alpha[i] + beta;  // wheel heading in F_b
    v[i] = htetro::module_speed_from_wheels(dphi[2 * i] / dt, dphi[2 * i + 1] / dt, params_.wheel_radius);
  }
  htetro::forward_kinematics(geometry_, phi, v, &twist_);
  pose_ = htetro::integrate_twist(pose_, twist_, dt);
  return true;
}

SerialRobot::SerialRobot(LinkClient& client, htetro::Shape shape, const htetro::RobotParams<double>& params,
                         const Pose2& start, const SerialRobotConfig& config)
    : client_(client),
      shape_(shape),
      params_(params),
      start_(start),
      config_(config),
      t0_(LinkClient::Clock::now()) {}

double SerialRobot::now() const {
  return std::chrono::duration<double>(LinkClient::Clock::now() - t0_).count();
}

LinkStatus SerialRobot::connect(std::string* error, double lock_timeout) {
  auto failed = [&](LinkStatus s, const std::string& e) {
    error_ = e;
    if (error) *error = e;
    return s;
  };
  std::string e;
  LinkStatus r = LinkStatus::Timeout;
  for (int attempt = 0; attempt < 3 && r == LinkStatus::Timeout; ++attempt) r = client_.handshake(&e);
  if (r != LinkStatus::Ok)
    return failed(r == LinkStatus::VersionMismatch ? LinkStatus::Rejected : LinkStatus::Closed, e);
  float cpr = 0.0f, gear = 0.0f;
  if (client_.get_param(static_cast<uint8_t>(hl::ParamId::CountsPerMotorRev), &cpr) != LinkStatus::Ok ||
      client_.get_param(static_cast<uint8_t>(hl::ParamId::GearRatio), &gear) != LinkStatus::Ok) {
    return failed(LinkStatus::Timeout, "cannot read the motor parameters: " + client_.nack_text());
  }
  odometry_ = std::make_unique<Odometry>(shape_, params_,
                                         static_cast<double>(cpr) * static_cast<double>(gear), start_);
  if (config_.udp_port > 0) {
    UdpPoseConfig uc;
    uc.port = config_.udp_port;
    uc.bind_address = config_.pose_bind;
    uc.sender = config_.pose_sender;
    uc.warnings = config_.notices;
    udp_ = std::make_unique<UdpPoseInput>(uc);
    if (!udp_->ok()) return failed(LinkStatus::Rejected, udp_->error());
  }
  if (client_.stop() != LinkStatus::Ok)
    return failed(LinkStatus::Timeout, "stop refused: " + client_.nack_text());
  // Latched faults are history the operator must see (watchdog reset,
  // morphology, encoder): never cleared silently.
  if (!await_telemetry(1.0)) return failed(LinkStatus::Timeout, "no telemetry from the firmware");
  const uint16_t latched = last_raw_->faults;
  if (latched != 0 && !config_.clear_faults) {
    return failed(LinkStatus::Rejected, "latched faults: " + fault_names(latched) +
                                            "; refusing to move (inspect them, then pass --clear-faults)");
  }
  if (latched != 0) {
    if (client_.clear_faults() != LinkStatus::Ok) {
      return failed(LinkStatus::Timeout, "clear-faults refused: " + client_.nack_text());
    }
    if (config_.notices)
      *config_.notices << "cleared latched faults: " << fault_names(latched) << '\n' << std::flush;
  }
  const LinkStatus s = set_shape(shape_);
  if (s != LinkStatus::Ok) return failed(s, error_);
  // Wait for the lock (switches of the shape closed, magnets on). Stop is a
  // command: sent every 100 ms it keeps the firmware's 250 ms command
  // watchdog fed while the host waits, however long the lock takes.
  const auto until = LinkClient::Clock::now() + std::chrono::duration<double>(lock_timeout);
  auto keep_alive = LinkClient::Clock::now();
  while (LinkClient::Clock::now() < until) {
    if (LinkClient::Clock::now() - keep_alive > std::chrono::milliseconds(50)) {
      keep_alive = LinkClient::Clock::now();
      if (client_.stop() != LinkStatus::Ok)
        return failed(LinkStatus::Timeout, "stop refused: " + client_.nack_text());
    }
    if (client_.poll(0.02) == LinkStatus::Closed) return failed(LinkStatus::Closed, "the link closed");
    for (const hl::Telemetry& t : client_.take_telemetry()) {
      last_raw_ = t;
      odometry_->update(t);
      if ((t.flags & hl::flag::kLocked) && t.shape == shape_ && t.mode == hl::RunMode::Idle) {
        rejected_seen_ = t.rejected;
        t0_ = LinkClient::Clock::now();
        if (udp_ && config_.fuse) estimator_ = std::make_unique<PoseEstimator>(config_.fusion, start_, 0.0);
        return LinkStatus::Ok;
      }
    }
  }
  std::string why = "the robot did not lock in shape ";
  why += htetro::shape_letter(shape_);
  if (last_raw_)
    why += std::string(" (mode ") + mode_name(last_raw_->mode) + ", faults " +
           fault_names(last_raw_->faults) + ")";
  return failed(LinkStatus::Timeout, why);
}

LinkStatus SerialRobot::set_shape(htetro::Shape shape) {
  shape_ = shape;
  if (client_.set_shape(shape) != LinkStatus::Ok)
    return fail(LinkStatus::Rejected, "set-shape refused: " + client_.nack_text());
  // Unlocked or locked in another shape: confirm (the firmware checks the switches).
  if (!last_raw_ || !(last_raw_->flags & hl::flag::kLocked) || last_raw_->shape != shape) {
    if (client_.confirm_shape(shape) != LinkStatus::Ok) {
      return fail(LinkStatus::Rejected, "confirm-shape refused: " + client_.nack_text());
    }
  }
  return LinkStatus::Ok;
}

LinkStatus SerialRobot::stop() {
  stopped_ = true;
  twist_ = {0.0f, 0.0f, 0.0f};
  const LinkStatus r = client_.stop();
  if (r == LinkStatus::Ok) return LinkStatus::Ok;
  if (r == LinkStatus::Rejected) return fail(LinkStatus::Rejected, "stop refused: " + client_.nack_text());
  return fail(LinkStatus::Timeout, "link lost: the firmware did not acknowledge Stop");
}

LinkStatus SerialRobot::move_hinge(uint8_t hinge, int16_t to_deg) {
  const LinkStatus r = client_.move_hinge(hinge, to_deg);
  if (r == LinkStatus::Ok) return LinkStatus::Ok;
  if (r == LinkStatus::Rejected)
    return fail(LinkStatus::Rejected, "move hinge refused: " + client_.nack_text());
  return fail(r == LinkStatus::Closed ? LinkStatus::Closed : LinkStatus::Timeout, "move hinge: no answer");
}

LinkStatus SerialRobot::send_twist(const htetro::BodyTwist<double>& t) {
  stopped_ = false;
  twist_ = {static_cast<float>(t.vx), static_cast<float>(t.vy), static_cast<float>(t.omega)};
  const double at = now();
  if (last_twist_sent_ > 0.0) longest_silence_ = std::max(longest_silence_, at - last_twist_sent_);
  last_twist_sent_ = at;
  if (client_.send_twist(twist_.vx, twist_.vy, twist_.omega) != LinkStatus::Ok) {
    return fail(LinkStatus::Closed, "the link closed");
  }
  return LinkStatus::Ok;
}

void SerialRobot::on_telemetry(const hl::Telemetry& t) {
  last_raw_ = t;
  const double stamp = now();
  const bool moved = odometry_ && odometry_->update(t);
  if (moved && !udp_ && stamp >= next_odom_pose_) {
    next_odom_pose_ = stamp + 1.0 / config_.odom_pose_rate_hz;
    pose_ = PoseMeasurement{stamp, odometry_->pose()};
  }
  if (odometry_ && estimator_) {
    estimator_->add_odometry(stamp, odometry_->pose());
    // No unbounded dead reckoning: fused poses only while the localiser is
    // alive; then the runner's stale-pose rule stops the robot.
    const std::optional<double> fix = estimator_->last_fix_time();
    if (fix && stamp - *fix <= config_.fusion.dead_reckoning_max && stamp >= next_odom_pose_) {
      next_odom_pose_ = stamp + 1.0 / config_.odom_pose_rate_hz;
      pose_ = PoseMeasurement{stamp, estimator_->estimate()};
    }
  }
  telemetry_ = module_telemetry_from(t, stamp, params_.wheel_radius);
}

LinkStatus SerialRobot::wait_for(double seconds) {
  const double until = now() + seconds;
  for (;;) {
    const double left = until - now();
    if (client_.poll(left > 0.0 ? left : 0.0) == LinkStatus::Closed) {
      return fail(LinkStatus::Closed, "link lost: the serial device closed");
    }
    for (const hl::Telemetry& t : client_.take_telemetry()) on_telemetry(t);
    if (udp_) {
      std::optional<PoseMeasurement> p = udp_->take(now());
      if (p && estimator_) {
        const long gated = estimator_->counts().gated;
        estimator_->add_fix(p->stamp, p->pose);
        if (estimator_->counts().gated != gated) udp_->count_jump();
      } else if (p && accept_udp_pose(*p)) {
        pose_ = p;
      }
    }
    // Judge the link's silence only on input read just now: a host stalled
    // (descheduled, stopped) between the read above and this check would
    // otherwise count its own stall as the firmware's silence while the
    // telemetry sits unread in the port.
    if (client_.telemetry_lost()) {
      if (client_.poll(0.0) == LinkStatus::Closed)
        return fail(LinkStatus::Closed, "link lost: the serial device closed");
      for (const hl::Telemetry& t : client_.take_telemetry()) on_telemetry(t);
    }
    if (client_.telemetry_lost()) {
      char b[120];
      std::snprintf(b, sizeof b, "link lost: no telemetry for %.0f ms", client_.since_telemetry() * 1e3);
      return fail(LinkStatus::Timeout, b);
    }
    if (last_raw_ && last_raw_->mode == hl::RunMode::Faulted && !recover_watchdog_trip()) {
      return fail(LinkStatus::Rejected, "the firmware faulted: " + fault_names(last_raw_->faults));
    }
    const bool transforming = last_raw_ && last_raw_->mode == hl::RunMode::Transform;
    if (!stopped_ && !transforming && now() - last_twist_sent_ >= config_.twist_resend) {
      if (send_twist({twist_.vx, twist_.vy, twist_.omega}) != LinkStatus::Ok) return LinkStatus::Closed;
    }
    if (now() >= until) return LinkStatus::Ok;
  }
}

bool SerialRobot::recover_watchdog_trip() {
  const double at = now();
  // Only the watchdog alone: any other fault (encoder, bus, lock) is the
  // robot's, not the link's, and ends the run.
  if (last_raw_->faults != hl::fault::kWatchdog) return false;
  if (at < ignore_trip_until_) return true;  // a frame sent before the ClearFaults below
  if (recovered_trips_ >= config_.watchdog_recoveries) return false;
  const double silent = at - last_twist_sent_;
  if (client_.clear_faults() != LinkStatus::Ok) return false;
  ++recovered_trips_;
  ignore_trip_until_ = now() + 0.3;  // frames in flight: telemetry every 20 ms, the pty's buffer
  if (config_.notices) {
    char b[200];
    std::snprintf(b, sizeof b,
                  "warning: link stall: the firmware's command watchdog stopped the robot (host silent "
                  "%.0f ms since its last twist); cleared, resuming (%d of at most %d)\n",
                  silent * 1e3, recovered_trips_, config_.watchdog_recoveries);
    *config_.notices << b << std::flush;
  }
  // The firmware went Idle with ClearFaults: the held twist again.
  if (!stopped_) return send_twist({twist_.vx, twist_.vy, twist_.omega}) == LinkStatus::Ok;
  return true;
}

bool SerialRobot::await_telemetry(double seconds) {
  const auto until = LinkClient::Clock::now() + std::chrono::duration<double>(seconds);
  while (LinkClient::Clock::now() < until) {
    if (client_.poll(0.02) == LinkStatus::Closed) return false;
    for (const hl::Telemetry& t : client_.take_telemetry()) {
      last_raw_ = t;
      if (odometry_) odometry_->update(t);
    }
    if (last_raw_) return true;
  }
  return false;
}

bool SerialRobot::accept_udp_pose(const PoseMeasurement& p) {
  const Pose2 odom = odometry_ ? odometry_->pose() : Pose2{};
  if (have_fix_) {
    // The motion odometry saw since the last fix, applied to that fix.
    const htetro::Vec2<double> moved =
        htetro::world_to_body(odom_at_fix_, {odom.x, odom.y});  // F_b at the fix
    const htetro::Vec2<double> at = htetro::body_to_world(fix_, moved);
    Pose2 predicted;
    predicted.x = at.x;
    predicted.y = at.y;
    predicted.theta = fix_.theta + (odom.theta - odom_at_fix_.theta);
    if (!pose_jump_ok(predicted, p.pose, config_.pose_jump_m, config_.pose_jump_rad)) {
      udp_->count_jump();
      return false;
    }
  }
  have_fix_ = true;
  fix_ = p.pose;
  odom_at_fix_ = odom;
  return true;
}

std::optional<PoseMeasurement> SerialRobot::receive_pose() {
  std::optional<PoseMeasurement> p = pose_;
  pose_.reset();
  return p;
}

std::optional<ModuleTelemetry> SerialRobot::receive_telemetry() {
  std::optional<ModuleTelemetry> t = telemetry_;
  telemetry_.reset();
  return t;
}

}  // namespace htetro::host
