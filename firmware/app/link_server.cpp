#include "app/link_server.hpp"

#include "app/shape_lock.hpp"
#include "hal/probe.hpp"
#include "htetro/link/send.hpp"

namespace htetro {
namespace fw {

namespace {
/// OutOfRange from the firmware's own checks (direct calls only: the parser
/// catches what the wire can carry) names the first argument's offset.
constexpr uint8_t kOutOfRangeDetail = 3;
}  // namespace

namespace {
/// The compiler must not move the ring's byte stores past the head store
/// that publishes them to the stream's interrupt.
inline void memory_barrier() {
#if defined(__GNUC__)
  __asm__ __volatile__("" ::: "memory");
#endif
}
}  // namespace

LinkServer::LinkServer(CommandInterface& commands, hal::ByteStream& host) : commands_(commands), host_(host) {
  stream_drains_ = host_.attach_tx_ring(&ring_);
}

bool LinkServer::reserve(size_t payload_size) {
  const uint8_t free_bytes = static_cast<uint8_t>(kTxCapacity - tx_pending());
  if (payload_size == 0 || payload_size > link::kMaxPayload ||
      link::max_wire_size(payload_size) > free_bytes) {
    ++tx_dropped_;
    return false;
  }
  return true;
}

void LinkServer::publish(uint8_t head) {
  memory_barrier();
  ring_.head = head;
  if (stream_drains_) host_.tx_ring_written();
}

template <typename M>
bool LinkServer::queue(const M& m) {
  uint8_t payload[link::kMaxPayload];
  const size_t n = link::encode(m, payload, sizeof payload);
  if (!reserve(n)) return false;
  const uint8_t head = ring_.head;
  publish(static_cast<uint8_t>(head + link::encode_frame_ring(payload, n, ring_.buf, head)));
  return true;
}

void LinkServer::drain() {
  for (;;) {
    const uint8_t tail = ring_.tail;
    const uint8_t used = static_cast<uint8_t>(ring_.head - tail);
    if (used == 0) return;
    // Contiguous run from the tail, at most to the ring's end.
    const uint16_t to_end = static_cast<uint16_t>(kTxRing - tail);
    const uint8_t run = to_end < used ? static_cast<uint8_t>(to_end) : used;
    const uint8_t took = host_.write(ring_.buf + tail, run);
    if (took == 0) return;
    ring_.tail = static_cast<uint8_t>(tail + took);
  }
}

link::ParseResult LinkServer::refuse(const link::ParseResult& r, link::Error res) const {
  // The NACK detail of each refusal the firmware makes (docs/protocol.md, "Error codes").
  link::Telemetry t;
  commands_.telemetry(&t);
  uint8_t detail = 0;
  switch (res) {
    case link::Error::Ok:
      return r;
    case link::Error::FaultLatched:
      detail = static_cast<uint8_t>(t.faults & 0xFFu);
      break;
    case link::Error::WrongState:
      detail = static_cast<uint8_t>(handshake_ ? t.mode : link::RunMode::Inactive);
      break;
    case link::Error::OutOfRange:
      detail = kOutOfRangeDetail;
      break;
    case link::Error::Internal:
      detail = link::kInternalStorage;
      break;
    case link::Error::NoFreeMove:
      detail = t.lattice;
      break;
    default:
      break;
  }
  return link::parse_error(res, r.type, r.seq, detail);
}

link::ParseResult LinkServer::execute(const link::Command& c, link::ParseResult r) {
  link::Error res = link::Error::Ok;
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
    case link::MsgType::Stop:
      res = commands_.stop();
      break;
    case link::MsgType::ReleaseLock:
      res = commands_.release_lock();
      break;
    case link::MsgType::ConfirmShape:
      res = commands_.set_active_shape(c.confirm_shape.shape);
      if (res == link::Error::Ok) res = commands_.confirm_shape(c.confirm_shape.shape);
      break;
    case link::MsgType::SetShape:
      res = commands_.set_active_shape(c.set_shape.shape);
      break;
    case link::MsgType::DriveModule:
      res = commands_.direct_drive(c.drive_module.module, c.drive_module.left, c.drive_module.right);
      break;
    case link::MsgType::DriveAll:
      for (uint8_t m = 0; m < link::kModules && res == link::Error::Ok; ++m) {
        res = commands_.direct_drive(m, c.drive_all.rate[2 * m], c.drive_all.rate[2 * m + 1]);
      }
      break;
    case link::MsgType::ClearFaults:
      res = commands_.clear_faults();
      break;
    case link::MsgType::MoveHinge:
      res = commands_.move_hinge(c.move_hinge.hinge, c.move_hinge.target_deg);
      break;
    case link::MsgType::GetParam:
    case link::MsgType::SetParam: {
      const uint8_t id = c.type == link::MsgType::GetParam ? c.get_param.id : c.set_param.id;
      if (c.type == link::MsgType::SetParam)
        res = commands_.set_param(static_cast<ParamId>(id), c.set_param.value);
      float v = 0.0f;
      if (res == link::Error::Ok) res = commands_.get_param(static_cast<ParamId>(id), &v);
      if (res != link::Error::Ok) return refuse(r, res);
      queue(link::ParamValue{r.seq, id, v});
      return r;
    }
    default:
      return link::parse_error(link::Error::UnknownType, r.type, r.seq, 0);
  }
  if (res != link::Error::Ok) return refuse(r, res);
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
  probe(kTelemetryBegin);
  sent_any_telemetry_ = true;
  last_tick_ = commands_.tick_count();
  // One frame, filled in place in its wire units: the firmware's fields,
  // then the link's own (the handshake, the counters); encoding copies bytes.
  link::Telemetry m;
  commands_.telemetry(&m);
  if (handshake_) {
    m.flags = static_cast<uint8_t>(m.flags | link::flag::kHandshake);
  } else {
    m.mode = link::RunMode::Inactive;
  }
  const link::FrameCounters& k = decoder_.counters();
  m.bad_frames = static_cast<uint16_t>(k.bad_frame + k.overlong);
  m.bad_crc = k.bad_crc;
  m.rejected = rejected_;
  m.last_seq = last_accepted_seq_;
  if (reserve(link::kTelemetrySize)) {
    const uint8_t head = ring_.head;
    publish(static_cast<uint8_t>(head + link::encode_telemetry_frame_ring(m, ring_.buf, head)));
  }
  probe(kTelemetryEnd);
}

void LinkServer::poll() {
  if (!stream_drains_) drain();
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
  if (!handled) {
    // A frame can only fall due on a new tick: one check a tick
    // (poll_when_needed skips the passes in between).
    const uint32_t now = commands_.tick_count();
    if (now != checked_tick_) {
      if (now - last_tick_ >= commands_.telemetry_every_ticks() || !sent_any_telemetry_) send_telemetry();
      checked_tick_ = now;
    }
  }
  if (!stream_drains_) drain();
}

}  // namespace fw
}  // namespace htetro
