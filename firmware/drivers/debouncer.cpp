#include "drivers/debouncer.hpp"

namespace htetro {
namespace fw {

void Debouncer::reset(uint8_t window_ms, uint8_t initial) {
  window_us_ = static_cast<uint32_t>(window_ms) * 1000u;
  stable_ = initial;
  opened_ = 0;
  pending_ = 0;
}

uint8_t Debouncer::update(uint8_t raw, uint32_t now_us) {
  const uint8_t differ = static_cast<uint8_t>(raw ^ stable_);
  pending_ = static_cast<uint8_t>(pending_ & differ);  // an agreeing sample restarts the wait
  if (differ == 0) return stable_;
  for (uint8_t i = 0; i < 8; ++i) {
    const uint8_t bit = static_cast<uint8_t>(1u << i);
    if (!(differ & bit)) continue;
    if (!(pending_ & bit)) {
      pending_ = static_cast<uint8_t>(pending_ | bit);
      since_us_[i] = now_us;
    }
    if (now_us - since_us_[i] >= window_us_) {
      stable_ = static_cast<uint8_t>(stable_ ^ bit);
      pending_ = static_cast<uint8_t>(pending_ & ~bit);
      if (!(stable_ & bit)) opened_ = static_cast<uint8_t>(opened_ | bit);
    }
  }
  return stable_;
}

}  // namespace fw
}  // namespace htetro
