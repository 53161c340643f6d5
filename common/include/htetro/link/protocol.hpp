// Protocol constants shared by the host and the firmware: version, message
// types, flag bits and payload sizes (error codes, run modes and fault bits:
// vocabulary.hpp).
// Byte layouts are in docs/protocol.md; the codecs are commands.hpp,
// replies.hpp and telemetry.hpp.
#pragma once

#include <stdint.h>
#include <string.h>  // size_t

#include "htetro/link/vocabulary.hpp"

namespace htetro {
namespace link {

/// Bumped on any change of a byte layout or of a rule in docs/protocol.md.
/// 2: telemetry grew beta_d, transient mode, residual and propulsion scale
/// (91 bytes), wheel_rate is the commanded rate; fault bits 9..11; one
/// parameter table with the firmware's ids.
/// 3: telemetry grew bus_refused, the hinge-move state, the hinge estimate
/// and the lattice state (96 bytes); MoveHinge (0x0D); RunMode Transform;
/// error NoFreeMove; fault bit 12 (hinge stalled).
constexpr uint16_t kProtocolVersion = 3;

/// First payload byte. Host -> firmware types are 0x01..0x7F, firmware ->
/// host types 0x81..0xFF.
enum class MsgType : uint8_t {
  // host -> firmware
  Hello = 0x01,
  Twist = 0x02,
  IcrTwist = 0x03,
  Stop = 0x04,
  ReleaseLock = 0x05,
  ConfirmShape = 0x06,
  SetShape = 0x07,
  DriveModule = 0x08,
  DriveAll = 0x09,
  ClearFaults = 0x0A,
  GetParam = 0x0B,
  SetParam = 0x0C,
  MoveHinge = 0x0D,
  // firmware -> host
  HelloReply = 0x81,
  Ack = 0x82,
  Nack = 0x83,
  ParamValue = 0x84,
  Telemetry = 0x85,
};

// Error, RunMode and the fault bits: vocabulary.hpp.

/// Telemetry flags byte.
namespace flag {
constexpr uint8_t kHandshake = 1u << 0;   ///< a Hello with the right version was accepted
constexpr uint8_t kLocked = 1u << 1;      ///< hinge magnets engaged
constexpr uint8_t kMotorPower = 1u << 2;  ///< motor drivers enabled
/// The parameter block in EEPROM was corrupt or of another version at boot:
/// the firmware runs on its default parameters (cleared by the next SetParam).
constexpr uint8_t kParamsDefaulted = 1u << 3;
}  // namespace flag

/// Module index meaning "all modules" is not used: DriveAll carries all eight rates.
constexpr uint8_t kModules = 4;
constexpr uint8_t kWheels = 8;  ///< wheel w = 2 * module + (0 left, 1 right)

// Payload sizes, type byte included [bytes].
constexpr size_t kHelloSize = 5;
constexpr size_t kTwistSize = 15;
constexpr size_t kIcrTwistSize = 15;
constexpr size_t kStopSize = 3;
constexpr size_t kReleaseLockSize = 3;
constexpr size_t kConfirmShapeSize = 4;
constexpr size_t kSetShapeSize = 4;
constexpr size_t kDriveModuleSize = 12;
constexpr size_t kDriveAllSize = 35;
constexpr size_t kClearFaultsSize = 5;
constexpr size_t kGetParamSize = 4;
constexpr size_t kSetParamSize = 8;
constexpr size_t kMoveHingeSize = 6;
constexpr size_t kHelloReplySize = 13;
constexpr size_t kAckSize = 4;
constexpr size_t kNackSize = 6;
constexpr size_t kParamValueSize = 8;
constexpr size_t kTelemetrySize = 96;

/// Sanity bounds the parser enforces on commands; the firmware clamps further
/// to the robot's limits (RobotParams).
constexpr float kMaxLinearSpeed = 5.0f;  ///< |vx|, |vy|, |V| [m/s]
constexpr float kMaxYawRate = 10.0f;     ///< |omega| [rad/s]
constexpr float kMaxWheelRate = 30.0f;   ///< |direct-drive wheel rate| [rad/s]
constexpr float kMaxGamma = 1.5708f;     ///< |gamma| of the ICR form, pi/2 rounded up [rad]

/// Outcome of decoding one payload: what was rejected and why. type and seq
/// are filled as far as the payload allowed (seq = 0 when it is too short).
struct ParseResult {
  Error error;
  uint8_t type;
  uint16_t seq;
  uint8_t detail;
  bool ok() const { return error == Error::Ok; }
};

inline ParseResult parse_ok(uint8_t type, uint16_t seq) {
  return ParseResult{Error::Ok, type, seq, 0};
}
inline ParseResult parse_error(Error e, uint8_t type, uint16_t seq, uint8_t detail) {
  return ParseResult{e, type, seq, detail};
}

}  // namespace link
}  // namespace htetro
