#include "hal/probe.hpp"

#if !defined(__AVR__)
namespace htetro {
namespace fw {
void (*g_probe_hook)(uint8_t marker) = nullptr;
}  // namespace fw
}  // namespace htetro
#endif
