// Bit masks as text for reports: the numbers of the set bits.
#pragma once

#include <cstdint>
#include <string>

namespace htetro::host {

/// "0,2,3" for mask 0b1101 with first = 0 ("1,3,4" with first = 1: bit i
/// names item i + first); "-" when no bit is set.
std::string mask_items(uint8_t mask, int first = 0);

}  // namespace htetro::host
