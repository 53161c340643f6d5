#include "htetro_host/mask_text.hpp"

namespace htetro::host {

std::string mask_items(uint8_t mask, int first) {
  std::string s;
  for (int i = 0; i < 8; ++i) {
    if (!((mask >> i) & 1)) continue;
    if (!s.empty()) s += ',';
    s += std::to_string(i + first);
  }
  return s.empty() ? "-" : s;
}

}  // namespace htetro::host
