// THE list of robot and firmware parameters: one row per parameter (a lock
// row is a family of one entry per shape). Everything else is generated from
// it with X-macros:
//   - htetro::RobotParams<T> fields, defaults and params_cast (params.hpp),
//   - link::ParamId, param_info (range, default, writable, integer),
//     param_name, param_unit, param_doc, param_default (link/param_table.hpp),
//   - the RobotParams binding robot_param_field (link/param_binding.hpp),
//   - the firmware's get_param/set_param and its config defaults
//     (firmware/app/params.cpp, firmware/app/config.hpp),
//   - the host's TOML [robot] section (host/tracking/src/config_file.cpp).
// The expansions are switch statements, in-class initialisers and
// param_info's row table, which the AVR keeps in flash (PROGMEM): no
// constant of the list takes SRAM (.data).
//
// To add a parameter: add one row with a FREE id (ids are the wire protocol:
// never renumber or reuse one), raise kParamIdLimit (link/param_table.hpp)
// if the id is past it. A `robot` row adds the RobotParams field by itself; a
// `firmware` row needs its FirmwareConfig field to exist (firmware/app/config.hpp,
// initialised from fw::param_default_*()).
//
// Columns of HTETRO_PARAM_LIST(X): X(KIND, Enum, ID, name, UNIT, MIN, MAX, DEF, W, INT, FIELD, SCALE, DOC)
//   KIND   robot: a field of htetro::RobotParams (named `name`);
//          firmware: a field of fw::FirmwareConfig (FIELD, a member path);
//          lock: a family of kShapeCount ids ID..ID+6 (shape order I L Z O T S J),
//                each FIELD (a LockEntry member) of one shape's lock-table entry;
//                named name_<shape letter>.
//   Enum   link::ParamId enumerator;  ID  the link id (0..kParamIdLimit-1)
//   name   snake_case identifier: the parameter's name everywhere (CLI, TOML)
//   UNIT   SI unit string ("-" dimensionless, "mask" a bit mask)
//   MIN, MAX  accepted range, inclusive; DEF the default (double literals:
//          RobotParams<double> keeps full precision). Lock rows: DEF 0, the
//          firmware's boot defaults are default_lock_table().
//   W      writable over the link;  INT  whole numbers only
//   FIELD  firmware/lock rows: where the value lives (robot rows: the name again)
//   SCALE  firmware rows: wire value = FIELD * SCALE (e.g. ms -> s); else 1
//   DOC    one line for `htetro config` / `htetro param`
#pragma once

