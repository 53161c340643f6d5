// libFuzzer target: the frame decoder and both message parsers.
//
// Properties checked on every input (abort() on violation, so the fuzzer
// reports it):
//  1. the input streamed byte by byte through FrameDecoder never yields a
//     payload larger than kMaxPayload;
//  2. every payload that parses (as a command or a reply) re-encodes to the
//     same bytes: nothing is invented or lost by decode, and encode/decode
//     agree on every layout;
//  3. the input itself, framed with encode_frame and decoded, comes back
//     unchanged (when it fits in a frame).
// Sanitizers (address, undefined) catch any out-of-bounds read or UB.
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "htetro/link/link.hpp"

namespace hl = htetro::link;

namespace {

void check(bool ok) {
  if (!ok) abort();
}

template <typename M>
void reencode_equals(const M& m, const uint8_t* p, size_t n) {
  uint8_t buf[hl::kMaxPayload];
  const size_t k = encode(m, buf, sizeof buf);
  check(k == n && memcmp(buf, p, n) == 0);
}

void check_command(const uint8_t* p, size_t n) {
  hl::Command c;
  const hl::ParseResult r = hl::parse_command(p, n, &c);
  if (!r.ok()) {
    check(r.error != hl::Error::Ok);
    return;
  }
  switch (c.type) {
    case hl::MsgType::Hello:
      reencode_equals(c.hello, p, n);
      break;
    case hl::MsgType::Twist:
      check(hl::is_finite(c.twist.vx) && hl::is_finite(c.twist.vy) && hl::is_finite(c.twist.omega));
      reencode_equals(c.twist, p, n);
      break;
    case hl::MsgType::IcrTwist:
      reencode_equals(c.icr_twist, p, n);
      break;
    case hl::MsgType::Stop:
      reencode_equals(c.stop, p, n);
      break;
    case hl::MsgType::ReleaseLock:
      reencode_equals(c.release_lock, p, n);
      break;
    case hl::MsgType::ConfirmShape:
      check(static_cast<uint8_t>(c.confirm_shape.shape) < htetro::kShapeCount);
      reencode_equals(c.confirm_shape, p, n);
      break;
    case hl::MsgType::SetShape:
      reencode_equals(c.set_shape, p, n);
      break;
    case hl::MsgType::DriveModule:
      check(c.drive_module.module < hl::kModules);
      reencode_equals(c.drive_module, p, n);
      break;
    case hl::MsgType::DriveAll:
      reencode_equals(c.drive_all, p, n);
      break;
    case hl::MsgType::ClearFaults:
      reencode_equals(c.clear_faults, p, n);
      break;
    case hl::MsgType::GetParam:
      reencode_equals(c.get_param, p, n);
      break;
    case hl::MsgType::SetParam:
      check(hl::check_param_value(c.set_param.id, c.set_param.value) == hl::Error::Ok);
      reencode_equals(c.set_param, p, n);
      break;
    case hl::MsgType::MoveHinge:
      check(c.move_hinge.hinge < 3);
      check(c.move_hinge.target_deg == 0 || c.move_hinge.target_deg == 90 || c.move_hinge.target_deg == 180);
      reencode_equals(c.move_hinge, p, n);
      break;
    default:
      check(false);
  }
}

void check_reply(const uint8_t* p, size_t n) {
  hl::Reply m;
  const hl::ParseResult r = hl::parse_reply(p, n, &m);
  if (!r.ok()) return;
  switch (m.type) {
    case hl::MsgType::HelloReply:
      reencode_equals(m.hello_reply, p, n);
      break;
    case hl::MsgType::Ack:
      reencode_equals(m.ack, p, n);
      break;
    case hl::MsgType::Nack:
      reencode_equals(m.nack, p, n);
      break;
    case hl::MsgType::ParamValue:
      reencode_equals(m.param_value, p, n);
      break;
    case hl::MsgType::Telemetry:
      reencode_equals(m.telemetry, p, n);
      break;
    default:
      check(false);
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  hl::FrameDecoder d;
  for (size_t i = 0; i < size; ++i) {
    if (d.feed(data[i]) != hl::FrameStatus::Frame) continue;
    check(d.payload_size() >= 1 && d.payload_size() <= hl::kMaxPayload);
    check_command(d.payload(), d.payload_size());
    check_reply(d.payload(), d.payload_size());
  }
  // The raw input as a payload, too: the parsers see unframed bytes directly.
  check_command(data, size);
  check_reply(data, size);

  if (size >= 1 && size <= hl::kMaxPayload) {
    uint8_t wire[hl::kMaxWireFrame];
    const size_t n = hl::encode_frame(data, size, wire, sizeof wire);
    check(n > 0 && n <= hl::max_wire_size(size));
    hl::FrameDecoder d2;
    hl::FrameStatus s = hl::FrameStatus::Pending;
    for (size_t i = 0; i < n; ++i) {
      s = d2.feed(wire[i]);
      check(i + 1 == n || s == hl::FrameStatus::Pending);
    }
    check(s == hl::FrameStatus::Frame && d2.payload_size() == size && memcmp(d2.payload(), data, size) == 0);
  }
  return 0;
}
