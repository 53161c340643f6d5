#include "htetro_host/link_client.hpp"

#include <cstdio>

namespace htetro::host {

namespace hl = htetro::link;

std::string fault_names(uint16_t mask) {
  std::string s;
  for (uint8_t b = 0; b < 16; ++b) {
    if (!(mask & (1u << b))) continue;
    if (!s.empty()) s += ',';
    const char* name = hl::fault_name(b);
    s += name ? std::string(name) : "bit" + std::to_string(b);
  }
  return s.empty() ? "-" : s;
}

LinkClient::LinkClient(ByteTransport& transport, LinkClientConfig config)
    : transport_(transport), config_(config), last_telemetry_(Clock::now()) {}

template <typename M>
bool LinkClient::send(const M& m, uint64_t* bytes) {
  uint8_t wire[hl::kMaxWireFrame];
  const size_t n = hl::encode_message_frame(m, wire, sizeof wire);
  if (n == 0) return false;
  if (!transport_.write(wire, n)) return false;
  stats_.bytes_tx += n;
  ++stats_.frames_tx;
  if (bytes) *bytes += n;
  return true;
}

void LinkClient::handle(const hl::Reply& r) {
  switch (r.type) {
    case hl::MsgType::Telemetry:
      telemetry_.push_back(r.telemetry);
      if (telemetry_.size() > 1000) telemetry_.pop_front();
      ++stats_.telemetry_frames;
      last_telemetry_ = Clock::now();
      break;
    case hl::MsgType::Ack:
      ++stats_.acks;
      if (waiting_ && r.ack.seq == waiting_seq_) got_reply_ = true;
      break;
    case hl::MsgType::Nack:
      ++stats_.nacks;
      nack_ = r.nack;
      if (waiting_ && r.nack.seq == waiting_seq_) got_reply_ = got_nack_ = true;
      break;
    case hl::MsgType::ParamValue:
      if (waiting_ && r.param_value.seq == waiting_seq_) {
        got_reply_ = true;
        param_value_ = r.param_value.value;
      }
      break;
    case hl::MsgType::HelloReply:
      if (waiting_ && r.hello_reply.seq == waiting_seq_) {
        got_hello_ = got_reply_ = true;
        hello_ = r.hello_reply;
      }
      break;
    default:
      break;
  }
}

LinkStatus LinkClient::poll(double timeout_s) {
  uint8_t buf[512];
  double wait = timeout_s;
  for (;;) {
    const long n = transport_.read(buf, sizeof buf, wait);
    if (n < 0) return LinkStatus::Closed;
    if (n == 0) return LinkStatus::Ok;
    stats_.bytes_rx += static_cast<uint64_t>(n);
    for (long i = 0; i < n; ++i) {
      const hl::FrameStatus st = decoder_.feed(buf[i]);
      ++frame_bytes_;
      const uint64_t frame_bytes = frame_bytes_;
      if (st != hl::FrameStatus::Pending) frame_bytes_ = 0;
      if (st == hl::FrameStatus::Frame) {
        hl::Reply r;
        if (hl::parse_reply(decoder_.payload(), decoder_.payload_size(), &r).ok()) {
          ++stats_.frames_rx;
          if (r.type == hl::MsgType::Telemetry) stats_.telemetry_bytes += frame_bytes;
          handle(r);
        } else {
          ++stats_.bad_rx;
        }
      } else if (st == hl::FrameStatus::BadCrc || st == hl::FrameStatus::BadFrame ||
                 st == hl::FrameStatus::Overlong) {
        ++stats_.bad_rx;
      }
    }
    wait = 0.0;  // drain what is there, then return
  }
}

template <typename M>
LinkStatus LinkClient::command(M m, float* param_out) {
  for (int attempt = 0; attempt < config_.attempts; ++attempt) {
    m.seq = next_seq();
    waiting_seq_ = m.seq;
    waiting_ = true;
    got_reply_ = got_nack_ = got_hello_ = false;
    if (!send(m)) {
      waiting_ = false;
      return LinkStatus::Closed;
    }
    const auto until = Clock::now() + std::chrono::duration<double>(config_.reply_timeout);
    while (!got_reply_ && Clock::now() < until) {
      const double left = std::chrono::duration<double>(until - Clock::now()).count();
      if (poll(left > 0.02 ? 0.02 : (left > 0 ? left : 0)) == LinkStatus::Closed) {
        waiting_ = false;
        return LinkStatus::Closed;
      }
    }
    waiting_ = false;
    if (got_reply_) {
      if (got_nack_) return LinkStatus::Rejected;
      if (param_out) *param_out = param_value_;
      return LinkStatus::Ok;
    }
  }
  return LinkStatus::Timeout;
}

LinkStatus LinkClient::handshake(std::string* error) {
  const LinkStatus r = command(hl::HelloCmd{0, hl::kProtocolVersion});
  if (r == LinkStatus::Timeout) {
    if (error) *error = "no answer to the handshake (is the firmware running and the baud rate right?)";
    return r;
  }
  if (r != LinkStatus::Ok) {
    if (error)
      *error = r == LinkStatus::Closed ? "the link closed during the handshake"
                                       : "handshake refused: " + nack_text();
    return r;
  }
  info_.protocol_version = hello_.protocol_version;
  info_.major = hello_.fw_major;
  info_.minor = hello_.fw_minor;
  info_.patch = hello_.fw_patch;
  info_.build_id = hello_.build_id;
  if (hello_.status != hl::Error::Ok || hello_.protocol_version != hl::kProtocolVersion) {
    if (error) {
      char b[200];
      std::snprintf(b, sizeof b,
                    "protocol version mismatch: the firmware speaks version %u, this host speaks version %u "
                    "(firmware %u.%u.%u, build %08x): update the firmware or the host",
                    hello_.protocol_version, hl::kProtocolVersion, hello_.fw_major, hello_.fw_minor,
                    hello_.fw_patch, hello_.build_id);
      *error = b;
    }
    return LinkStatus::VersionMismatch;
  }
  return LinkStatus::Ok;
}

LinkStatus LinkClient::stop() {
  return command(hl::StopCmd{0});
}
LinkStatus LinkClient::release_lock() {
  return command(hl::ReleaseLockCmd{0});
}
LinkStatus LinkClient::confirm_shape(htetro::Shape s) {
  return command(hl::ConfirmShapeCmd{0, s});
}
LinkStatus LinkClient::set_shape(htetro::Shape s) {
  return command(hl::SetShapeCmd{0, s});
}
LinkStatus LinkClient::move_hinge(uint8_t hinge, int16_t to_deg) {
  return command(hl::MoveHingeCmd{0, hinge, to_deg});
}
LinkStatus LinkClient::clear_faults(uint16_t mask) {
  return command(hl::ClearFaultsCmd{0, mask});
}
LinkStatus LinkClient::drive_module(uint8_t module, float left, float right) {
  return command(hl::DriveModuleCmd{0, module, left, right});
}
LinkStatus LinkClient::get_param(uint8_t id, float* value) {
  return command(hl::GetParamCmd{0, id}, value);
}
LinkStatus LinkClient::set_param(uint8_t id, float value, float* now_in_effect) {
  return command(hl::SetParamCmd{0, id, value}, now_in_effect);
}

LinkStatus LinkClient::send_twist(float vx, float vy, float omega) {
  ++stats_.twist_frames;
  return send(hl::TwistCmd{next_seq(), vx, vy, omega}, &stats_.twist_bytes) ? LinkStatus::Ok
                                                                            : LinkStatus::Closed;
}

std::vector<hl::Telemetry> LinkClient::take_telemetry() {
  std::vector<hl::Telemetry> v(telemetry_.begin(), telemetry_.end());
  telemetry_.clear();
  return v;
}

double LinkClient::since_telemetry() const {
  return std::chrono::duration<double>(Clock::now() - last_telemetry_).count();
}

std::string LinkClient::nack_text() const {
  char b[120];
  std::snprintf(b, sizeof b, "command 0x%02x refused: %s (detail %u)", nack_.type, error_name(nack_.error),
                nack_.detail);
  return b;
}

}  // namespace htetro::host
