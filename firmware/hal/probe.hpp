// Timing probe: markers written to GPIOR0 (data address 0x3E) so a simavr
// harness (issue 6) can time regions by cycle count. Compile-time selected:
// on the AVR a marker is one `out` instruction; natively it calls an
// optional hook that tests (and the firmware-in-the-loop simulator) set.
//
// Markers (docs/firmware.md): kLoopBegin/kLoopEnd bracket one control-loop
// iteration, kCoreBegin/kCoreEnd the core's ModuleController::step().
#pragma once

#include <stdint.h>

#if defined(__AVR__)
#include <avr/io.h>
#endif

namespace htetro {
namespace fw {

enum ProbeMarker : uint8_t { kLoopBegin = 0x01, kLoopEnd = 0x02, kCoreBegin = 0x11, kCoreEnd = 0x12 };

#if defined(__AVR__)
inline void probe(uint8_t marker) { GPIOR0 = marker; }
#else
/// Native hook; null by default.
extern void (*g_probe_hook)(uint8_t marker);
inline void probe(uint8_t marker) {
  if (g_probe_hook) g_probe_hook(marker);
}
#endif

}  // namespace fw
}  // namespace htetro
