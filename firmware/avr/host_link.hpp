// INTEGRATION POINT for the host wire protocol (issue "link", another
// engineer, common/include/htetro/link/). The protocol decoder goes here:
// read frames from the host ByteStream (USB Serial, 115200 8N1), call the
// typed CommandInterface (app/command_interface.hpp), write replies and
// telemetry (CommandInterface::telemetry) back. Non-blocking, called once
// per main-loop pass.
//
// Until the protocol lands this only drains received bytes so the receive
// ring never overflows; the robot stays stopped (no command reaches it, the
// command watchdog holds it), which is the safe default.
#pragma once

#include "app/command_interface.hpp"
#include "hal/byte_stream.hpp"

namespace htetro {
namespace fw {

inline void host_link_poll(hal::ByteStream& host, CommandInterface& commands) {
  (void)commands;
  while (host.read() >= 0) {
  }
}

}  // namespace fw
}  // namespace htetro
