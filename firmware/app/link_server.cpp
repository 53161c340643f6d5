#include "app/link_server.hpp"

#include "app/faults.hpp"
#include "app/shape_lock.hpp"
#include "hal/probe.hpp"
#include "htetro/link/send.hpp"

namespace htetro {
namespace fw {

uint16_t link_faults(uint16_t f) {
  uint16_t out = 0;
  if (f & kFaultCommandTimeout) out |= link::fault::kWatchdog;
  if (f & kFaultMorphology) out |= link::fault::kShapeMismatch;
  if (f & kFaultEncoder) out |= link::fault::kEncoder;
  if (f & kFaultMotorBus) out |= link::fault::kMotorComms;
  if (f & kFaultMotorDriver) out |= link::fault::kOvercurrent;
  if (f & kFaultLockTimeout) out |= link::fault::kLock;
  if (f & kFaultCalibration) out |= link::fault::kCalibration;
  if (f & kFaultWatchdogReset) out |= link::fault::kWatchdogReset;
  if (f & kFaultController) out |= link::fault::kController;
  if (f & kFaultHingeStall) out |= link::fault::kHingeStall;
  return out;
}

link::RunMode link_mode(const Telemetry& t, bool handshake) {
  if (!handshake) return link::RunMode::Inactive;
  if (t.faults & kMotionBlockingFaults) return link::RunMode::Faulted;
  if (t.mode == DriveMode::Direct) return link::RunMode::DirectDrive;
  if (t.mode == DriveMode::Transform) return link::RunMode::Transform;
  const bool locked = t.lock_state == static_cast<uint8_t>(LockState::Locked) && t.lock_shape == t.active_shape;
  if (!locked) return link::RunMode::Unlocked;
  return t.mode == DriveMode::ClosedLoop ? link::RunMode::Twist : link::RunMode::Idle;
}

void to_link_telemetry(const Telemetry& in, bool handshake, link::Telemetry* out) {
  out->time_us = in.tick_start_us;
  for (uint8_t i = 0; i < 4; ++i) {
    out->steer[i] = in.beta[i];
    out->beta_d[i] = in.beta_d[i];
    out->encoder[2 * i] = in.wheel_count_left[i];
    out->encoder[2 * i + 1] = in.wheel_count_right[i];
    out->wheel_mrad[2 * i] = in.wheel_left_mrad[i];
    out->wheel_mrad[2 * i + 1] = in.wheel_right_mrad[i];
  }
  out->switches = in.switches;
  out->magnets = in.magnets;
  out->faults = link_faults(in.faults);
  out->mode = link_mode(in, handshake);
  out->shape = in.active_shape;
  uint8_t flags = 0;
  if (handshake) flags |= link::flag::kHandshake;
  if (in.lock_state == static_cast<uint8_t>(LockState::Locked)) flags |= link::flag::kLocked;
  if (in.bus_fault_modules == 0) flags |= link::flag::kMotorPower;
  if (in.params_defaulted) flags |= link::flag::kParamsDefaulted;
  out->flags = flags;
  out->overruns = in.overruns;
  out->transient = in.transient_mode;
  out->residual_rad = in.residual_rad;
  out->propulsion_scale = in.propulsion_scale;
  out->bus_refused = in.bus_refused;
  out->move = static_cast<uint8_t>((in.move_hinge & 0x3u) | ((in.move_phase & 0x7u) << 2));
  out->hinge_estimate = in.hinge_estimate;
  out->lattice = in.lattice;
}

LinkServer::LinkServer(CommandInterface& commands, hal::ByteStream& host) : commands_(commands), host_(host) {}

bool LinkServer::queue_bytes(const uint8_t* b, size_t n) {
  if (n == 0 || n > static_cast<size_t>(kTxRing - tx_used_)) {
    ++tx_dropped_;
    return false;
  }
  for (size_t i = 0; i < n; ++i) tx_[tx_head_++] = b[i];
  tx_used_ = static_cast<uint16_t>(tx_used_ + n);
  return true;
}

template <typename M>
bool LinkServer::queue(const M& m) {
  uint8_t wire[link::kMaxWireFrame];
  return queue_bytes(wire, link::encode_message_frame(m, wire, sizeof wire));
}

void LinkServer::drain() {
  while (tx_used_ > 0) {
    // Contiguous run from the tail, at most to the ring's end.
    uint16_t run = static_cast<uint16_t>(kTxRing - tx_tail_);
    if (run > tx_used_) run = tx_used_;
    if (run > 255) run = 255;
    const uint8_t took = host_.write(tx_ + tx_tail_, static_cast<uint8_t>(run));
    if (took == 0) return;
    tx_tail_ = static_cast<uint8_t>(tx_tail_ + took);
    tx_used_ = static_cast<uint16_t>(tx_used_ - took);
  }
}

link::ParseResult LinkServer::refuse(const link::ParseResult& r, CmdResult res) const {
  switch (res) {
    case CmdResult::Ok: return r;
    case CmdResult::RefusedFaulted:
    case CmdResult::RefusedCalibration: {
      Telemetry t;
      commands_.telemetry(&t);
      return link::parse_error(link::Error::FaultLatched, r.type, r.seq,
                               static_cast<uint8_t>(link_faults(t.faults) & 0xFFu));
    }
    case CmdResult::RefusedUnlocked:
    case CmdResult::RefusedMoving: {
      Telemetry t;
      commands_.telemetry(&t);
      return link::parse_error(link::Error::WrongState, r.type, r.seq,
                               static_cast<uint8_t>(link_mode(t, handshake_)));
    }
    case CmdResult::InvalidArgument: return link::parse_error(link::Error::OutOfRange, r.type, r.seq, 3);
    case CmdResult::StorageError: return link::parse_error(link::Error::Internal, r.type, r.seq, 6);
    case CmdResult::RefusedCollision: {
      Telemetry t;
      commands_.telemetry(&t);
      return link::parse_error(link::Error::NoFreeMove, r.type, r.seq, t.lattice);
    }
  }
  return link::parse_error(link::Error::Internal, r.type, r.seq, 0);
}

link::ParseResult LinkServer::execute(const link::Command& c, link::ParseResult r) {
  CmdResult res = CmdResult::Ok;
  switch (c.type) {
    case link::MsgType::Twist: {
      const BodyTwist<float> t = {c.twist.vx, c.twist.vy, c.twist.omega};
      res = commands_.set_twist(t);
      break;
    }
    case link::MsgType::IcrTwist: {
      IcrForm<float> f;
      f.gamma = c.icr_twist.gamma;
      f.speed = c.icr_twist.speed;
      f.omega = c.icr_twist.omega;
      res = commands_.set_icr(f);
      break;
    }
    case link::MsgType::Stop: res = commands_.stop(); break;
    case link::MsgType::ReleaseLock: res = commands_.release_lock(); break;
    case link::MsgType::ConfirmShape:
      res = commands_.set_active_shape(c.confirm_shape.shape);
      if (res == CmdResult::Ok) res = commands_.confirm_shape(c.confirm_shape.shape);
      break;
    case link::MsgType::SetShape: res = commands_.set_active_shape(c.set_shape.shape); break;
    case link::MsgType::DriveModule:
      res = commands_.direct_drive(c.drive_module.module, c.drive_module.left, c.drive_module.right);
      break;
    case link::MsgType::DriveAll:
      for (uint8_t m = 0; m < link::kModules && res == CmdResult::Ok; ++m) {
        res = commands_.direct_drive(m, c.drive_all.rate[2 * m], c.drive_all.rate[2 * m + 1]);
      }
      break;
    case link::MsgType::ClearFaults: res = commands_.clear_faults(); break;
    case link::MsgType::MoveHinge: res = commands_.move_hinge(c.move_hinge.hinge, c.move_hinge.target_deg); break;
    case link::MsgType::GetParam:
    case link::MsgType::SetParam: {
      const uint8_t id = c.type == link::MsgType::GetParam ? c.get_param.id : c.set_param.id;
      if (c.type == link::MsgType::SetParam) res = commands_.set_param(static_cast<ParamId>(id), c.set_param.value);
      float v = 0.0f;
      if (res == CmdResult::Ok) res = commands_.get_param(static_cast<ParamId>(id), &v);
      if (res != CmdResult::Ok) return refuse(r, res);
      queue(link::ParamValue{r.seq, id, v});
      return r;
    }
    default: return link::parse_error(link::Error::UnknownType, r.type, r.seq, 0);
  }
  if (res != CmdResult::Ok) return refuse(r, res);
  queue(link::Ack{r.seq, r.type});
  return r;
}

void LinkServer::handle_frame(const uint8_t* p, size_t n) {
  link::Command c;
  link::ParseResult r = link::parse_command(p, n, &c);
  if (r.ok() && c.type == link::MsgType::Hello) {
    const bool match = c.hello.protocol_version == protocol_;
    link::HelloReply h;
    h.seq = r.seq;
    h.protocol_version = protocol_;
    h.fw_major = HTETRO_FW_VERSION_MAJOR;
    h.fw_minor = HTETRO_FW_VERSION_MINOR;
    h.fw_patch = HTETRO_FW_VERSION_PATCH;
    h.build_id = HTETRO_FW_BUILD_ID;
    h.status = match ? link::Error::Ok : link::Error::VersionMismatch;
    handshake_ = match;
    if (match) {
      seq_.reset(r.seq);
      ++accepted_;
      last_accepted_seq_ = r.seq;
    } else {
      seq_.invalidate();
      ++rejected_;
    }
    queue(h);
    return;
  }
  if (r.ok()) {
    const link::Error e = seq_.check(r.seq);
    if (e != link::Error::Ok) {
      r = link::parse_error(e, r.type, r.seq, 0);
    } else {
      seq_.consume(r.seq);
      r = execute(c, r);
    }
  }
  if (r.ok()) {
    ++accepted_;
    last_accepted_seq_ = r.seq;
  } else {
    ++rejected_;
    queue(link::make_nack(r));
  }
}

void LinkServer::send_telemetry() {
  Telemetry t;
  commands_.telemetry(&t);
  if (sent_any_telemetry_ && t.tick_count - last_tick_ < commands_.telemetry_every_ticks()) return;
  probe(kTelemetryBegin);
  sent_any_telemetry_ = true;
  last_tick_ = t.tick_count;
  link::Telemetry m;
  to_link_telemetry(t, handshake_, &m);
  // Encoder counts positive forward: undo the motor inversion of MotorConfig
  // (the masks come with the telemetry: no float parameter reads per frame).
  const uint8_t il = t.invert_left_mask, ir = t.invert_right_mask;
  for (uint8_t i = 0; i < 4; ++i) {
    if (il & (1u << i)) m.encoder[2 * i] = -m.encoder[2 * i];
    if (ir & (1u << i)) m.encoder[2 * i + 1] = -m.encoder[2 * i + 1];
  }
  const link::FrameCounters& k = decoder_.counters();
  m.bad_frames = static_cast<uint16_t>(k.bad_frame + k.overlong);
  m.bad_crc = k.bad_crc;
  m.rejected = rejected_;
  m.last_seq = last_accepted_seq_;
  queue(m);
  probe(kTelemetryEnd);
}

void LinkServer::poll() {
  drain();
  // Bounded work per call: at most one frame handled or one telemetry
  // frame encoded, never both; bytes after a complete frame wait in the
  // receive ring for the next pass (microseconds later).
  bool handled = false;
  for (uint8_t i = 0; i < kMaxRxPerPoll && !handled; ++i) {
    const int16_t b = host_.read();
    if (b < 0) break;
    if (decoder_.feed(static_cast<uint8_t>(b)) == link::FrameStatus::Frame) {
      handle_frame(decoder_.payload(), decoder_.payload_size());
      handled = true;
    }
  }
  if (!handled &&
      (commands_.tick_count() - last_tick_ >= commands_.telemetry_every_ticks() || !sent_any_telemetry_)) {
    send_telemetry();
  }
  drain();
}

}  // namespace fw
}  // namespace htetro
