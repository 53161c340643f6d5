// Firmware configuration: motor drivers, bus layout, safety limits and the
// per-shape lock table. The fields that are link parameters (the `firmware`
// and `lock` rows of htetro/param_list.hpp: units, ranges, defaults) take
// their defaults from that list through FieldDefault (param_default_*()) below; the others
// are the project's assumptions (docs/firmware.md). Compile-time defaults
// may be overridden with -D (grbl-style #ifndef).
#pragma once

#include <stdint.h>

#include "htetro/link/param_table.hpp"
#include "htetro/shape.hpp"

#ifndef HTETRO_FW_CONTROL_HZ
#define HTETRO_FW_CONTROL_HZ 50
#endif
#ifndef HTETRO_FW_BOOT_MAGNETS
#define HTETRO_FW_BOOT_MAGNETS 0x00  // magnets energised at boot (bit k = magnet k)
#endif

namespace htetro {
namespace fw {

/// SCALE of a `firmware` row: wire value = FirmwareConfig field * SCALE; 1 for other ids.
constexpr float param_field_scale(link::ParamId id) {
  switch (id) {
#define HTETRO_X(KIND, E, ID, N, U, MN, MX, DEF, W, I, F, S, DOC) \
  HTETRO_PARAM_IF_FIRMWARE_##KIND(case link::ParamId::E : return static_cast<float>(S);)
    HTETRO_PARAM_LIST(HTETRO_X)
#undef HTETRO_X
    default:
      break;
  }
  return 1.0f;
}
/// Default of a `firmware` row in its FirmwareConfig field's unit: the
/// table's default / SCALE (e.g. watchdog_timeout 0.25 s -> 250 ms).
constexpr float param_default_field(link::ParamId id) {
  return link::param_default(id) / param_field_scale(id);
}
/// The same, rounded, for the integer fields (all their ranges are >= 0).
constexpr uint32_t param_default_whole(link::ParamId id) {
  return static_cast<uint32_t>(param_default_field(id) + 0.5f);
}
/// param_default_field / param_default_whole of one id as compile-time
/// constants: an initialiser that calls the constexpr functions directly is
/// evaluated at boot by avr-gcc -Os (a switch and a float division per field,
/// their lookup tables in SRAM).
template <link::ParamId kId>
struct FieldDefault {
  static constexpr float value = param_default_field(kId);
  static constexpr uint32_t whole = param_default_whole(kId);
};
template <link::ParamId kId>
constexpr float FieldDefault<kId>::value;
template <link::ParamId kId>
constexpr uint32_t FieldDefault<kId>::whole;

struct MotorConfig {
  float counts_per_motor_rev =
      FieldDefault<link::ParamId::CountsPerMotorRev>::value;         ///< counts (x4) per motor rev
  float gear_ratio = FieldDefault<link::ParamId::GearRatio>::value;  ///< motor revs per wheel rev
  /// Bit i set: module i's motor runs backwards for a positive (forward)
  /// wheel rate. Default: right motors mirrored. Left wheel = RoboClaw M1,
  /// right wheel = M2.
  uint8_t invert_left_mask = static_cast<uint8_t>(FieldDefault<link::ParamId::InvertLeftMask>::whole);
  uint8_t invert_right_mask = static_cast<uint8_t>(FieldDefault<link::ParamId::InvertRightMask>::whole);

  float counts_per_wheel_rev() const { return counts_per_motor_rev * gear_ratio; }
};

struct BusConfig {
  uint8_t line[4] = {0, 0, 1, 1};  ///< module i's line: 0 = Serial1, 1 = Serial2
  uint8_t address[4] = {0x80, 0x81, 0x82, 0x83};
  /// RoboClaw cmd 14 failsafe [x 100 ms]
  uint8_t serial_timeout_tenths =
      static_cast<uint8_t>(FieldDefault<link::ParamId::SerialTimeoutTenths>::whole);
  uint8_t status_bytes = 4;  ///< cmd 90 reply size: 2 (old firmware) or 4
  uint8_t housekeeping_every =
      2;  ///< ticks between status/battery reads (8 slots: each unit's status every 16 ticks)
};

struct SafetyConfig {
  /// Command watchdog: the wheels are at zero by then [ms] (link: watchdog_timeout [s]).
  uint16_t command_timeout_ms = static_cast<uint16_t>(FieldDefault<link::ParamId::WatchdogTimeout>::whole);
  /// The watchdog starts stopping the wheels this long before it expires, so
  /// that they reach zero at command_timeout_ms (a command in between resumes
  /// motion; only the expiry latches the fault) [ms].
  uint16_t command_stop_window_ms = 100;
  float watchdog_ramp =
      FieldDefault<link::ParamId::WatchdogRamp>::value;  ///< after a command timeout [rad/s^2]
  float wheel_accel_max = FieldDefault<link::ParamId::WheelAccelMax>::value;  ///< slew limit [rad/s^2]
  uint16_t lock_timeout_ms =
      static_cast<uint16_t>(FieldDefault<link::ParamId::LockTimeoutMs>::whole);                ///< [ms]
  uint8_t debounce_ms = static_cast<uint8_t>(FieldDefault<link::ParamId::DebounceMs>::whole);  ///< [ms]
  /// Manual mode: direct drive while the hinges are unlocked, each wheel at
  /// most this [rad/s]; 0 (default) refuses direct drive while unlocked.
  float manual_wheel_rate = FieldDefault<link::ParamId::ManualWheelRate>::value;
};

/// Which magnets a shape energises and which switches must be closed.
struct LockEntry {
  uint8_t magnets;
  uint8_t switches;
};

struct LockTable {
  LockEntry shape[kShapeCount];
};

/// The project's assumed table (docs/firmware.md): magnets/switches
/// 0,1 on block 1 (hinge 1 straight / folded), 2,3,4 on block 3 (hinge 2 at
/// 0, 90, 180 deg), 5,6 on block 4 (hinge 3 straight / folded); switch k
/// sits beside magnet k.
LockTable default_lock_table();

/// True when the switch mask has at least one switch in every hinge's
/// group of lock points: block 1 (0x03), block 3 (0x1C), block 4 (0x60).
/// The only switch masks set_param accepts.
inline bool switches_watch_every_hinge(uint8_t switches) {
  return (switches & 0x03) != 0 && (switches & 0x1C) != 0 && (switches & 0x60) != 0;
}

struct LinkConfig {
  /// Telemetry rate [Hz]: 50, 25 or 10 (anything else is taken as 50); the
  /// link parameter telemetry_hz (default 25: docs/protocol.md, "Link budget").
  uint8_t telemetry_hz = static_cast<uint8_t>(FieldDefault<link::ParamId::TelemetryHz>::whole);
};

/// Control ticks between two telemetry frames at the 50 Hz control rate:
/// 1, 2 or 5 (no division).
inline uint8_t telemetry_every_ticks(uint8_t telemetry_hz) {
  static_assert(HTETRO_FW_CONTROL_HZ == 50, "telemetry_every_ticks assumes the 50 Hz control rate");
  switch (telemetry_hz) {
    case 25:
      return 2;
    case 10:
      return 5;
    default:
      return 1;
  }
}

struct FirmwareConfig {
  MotorConfig motor;
  LinkConfig link;
  BusConfig bus;
  SafetyConfig safety;
  LockTable lock;
};

}  // namespace fw
}  // namespace htetro