// clang-format off
#define HTETRO_PARAM_LIST(X) \
  /* --- the core's RobotParams: geometry (read-only on the link) --- */ \
  X(robot, BlockSide,         0, block_side,         "m",       0.05,  1.0,    0.25,   false, false, block_side,         1, "l: side of one square block") \
  X(robot, WheelRadius,       1, wheel_radius,       "m",       0.005, 0.2,    0.035,  false, false, wheel_radius,       1, "r_w: drive wheel radius") \
  X(robot, WheelToCentre,     2, wheel_to_centre,    "m",       0.0,   0.5,    0.08,   false, false, wheel_to_centre,    1, "d: wheel to steering-axis distance") \
  /* --- hardware limits (hard caps: the ranges end there) --- */ \
  X(robot, WheelRateMax,      3, wheel_rate_max,     "rad/s",   0.5,   30.0,   15.0,   true,  false, wheel_rate_max,     1, "phi_dot_max: wheel-rate limit") \
  X(robot, SteerRateMax,      4, steer_rate_max,     "rad/s",   0.1,   6.0,    3.0,    true,  false, steer_rate_max,     1, "steering-rate limit |beta_dot|") \
  /* --- layer 1 (ICR locator, paper section III-A) --- */ \
  X(robot, RadiusMax,         5, radius_max,         "m",       1.0,   1000.0, 250.0,  true,  false, radius_max,         1, "R_max of eq. (alterradius)") \
  X(robot, KTheta,            6, k_theta,            "1/s",     0.0,   10.0,   1.5,    true,  false, k_theta,            1, "k in theta_dot_d = k theta_e") \
  X(robot, YawRateMax,        7, yaw_rate_max,       "rad/s",   0.05,  5.0,    1.0,    true,  false, yaw_rate_max,       1, "cap on |theta_dot_d|") \
  /* --- steering transients (section III-B) --- */ \
  X(robot, SteerKp,           8, steer_kp,           "1/s",     0.0,   50.0,   6.0,    true,  false, steer_kp,           1, "steering PID proportional gain") \
  X(robot, SteerKi,           9, steer_ki,           "1/s^2",   0.0,   50.0,   0.0,    true,  false, steer_ki,           1, "steering PID integral gain") \
  X(robot, SteerKd,          10, steer_kd,           "-",       0.0,   5.0,    0.0,    true,  false, steer_kd,           1, "steering PID derivative gain") \
  X(robot, SteerIntegralMax, 11, steer_integral_max, "rad s",   0.0,   5.0,    0.5,    true,  false, steer_integral_max, 1, "anti-windup bound on the PID integral") \
  X(robot, ParallelTolerance,12, parallel_tolerance, "rad",     0.001, 0.2,    0.035,  true,  false, parallel_tolerance, 1, "headings whose spread (mod pi) is below this count as parallel (section III-B-1)") \
  X(robot, SpeedEpsilon,     13, speed_epsilon,      "m/s",     1e-6,  0.01,   1e-4,   true,  false, speed_epsilon,      1, "module speeds below this count as zero: the module holds its steering angle") \
  X(firmware, WatchdogTimeout,14, watchdog_timeout,  "s",       0.05,  2.0,    0.25,   true,  false, safety.command_timeout_ms, 1e-3, "command watchdog: the wheels are at zero by then") \
  X(robot, SteerSettle,      15, steer_settle,       "rad",     1e-4,  0.1,    0.0025, true,  false, steer_settle,       1, "a transient ends when the reference module's remaining error falls below this (1.5 LSB of a 12-bit encoder)") \
  X(robot, TransientMode,    21, transient_mode,     "-",       0.0,   1.0,    0.0,    true,  true,  transient_mode,     1, "steering transients: 0 = the paper's lambda rule, 1 = ICR path (every commanded set concurrent)") \
  X(robot, FlipHysteresis,   20, flip_hysteresis,    "rad",     0.0,   0.5,    0.17453292519943295, true, false, flip_hysteresis, 1, "hysteresis of the forward/reverse choice of a module (10 deg): no flipping near +-90 deg") \
  /* --- firmware: motors (MotorConfig) --- */ \
  X(firmware, CountsPerMotorRev, 16, counts_per_motor_rev, "counts", 1.0, 1e6, 2048.0, true, false, motor.counts_per_motor_rev, 1, "quadrature counts (x4) per motor revolution") \
  X(firmware, GearRatio,      17, gear_ratio,        "-",       0.01,  1e4,    30.0,   true,  false, motor.gear_ratio,   1, "motor revolutions per wheel revolution") \
  X(firmware, InvertLeftMask, 18, invert_left_mask,  "mask",    0.0,   15.0,   0.0,    true,  true,  motor.invert_left_mask,  1, "bit i: module i's left motor (RoboClaw M1) runs backwards") \
  X(firmware, InvertRightMask,19, invert_right_mask, "mask",    0.0,   15.0,   15.0,   true,  true,  motor.invert_right_mask, 1, "bit i: module i's right motor (M2) runs backwards") \
  /* --- firmware: safety, bus (SafetyConfig, BusConfig) --- */ \
  X(firmware, WatchdogRamp,   25, watchdog_ramp,     "rad/s^2", 1.0,   1000.0, 30.0,   true,  false, safety.watchdog_ramp,    1, "wheel deceleration after a command timeout") \
  X(firmware, WheelAccelMax,  26, wheel_accel_max,   "rad/s^2", 1.0,   10000.0,150.0,  true,  false, safety.wheel_accel_max,  1, "wheel-rate slew limit in normal operation") \
  X(firmware, LockTimeoutMs,  27, lock_timeout_ms,   "ms",      20.0,  60000.0,2000.0, true,  true,  safety.lock_timeout_ms,  1, "confirm_shape: the switches must close within this") \
  X(firmware, DebounceMs,     28, debounce_ms,       "ms",      1.0,   100.0,  5.0,    true,  true,  safety.debounce_ms,      1, "limit-switch debounce (1 kHz sampling)") \
  X(firmware, SerialTimeoutTenths, 29, serial_timeout_tenths, "100 ms", 1.0, 50.0, 3.0, true, true, bus.serial_timeout_tenths, 1, "RoboClaw cmd 14 serial-timeout failsafe") \
  X(firmware, ManualWheelRate, 30, manual_wheel_rate, "rad/s",   0.0,   3.0,    0.0,    true,  false, safety.manual_wheel_rate, 1, "manual mode: direct drive while unlocked, wheels limited to this; 0 refuses it") \
  /* --- firmware: the host link (LinkConfig; default from docs/protocol.md "Link budget") --- */ \
  X(firmware, TelemetryHz,    22, telemetry_hz,      "Hz",      10.0,  50.0,   25.0,   true,  true,  link.telemetry_hz, 1, "telemetry frames per second: 50, 25 or 10 (one every 1st, 2nd or 5th tick)") \
  /* --- firmware: the lock table, + shape index --- */ \
  X(lock, LockMagnets,        32, lock_magnets,      "mask",    0.0,   127.0,  0.0,    true,  true,  magnets,  1, "magnets the shape energises") \
  X(lock, LockSwitches,       40, lock_switches,     "mask",    0.0,   127.0,  0.0,    true,  true,  switches, 1, "switches that must be closed (one or more per hinge)")
