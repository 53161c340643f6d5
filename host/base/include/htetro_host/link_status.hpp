// The outcome of a command to the robot, the same for the link client
// (LinkClient) and every robot (RobotInterface): whether the firmware took
// it, refused it, or could not be reached. Why a command was refused is in
// the wire's words (link::Error): LinkClient::nack(), RobotInterface::last_error().
#pragma once

#include <cstdint>

namespace htetro::host {

enum class LinkStatus : uint8_t {
  Ok = 0,
  Closed = 1,           ///< transport closed or failed
  Timeout = 2,          ///< no reply within the reply timeout x attempts, or no telemetry
  Rejected = 3,         ///< the firmware (or the robot) refused the command
  VersionMismatch = 4,  ///< the firmware speaks another protocol version
};

}  // namespace htetro::host
