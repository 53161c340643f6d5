// The firmware's command handling under arbitrary input: one fuzz input is a
// script of operations (link bytes, well-formed command frames with a fresh
// seq, simulated time, limit switches, steering encoders) played against a
// fresh fw::Firmware + fw::LinkServer on the native test doubles
// (tests/support) with two RoboClaw line models (host/sim/roboclaw_model).
//
// Invariants checked after every main-loop pass (run_firmware_input returns
// the first one broken, by name):
//   wheel_limit     every commanded wheel rate within the firmware's
//                   wheel_rate_max and the hard cap (link::kHardWheelRateMax),
//                   and every RoboClaw unit's commanded QPPS within the hard
//                   cap; while not latched (manual drive) within
//                   manual_wheel_rate;
//   unlocked_drive  no wheel turns while the lock is not latched, except a
//                   hinge move or manual mode (manual_wheel_rate > 0);
//   magnet_off      no magnet is switched off while a wheel is commanded to
//                   turn (before or after the pass), except the moving
//                   hinge's magnets during a hinge move;
//   watchdog        once no well-formed command has reached the firmware
//                   for the command timeout plus two ticks, every commanded
//                   wheel rate and every unit's speed is zero.
// After the script the rig stays silent past the watchdog time, so every
// input ends with the stopped-robot check. Crashes and UB are the
// sanitizers' (the fuzzer is built with ASan + UBSan).
//
// Script format (bytes): an opcode byte, its arguments; a script that ends
// mid-operation ends there. Opcode % 8:
//   0 Raw N=1+(a%48), then N bytes to the host link as they are;
//   1 Command N=1+(a%kMaxPayload), then N payload bytes: bytes 1-2 (when
//     N >= 3) are replaced by the next seq, framed (COBS + CRC) and sent;
//   2 Wait 1+a ms of simulated time (a main-loop pass every 1 ms, a control
//     tick every 20 ms);
//   3 Switches: the closed mask = a & 0x7F;
//   4 LockSwitches: the closed mask = the lock table's switches of shape a%7;
//   5 Encoder: module a&3 reads counts (b | c<<8) % 4096 with status
//     (a>>2)%3 (Ok, Error, NoReply);
//   6 Replay: the last command frame sent, again (its seq now old);
//   7 Silence: 300 ms with no input (past the default watchdog).
#pragma once

#include <stddef.h>
#include <stdint.h>

#include <string>
#include <vector>

namespace htetro_fuzz {

enum Op : uint8_t {
  kRaw = 0,
  kCommand = 1,
  kWait = 2,
  kSwitches = 3,
  kLockSwitches = 4,
  kEncoder = 5,
  kReplay = 6,
  kSilence = 7
};

/// What one script did: the broken invariant (empty: none) and how far the
/// firmware got, so tests can tell that seeds reach the states they mean to.
struct RigResult {
  std::string violation;      ///< invariant name and detail; empty when all held
  uint32_t ticks = 0;         ///< control ticks run
  uint32_t moving_ticks = 0;  ///< ticks with a non-zero commanded wheel rate
  uint8_t modes_seen = 0;     ///< bit m: fw::DriveMode m was entered
  bool locked_seen = false;   ///< the lock latched at some pass
  uint16_t accepted = 0;      ///< commands the link server accepted
  uint16_t rejected = 0;      ///< commands it refused
};

/// Runs one script (see above) on a fresh board. Simulated time is capped
/// (kMaxScriptMs) so that every input runs in bounded time.
RigResult run_firmware_input(const uint8_t* data, size_t size);
constexpr uint32_t kMaxScriptMs = 3000;

/// Builds scripts (the seed corpus, tests).
class Script {
 public:
  Script& raw(const std::vector<uint8_t>& bytes);
  /// A command payload (seq bytes are rewritten by the rig).
  Script& command(const std::vector<uint8_t>& payload);
  Script& wait_ms(uint32_t ms);  ///< as many Wait ops as needed
  Script& switches(uint8_t closed);
  Script& lock_switches(uint8_t shape);
  Script& encoder(uint8_t module, uint8_t status, uint16_t counts);
  Script& replay();
  Script& silence();
  const std::vector<uint8_t>& bytes() const { return b_; }

 private:
  std::vector<uint8_t> b_;
};

struct Seed {
  std::string name;
  std::vector<uint8_t> script;
};
/// Scripts of valid command sequences: handshake, lock, twist, direct drive,
/// manual mode, parameters, a hinge move, faults, replays.
std::vector<Seed> firmware_seeds();

}  // namespace htetro_fuzz
