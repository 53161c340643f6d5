// Protocol constants shared by the host and the firmware: version, message
// types, error codes, run modes, fault and flag bits, and payload sizes.
// Byte layouts are in docs/protocol.md; the codecs are commands.hpp,
// replies.hpp and telemetry.hpp.
#pragma once

#include <stdint.h>
#include <string.h>  // size_t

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

/// Why a payload or a command was rejected (NACK error byte, parser result).
enum class Error : uint8_t {
  Ok = 0,
  UnknownType = 1,      ///< type byte not in the table; detail = 0
  BadLength = 2,        ///< payload size wrong for its type; detail = expected size
  NotFinite = 3,        ///< a float is NaN or inf; detail = its byte offset (SetParam: parameter id)
  OutOfRange = 4,       ///< a value outside its bounds; detail = byte offset (SetParam: parameter id)
  BadEnum = 5,          ///< shape, module, mode or error byte out of range; detail = its byte offset
  UnknownParam = 6,     ///< parameter id not in the table; detail = id
  ReadOnly = 7,         ///< parameter cannot be set; detail = id
  WrongState = 8,       ///< not allowed in the current mode; detail = RunMode
  FaultLatched = 9,     ///< motion refused until ClearFaults; detail = low byte of faults
  NoHandshake = 10,     ///< no successful Hello yet; detail = 0
  Stale = 11,           ///< sequence number older than the last one seen; detail = 0
  Duplicate = 12,       ///< sequence number equal to the last one seen (replay); detail = 0
  VersionMismatch = 13, ///< Hello with another protocol version; detail = firmware's version low byte
  Busy = 14,            ///< a shape change or lock is in progress; detail = 0
  Internal = 15,        ///< firmware could not carry the command out; detail = firmware-defined
  NoFreeMove = 16,      ///< MoveHinge: that hinge move would make blocks collide; detail = lattice state index
};
constexpr uint8_t kErrorCount = 17;

/// The firmware's run mode, as reported in telemetry.
enum class RunMode : uint8_t {
  Inactive = 0,     ///< powered, no handshake yet: commands other than Hello refused
  Idle = 1,         ///< locked, wheels stopped, accepting commands
  Twist = 2,        ///< following body twist / ICR commands
  DirectDrive = 3,  ///< following per-module wheel-rate commands
  Unlocked = 4,     ///< hinge lock released for reconfiguration; no motion
  Faulted = 5,      ///< a fault is latched; wheels stopped until ClearFaults
  Transform = 6,    ///< a hinge move (MoveHinge) is in progress
};
constexpr uint8_t kRunModeCount = 7;

/// Fault bitmask bits (telemetry faults, ClearFaults mask).
namespace fault {
constexpr uint16_t kWatchdog = 1u << 0;       ///< no command within the watchdog timeout
constexpr uint16_t kMotorComms = 1u << 1;     ///< a motor driver did not answer
constexpr uint16_t kEncoder = 1u << 2;        ///< implausible encoder reading
constexpr uint16_t kOvercurrent = 1u << 3;    ///< motor driver reported overcurrent
constexpr uint16_t kSteerLimit = 1u << 4;     ///< steering angle outside its range
constexpr uint16_t kLock = 1u << 5;           ///< hinge magnet did not engage/release
constexpr uint16_t kShapeMismatch = 1u << 6;  ///< switches disagree with the active shape
constexpr uint16_t kOverrun = 1u << 7;        ///< control tick overran repeatedly
constexpr uint16_t kEstop = 1u << 8;          ///< emergency stop input
constexpr uint16_t kCalibration = 1u << 9;    ///< steering calibration missing or corrupt
constexpr uint16_t kWatchdogReset = 1u << 10; ///< the last reset came from the hardware watchdog
constexpr uint16_t kController = 1u << 11;    ///< the controller produced a non-finite output
constexpr uint16_t kHingeStall = 1u << 12;    ///< a hinge move's target switch did not close in time (stalled or blocked hinge)
constexpr uint16_t kAll = 0xFFFFu;
}  // namespace fault

/// Telemetry flags byte.
namespace flag {
constexpr uint8_t kHandshake = 1u << 0;  ///< a Hello with the right version was accepted
constexpr uint8_t kLocked = 1u << 1;     ///< hinge magnets engaged
constexpr uint8_t kMotorPower = 1u << 2; ///< motor drivers enabled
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
constexpr float kMaxLinearSpeed = 5.0f;   ///< |vx|, |vy|, |V| [m/s]
constexpr float kMaxYawRate = 10.0f;      ///< |omega| [rad/s]
constexpr float kMaxWheelRate = 30.0f;    ///< |direct-drive wheel rate| [rad/s]
constexpr float kMaxGamma = 1.5708f;      ///< |gamma| of the ICR form, pi/2 rounded up [rad]

/// Outcome of decoding one payload: what was rejected and why. type and seq
/// are filled as far as the payload allowed (seq = 0 when it is too short).
struct ParseResult {
  Error error;
  uint8_t type;
  uint16_t seq;
  uint8_t detail;
  bool ok() const { return error == Error::Ok; }
};

inline ParseResult parse_ok(uint8_t type, uint16_t seq) { return ParseResult{Error::Ok, type, seq, 0}; }
inline ParseResult parse_error(Error e, uint8_t type, uint16_t seq, uint8_t detail) {
  return ParseResult{e, type, seq, detail};
}

}  // namespace link
}  // namespace htetro