// clang-format on

// --- KIND dispatch: HTETRO_PARAM_<WHAT>_##KIND(...) expands for one kind only.
#define HTETRO_PARAM_IF_ROBOT_robot(...) __VA_ARGS__
#define HTETRO_PARAM_IF_ROBOT_firmware(...)
#define HTETRO_PARAM_IF_ROBOT_lock(...)
#define HTETRO_PARAM_IF_FIRMWARE_robot(...)
#define HTETRO_PARAM_IF_FIRMWARE_firmware(...) __VA_ARGS__
#define HTETRO_PARAM_IF_FIRMWARE_lock(...)
#define HTETRO_PARAM_IF_LOCK_robot(...)
#define HTETRO_PARAM_IF_LOCK_firmware(...)
#define HTETRO_PARAM_IF_LOCK_lock(...) __VA_ARGS__
#define HTETRO_PARAM_IF_SCALAR_robot(...) __VA_ARGS__
#define HTETRO_PARAM_IF_SCALAR_firmware(...) __VA_ARGS__
#define HTETRO_PARAM_IF_SCALAR_lock(...)

/// The case labels of a row: one id, or the kShapeCount (7) ids of a lock family.
#define HTETRO_PARAM_CASES_robot(ID) case (ID):
#define HTETRO_PARAM_CASES_firmware(ID) case (ID):
#define HTETRO_PARAM_CASES_lock(ID) \
  case (ID) + 0:                    \
  case (ID) + 1:                    \
  case (ID) + 2:                    \
  case (ID) + 3:                    \
  case (ID) + 4:                    \
  case (ID) + 5:                    \
  case (ID) + 6:
/// Number of ids of a row.
#define HTETRO_PARAM_SPAN_robot 1
#define HTETRO_PARAM_SPAN_firmware 1
#define HTETRO_PARAM_SPAN_lock 7
