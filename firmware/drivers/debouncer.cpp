#include "drivers/debouncer.hpp"

namespace htetro {
namespace fw {

void Debouncer::reset(uint8_t samples, uint8_t initial) {
  samples_ = samples == 0 ? 1 : samples;
  stable_ = initial;
  opened_ = 0;
  for (uint8_t i = 0; i < 8; ++i) count_[i] = 0;
}

uint8_t Debouncer::update(uint8_t raw) {
  for (uint8_t i = 0; i < 8; ++i) {
    const uint8_t bit = static_cast<uint8_t>(1u << i);
    if ((raw & bit) == (stable_ & bit)) {
      count_[i] = 0;
    } else if (++count_[i] >= samples_) {
      stable_ = static_cast<uint8_t>(stable_ ^ bit);
      if (!(stable_ & bit)) opened_ = static_cast<uint8_t>(opened_ | bit);
      count_[i] = 0;
    }
  }
  return stable_;
}

}  // namespace fw
}  // namespace htetro
