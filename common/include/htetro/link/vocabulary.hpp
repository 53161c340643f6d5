// The words the firmware and the host share, each written once: fault bits,
// run modes and error (refusal) codes. One X-macro row per word; the enums,
// masks and name strings are generated beside the lists, so the firmware,
// the wire and the host use the same identifiers and no layer renames
// another's. The values are the wire's (docs/protocol.md): a change of a
// number is a protocol change (bump kProtocolVersion).
//
// C++14, no standard-library headers: compiles for the ATmega2560. The name
// functions are inline switches; the firmware never calls them, so their
// strings cost it no flash.
#pragma once

#include <stdint.h>

namespace htetro {
namespace link {

/// How a latched fault acts on the wheels.
enum class FaultStop : uint8_t {
  None = 0,  ///< reported only; motion still allowed
  Ramp = 1,  ///< motion refused until ClearFaults; the wheels ramp to zero
  Hard = 2,  ///< motion refused until ClearFaults; the wheels stop at once
};

// X(Id, bit, "name", FaultStop, doc). Bits 4, 7 and 8 (steering limit,
// overrun, e-stop in protocol 1) are reserved: nothing produces them.
#define HTETRO_FAULT_LIST(X)                                                                              \
  X(Watchdog, 0, "watchdog", Ramp, "no motion command within watchdog_timeout (link loss): ramp to zero") \
  X(MotorComms, 1, "motor_comms", Hard, "a RoboClaw transaction failed after its retries")                \
  X(Encoder, 2, "encoder", Hard, "a steering encoder read failed")                                        \
  X(MotorDriver, 3, "motor_driver", Hard, "a RoboClaw reported error flags (cmd 90), e.g. overcurrent")   \
  X(Lock, 5, "lock", None, "confirm_shape: the shape's switches did not close within lock_timeout_ms")    \
  X(ShapeMismatch, 6, "shape_mismatch", Hard, "a limit switch the latched shape needs opened")            \
  X(Calibration, 9, "calibration", None, "steering calibration missing or corrupt (closed loop refused)") \
  X(WatchdogReset, 10, "watchdog_reset", Hard, "the last reset came from the hardware watchdog")          \
  X(Controller, 11, "controller", Hard, "the core produced a non-finite wheel rate")                      \
  X(HingeStall, 12, "hinge_stall", Hard,                                                                  \
    "a hinge move's target switch did not close in time (stalled/blocked)")

/// Fault bitmask bits (firmware latch, telemetry faults, ClearFaults mask).
namespace fault {
#define HTETRO_FAULT_BIT(Id, bit, name, stop, doc) constexpr uint16_t k##Id = 1u << (bit);
HTETRO_FAULT_LIST(HTETRO_FAULT_BIT)
#undef HTETRO_FAULT_BIT
constexpr uint16_t kAll = 0xFFFFu;

#define HTETRO_FAULT_IF_STOP(Id, bit, name, stop, doc) | ((FaultStop::stop == kWhich) ? k##Id : 0u)
template <FaultStop kWhich>
constexpr uint16_t mask_of() {
  return static_cast<uint16_t>(0u HTETRO_FAULT_LIST(HTETRO_FAULT_IF_STOP));
}
#undef HTETRO_FAULT_IF_STOP

/// Faults that stop the motors at once (no ramp).
constexpr uint16_t kHardStop = mask_of<FaultStop::Hard>();
/// Faults that refuse every motion command until cleared.
constexpr uint16_t kMotionBlocking = static_cast<uint16_t>(kHardStop | mask_of<FaultStop::Ramp>());
}  // namespace fault

/// Name of fault bit `bit` (0..15): "watchdog"; nullptr for a reserved bit.
constexpr const char* fault_name(uint8_t bit) {
#define HTETRO_FAULT_NAME(Id, b, name, stop, doc) \
  case b:                                         \
    return name;
  switch (bit) {
    HTETRO_FAULT_LIST(HTETRO_FAULT_NAME)
    default:
      return nullptr;
  }
#undef HTETRO_FAULT_NAME
}

// X(Id, value, doc). The firmware's drive state is a RunMode too: Idle,
// Twist, DirectDrive or Transform; Inactive, Unlocked and Faulted are what
// the link reports over it (fw::link_mode).
#define HTETRO_RUN_MODE_LIST(X)                                                  \
  X(Inactive, 0, "powered, no handshake yet: commands other than Hello refused") \
  X(Idle, 1, "locked, wheels stopped, accepting commands")                       \
  X(Twist, 2, "following body twist / ICR commands (closed loop)")               \
  X(DirectDrive, 3, "following per-module wheel-rate commands")                  \
  X(Unlocked, 4, "hinge lock released for reconfiguration; no motion")           \
  X(Faulted, 5, "a fault is latched; wheels stopped until ClearFaults")          \
  X(Transform, 6, "a hinge move (MoveHinge) is in progress")

/// The firmware's run mode, as reported in telemetry.
enum class RunMode : uint8_t {
#define HTETRO_RUN_MODE_ENUM(Id, v, doc) Id = v,
  HTETRO_RUN_MODE_LIST(HTETRO_RUN_MODE_ENUM)
#undef HTETRO_RUN_MODE_ENUM
};
#define HTETRO_COUNT_ROW(...) +1
constexpr uint8_t kRunModeCount = 0 HTETRO_RUN_MODE_LIST(HTETRO_COUNT_ROW);

/// Name of a run mode ("Idle"); "?" for a value not in the list.
constexpr const char* mode_name(RunMode m) {
#define HTETRO_RUN_MODE_NAME(Id, v, doc) \
  case RunMode::Id:                      \
    return #Id;
  switch (m) { HTETRO_RUN_MODE_LIST(HTETRO_RUN_MODE_NAME) }
#undef HTETRO_RUN_MODE_NAME
  return "?";
}

// X(Id, value, doc: when, detail). The one refusal vocabulary: the parser's
// results, the firmware's command results (fw::CommandInterface) and the
// NACK error byte.
#define HTETRO_ERROR_LIST(X)                                                                            \
  X(Ok, 0, "accepted")                                                                                  \
  X(UnknownType, 1, "type byte not in the table; detail = 0")                                           \
  X(BadLength, 2, "payload size wrong for its type; detail = expected size")                            \
  X(NotFinite, 3, "a float is NaN or inf; detail = its byte offset (SetParam: parameter id)")           \
  X(OutOfRange, 4, "a value outside its bounds; detail = byte offset (SetParam: parameter id)")         \
  X(BadEnum, 5, "shape, module, mode or error byte out of range; detail = its byte offset")             \
  X(UnknownParam, 6, "parameter id not in the table; detail = id")                                      \
  X(ReadOnly, 7, "parameter cannot be set; detail = id")                                                \
  X(WrongState, 8, "not allowed in the current mode (not latched, not at rest); detail = RunMode")      \
  X(FaultLatched, 9,                                                                                    \
    "motion refused: a fault is latched or calibration is missing; detail = low byte of faults")        \
  X(NoHandshake, 10, "no successful Hello yet; detail = 0")                                             \
  X(Stale, 11, "sequence number older than the last one seen; detail = 0")                              \
  X(Duplicate, 12, "sequence number equal to the last one seen (replay); detail = 0")                   \
  X(VersionMismatch, 13, "Hello with another protocol version; detail = firmware's version low byte")   \
  X(Busy, 14, "a shape change or lock is in progress; detail = 0")                                      \
  X(Internal, 15,                                                                                       \
    "the firmware could not carry the command out ; detail = kInternalStorage: an EEPROM write failed") \
  X(NoFreeMove, 16, "MoveHinge: that hinge move would make blocks collide; detail = lattice state index")

/// Why a payload or a command was rejected (NACK error byte, parser result,
/// firmware command result).
enum class Error : uint8_t {
#define HTETRO_ERROR_ENUM(Id, v, doc) Id = v,
  HTETRO_ERROR_LIST(HTETRO_ERROR_ENUM)
#undef HTETRO_ERROR_ENUM
};
constexpr uint8_t kErrorCount = 0 HTETRO_ERROR_LIST(HTETRO_COUNT_ROW);
#undef HTETRO_COUNT_ROW

/// Internal's detail when an EEPROM write failed (the firmware's only Internal).
constexpr uint8_t kInternalStorage = 6;

/// Name of an error code ("WrongState"); "?" for a value not in the list.
constexpr const char* error_name(Error e) {
#define HTETRO_ERROR_NAME(Id, v, doc) \
  case Error::Id:                     \
    return #Id;
  switch (e) { HTETRO_ERROR_LIST(HTETRO_ERROR_NAME) }
#undef HTETRO_ERROR_NAME
  return "?";
}

}  // namespace link
}  // namespace htetro
