// Dispatch on the type byte: a payload from the frame decoder becomes one
// typed command (firmware side) or reply (host side), or a ParseResult
// saying exactly why not. A failed parse leaves *out's body unspecified;
// out->type is only meaningful when the result is ok().
#pragma once

#include <stdint.h>
#include <string.h>

#include "htetro/link/commands.hpp"
#include "htetro/link/protocol.hpp"
#include "htetro/link/replies.hpp"
#include "htetro/link/telemetry.hpp"

namespace htetro {
namespace link {

/// One decoded host -> firmware command. Read the member named by type.
struct Command {
  MsgType type;
  union {
    HelloCmd hello;
    TwistCmd twist;
    IcrTwistCmd icr_twist;
    StopCmd stop;
    ReleaseLockCmd release_lock;
    ConfirmShapeCmd confirm_shape;
    SetShapeCmd set_shape;
    DriveModuleCmd drive_module;
    DriveAllCmd drive_all;
    ClearFaultsCmd clear_faults;
    GetParamCmd get_param;
    SetParamCmd set_param;
    MoveHingeCmd move_hinge;
  };
};

/// One decoded firmware -> host message. Read the member named by type.
struct Reply {
  MsgType type;
  union {
    HelloReply hello_reply;
    Ack ack;
    Nack nack;
    ParamValue param_value;
    Telemetry telemetry;
  };
};

/// Firmware side: parses a frame payload into *out. Every failure carries
/// the error and detail to NACK with (make_nack); sequence checks are the
/// caller's (sequence.hpp). An empty payload is BadLength.
inline ParseResult parse_command(const uint8_t* p, size_t n, Command* out) {
  if (n < 1) return parse_error(Error::BadLength, 0, 0, 3);
  ParseResult r;
  out->type = static_cast<MsgType>(p[0]);
  switch (out->type) {
    case MsgType::Hello:
      r = decode(p, n, &out->hello);
      break;
    case MsgType::Twist:
      r = decode(p, n, &out->twist);
      break;
    case MsgType::IcrTwist:
      r = decode(p, n, &out->icr_twist);
      break;
    case MsgType::Stop:
      r = decode(p, n, &out->stop);
      break;
    case MsgType::ReleaseLock:
      r = decode(p, n, &out->release_lock);
      break;
    case MsgType::ConfirmShape:
      r = decode(p, n, &out->confirm_shape);
      break;
    case MsgType::SetShape:
      r = decode(p, n, &out->set_shape);
      break;
    case MsgType::DriveModule:
      r = decode(p, n, &out->drive_module);
      break;
    case MsgType::DriveAll:
      r = decode(p, n, &out->drive_all);
      break;
    case MsgType::ClearFaults:
      r = decode(p, n, &out->clear_faults);
      break;
    case MsgType::GetParam:
      r = decode(p, n, &out->get_param);
      break;
    case MsgType::SetParam:
      r = decode(p, n, &out->set_param);
      break;
    case MsgType::MoveHinge:
      r = decode(p, n, &out->move_hinge);
      break;
    default:
      r = parse_error(Error::UnknownType, p[0], detail::seq_of(p, n), 0);
      break;
  }
  return r;
}

/// Host side: parses a frame payload from the firmware into *out.
inline ParseResult parse_reply(const uint8_t* p, size_t n, Reply* out) {
  if (n < 1) return parse_error(Error::BadLength, 0, 0, 3);
  ParseResult r;
  out->type = static_cast<MsgType>(p[0]);
  switch (out->type) {
    case MsgType::HelloReply:
      r = decode(p, n, &out->hello_reply);
      break;
    case MsgType::Ack:
      r = decode(p, n, &out->ack);
      break;
    case MsgType::Nack:
      r = decode(p, n, &out->nack);
      break;
    case MsgType::ParamValue:
      r = decode(p, n, &out->param_value);
      break;
    case MsgType::Telemetry:
      r = decode(p, n, &out->telemetry);
      break;
    default:
      r = parse_error(Error::UnknownType, p[0], detail::seq_of(p, n), 0);
      break;
  }
  return r;
}

}  // namespace link
}  // namespace htetro
