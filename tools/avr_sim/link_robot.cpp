#include "link_robot.hpp"

#include <cmath>

namespace htetro::avrsim {

namespace hl = htetro::link;

FirmwareLink::FirmwareLink(AvrSim& sim) : sim_(sim) {
  sim_.on_host_byte = [this](uint8_t b) { on_byte(b); };
}

void FirmwareLink::on_byte(uint8_t b) {
  if (rx_.feed(b) != hl::FrameStatus::Frame) return;
  hl::Reply r;
  if (!hl::parse_reply(rx_.payload(), rx_.payload_size(), &r).ok()) return;
  switch (r.type) {
    case hl::MsgType::Telemetry:
      telemetry_ = r.telemetry;
      ++telemetry_count_;
      telemetry_time_ = sim_.time_s();
      break;
    case hl::MsgType::HelloReply: answers_[r.hello_reply.seq] = r; break;
    case hl::MsgType::Ack: answers_[r.ack.seq] = r; break;
    case hl::MsgType::Nack: answers_[r.nack.seq] = r; break;
    case hl::MsgType::ParamValue: answers_[r.param_value.seq] = r; break;
    default: break;
  }
}

bool FirmwareLink::wait_answer(uint16_t seq, double timeout, hl::Error* nack) {
  const double end = sim_.time_s() + timeout;
  while (sim_.time_s() < end) {
    auto it = answers_.find(seq);
    if (it != answers_.end()) {
      const hl::Reply r = it->second;
      answers_.erase(it);
      if (r.type == hl::MsgType::Nack) {
        if (nack) *nack = static_cast<hl::Error>(r.nack.error);
        return false;
      }
      if (r.type == hl::MsgType::HelloReply) return r.hello_reply.status == hl::Error::Ok;
      return true;
    }
    if (!sim_.run_for_us(1000)) return false;
  }
  return false;
}

bool FirmwareLink::wait_telemetry(double timeout) {
  const uint64_t n = telemetry_count_;
  const double end = sim_.time_s() + timeout;
  while (sim_.time_s() < end) {
    if (telemetry_count_ > n) return true;
    if (!sim_.run_for_us(1000)) return false;
  }
  return false;
}

bool FirmwareLink::connect(htetro::Shape shape, std::string* why) {
  // Let the firmware boot (RoboClaw setup, watchdog armed).
  sim_.run_for_us(100000);
  const uint8_t flush = 0;
  sim_.host_write(&flush, 1);
  bool hello = false;
  for (int k = 0; k < 5 && !hello; ++k) {
    hello = wait_answer(send(hl::HelloCmd{0, hl::kProtocolVersion}), 0.2);
  }
  if (!hello) {
    *why = "no HelloReply from the firmware";
    return false;
  }
  hl::Error e = hl::Error::Ok;
  hl::ConfirmShapeCmd c{};
  c.shape = shape;
  if (!wait_answer(send(c), 0.2, &e)) {
    *why = "ConfirmShape refused (error " + std::to_string(static_cast<int>(e)) + ")";
    return false;
  }
  const double end = sim_.time_s() + 3.0;
  while (sim_.time_s() < end) {
    if (!wait_telemetry(0.1)) continue;
    if (telemetry_->flags & hl::flag::kLocked) return true;
  }
  *why = "the shape lock did not engage";
  return false;
}

LinkRobot::LinkRobot(FirmwareLink& link, const htetro::host::PoseSensorConfig& pose, uint64_t seed)
    : link_(link), pose_(pose, seed), t0_(link.sim().time_s()) {
  pose_.update(0.0, link_.sim().plant().pose());
}

double LinkRobot::now() const { return link_.sim().time_s() - t0_; }

htetro::host::LinkStatus LinkRobot::set_shape(htetro::Shape) { return htetro::host::LinkStatus::Rejected; }

htetro::host::LinkStatus LinkRobot::send_twist(const htetro::BodyTwist<double>& t) {
  twist_ = t;
  hl::TwistCmd c{};
  c.vx = static_cast<float>(t.vx);
  c.vy = static_cast<float>(t.vy);
  c.omega = static_cast<float>(t.omega);
  link_.send(c);
  last_sent_ = now();
  return htetro::host::LinkStatus::Ok;
}

std::optional<htetro::host::PoseMeasurement> LinkRobot::receive_pose() { return pose_.take(); }

std::optional<htetro::host::ModuleTelemetry> LinkRobot::receive_telemetry() {
  if (link_.telemetry_count() == seen_telemetry_ || !link_.telemetry()) return std::nullopt;
  seen_telemetry_ = link_.telemetry_count();
  const hl::Telemetry& t = *link_.telemetry();
  htetro::host::ModuleTelemetry m;
  m.stamp = link_.telemetry_time() - t0_;
  const double rw = htetro::RobotParams<double>().wheel_radius;
  for (size_t i = 0; i < 4; ++i) {
    m.beta[i] = t.steer[i];
    m.beta_d[i] = t.beta_d[i];
    m.wheel_left[i] = t.wheel_rate[2 * i];
    m.wheel_right[i] = t.wheel_rate[2 * i + 1];
    m.speed[i] = rw * 0.5 * (m.wheel_left[i] + m.wheel_right[i]);
  }
  m.mode = t.transient;
  m.residual_rad = t.residual_rad;
  m.propulsion_scale = t.propulsion_scale;
  return m;
}

htetro::host::LinkStatus LinkRobot::wait_for(double seconds) {
  const long ms = std::max(1L, std::lround(seconds * 1000.0));
  for (long k = 0; k < ms; ++k) {
    // The host repeats its twist every control tick (docs/protocol.md, Timing).
    if (last_sent_ >= 0.0 && now() - last_sent_ >= 0.02) send_twist(twist_);
    if (!link_.sim().run_for_us(1000)) return htetro::host::LinkStatus::Closed;
    pose_.update(now(), link_.sim().plant().pose());
  }
  return htetro::host::LinkStatus::Ok;
}

}  // namespace htetro::avrsim
