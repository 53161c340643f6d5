// The telemetry frame's fields, each written once (docs/protocol.md,
// "Telemetry"): one X-macro row a field, in wire order. The struct
// link::Telemetry, its encoder and decoder, the byte offsets and the field
// names are generated from this list, so the firmware fills, the wire
// carries and the host reads the same fields under the same names.
//
// Every field is an integer in its wire unit: the firmware fills it
// already scaled (no float is quantised when a frame is encoded), and the
// wire layout is the struct's fields in this order, little-endian, after
// the type byte. A change of a row is a protocol change (kProtocolVersion).
//
// ONE(Type, name, unit, filled_by, doc): one value of Type.
// MANY(Type, name, count, unit, filled_by, doc): count values of Type.
// filled_by: fw = Firmware::telemetry(), link = LinkServer (its counters and
// the handshake's part of mode and flags).
// Type is one of uint8_t, uint16_t, uint32_t, int16_t, int32_t, RunMode,
// Shape (the last two: one byte, checked by the decoder: BadEnum).
//
// C++14, no standard-library headers (compiles for the ATmega2560).
#pragma once

// clang-format off
#define HTETRO_TELEMETRY_FIELDS(ONE, MANY)                                                                   \
  ONE(uint32_t, time_us, "us", fw, "firmware clock at the start of the tick, wraps")                         \
  MANY(int16_t, beta_e4, kModules, "1e-4 rad", fw, "measured steering angles beta_i (kNotAvailable: unknown)") \
  MANY(int32_t, encoder, kWheels, "counts", fw, "wheel encoder counts, positive forward, wheel w = 2 module + side") \
  MANY(int16_t, wheel_mrad, kWheels, "mrad/s", fw, "wheel rates commanded to the motor drivers this tick")   \
  ONE(uint8_t, switches, "bits", fw, "debounced limit switches, bit i = switch i closed")                    \
  ONE(uint8_t, magnets, "bits", fw, "hinge magnets energised, bit i = magnet i")                             \
  ONE(uint16_t, faults, "bits", fw, "latched faults, fault::k*")                                             \
  ONE(RunMode, mode, "enum", fw, "run mode (link: Inactive before the handshake)")                           \
  ONE(Shape, shape, "enum", fw, "the controller's active shape")                                             \
  ONE(uint8_t, flags, "bits", fw, "flag::k* (link: kHandshake)")                                             \
  ONE(uint16_t, overruns, "ticks", fw, "control ticks that overran, wraps")                                  \
  ONE(uint16_t, bad_frames, "frames", link, "frames dropped: truncated, too short or overlong, wraps")        \
  ONE(uint16_t, bad_crc, "frames", link, "frames with a CRC mismatch, wraps")                                \
  ONE(uint16_t, rejected, "commands", link, "commands NACKed, wraps")                                        \
  ONE(uint16_t, last_seq, "seq", link, "seq of the last accepted command")                                   \
  MANY(int16_t, beta_d_e4, kModules, "1e-4 rad", fw, "layer-2 steering targets beta_i,d of the last closed-loop step") \
  ONE(uint8_t, transient, "enum", fw, "htetro::TransientMode of the core's last step")                       \
  ONE(int16_t, residual_e4, "1e-4 rad", fw, "non-concurrency of the commanded headings (kNotAvailable: n/a)") \
  ONE(int16_t, scale_e4, "1e-4", fw, "common propulsion scale s of section III-C (kNotAvailable: n/a)")      \
  ONE(uint16_t, bus_refused, "requests", fw, "RoboClaw requests refused by a full engine queue, wraps")      \
  ONE(uint8_t, move, "bits", fw, "hinge move: bits 0-1 hinge (0..2), bits 2-4 fw MovePhase (0 idle)")        \
  ONE(uint8_t, hinge_deg, "deg + 32", fw, "the moving hinge's estimated angle + 32 deg, 0xFF: no move ran")  \
  ONE(uint8_t, lattice, "index", fw, "lattice state h1/90 + 3 h2/90 + 9 h3/90 of the lock, kNoLattice: unknown")
// clang-format on
