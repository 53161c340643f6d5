// Timing probe: markers written to GPIOR0 (data address 0x3E) so a simavr
// harness (issue 6) can time regions by cycle count. Compile-time selected:
// on the AVR a marker is one `out` instruction; natively it calls an
// optional hook that tests (and the firmware-in-the-loop simulator) set.
//
// Markers (docs/firmware.md, docs/avr_sim.md): kLoopBegin/kLoopEnd bracket
// one control-loop iteration, kCoreBegin/kCoreEnd the core's
// CoreController::step(), followed by kCoreMode + the TransientMode it
// ran; kEncodersBegin/End the steering-encoder reads and calibration;
// kOutputsBegin/End the supervisor limits and the RoboClaw requests;
// kTelemetryBegin/End one telemetry frame (LinkServer); kIsrBegin/End the
// body of every interrupt handler (avr/main.cpp, avr/avr_board.cpp);
// kResidualBegin/End the non-concurrency measurement; kBusPollBegin/End the
// main loop's MotorBus::poll outside the tick (RoboClaw replies taken and
// the queue advanced between ticks).
#pragma once

#include <stdint.h>

#if defined(__AVR__)
#include <avr/io.h>
#endif

namespace htetro {
namespace fw {

enum ProbeMarker : uint8_t {
  kLoopBegin = 0x01,
  kLoopEnd = 0x02,
  kCoreBegin = 0x11,
  kCoreEnd = 0x12,
  kEncodersBegin = 0x31,
  kEncodersEnd = 0x32,
  kOutputsBegin = 0x41,
  kOutputsEnd = 0x42,
  kTelemetryBegin = 0x51,
  kTelemetryEnd = 0x52,
  kIsrBegin = 0x61,
  kIsrEnd = 0x62,
  kResidualBegin = 0x81,  ///< the non-concurrency measurement (one tick in ten)
  kResidualEnd = 0x82,
  kBusPollBegin = 0x91,  ///< Firmware::poll's bus_.poll() outside the tick
  kBusPollEnd = 0x92,
  kCoreMode = 0x70,  ///< 0x70 + TransientMode (0..5), right after kCoreEnd
};

#if defined(__AVR__)
inline void probe(uint8_t marker) {
  GPIOR0 = marker;
}
#else
/// Native hook; null by default.
extern void (*g_probe_hook)(uint8_t marker);
inline void probe(uint8_t marker) {
  if (g_probe_hook) g_probe_hook(marker);
}
#endif

}  // namespace fw
}  // namespace htetro
