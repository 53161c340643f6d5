#include "htetro_host/transient_mode_refusal.hpp"

#include <cstdio>

#include "htetro/link/vocabulary.hpp"
#include "htetro_host/transient_mode.hpp"

namespace htetro::host {

bool firmware_lacks_icr_path(LinkStatus s, const link::Nack& nack, double mode) {
  return s == LinkStatus::Rejected && mode == 1.0 && nack.error == link::Error::OutOfRange &&
         nack.type == static_cast<uint8_t>(link::MsgType::SetParam);
}

std::string transient_mode_refusal(LinkStatus s, const link::Nack& nack, double mode) {
  if (firmware_lacks_icr_path(s, nack, mode)) {
    return "the firmware refused transient_mode = 1 (icr-path): its image is built without the ICR-path "
           "mode; build one with it (cmake -DHTETRO_FW_ICR_PATH=ON, docs/firmware.md)";
  }
  char b[160];
  if (s == LinkStatus::Rejected) {
    std::snprintf(b, sizeof b, "the firmware refused transient_mode = %g (%s): %s (detail %u)", mode,
                  transient_mode_name(mode), link::error_name(nack.error), nack.detail);
  } else {
    std::snprintf(b, sizeof b, "no answer from the firmware to transient_mode = %g (%s): the link %s", mode,
                  transient_mode_name(mode), s == LinkStatus::Closed ? "closed" : "timed out");
  }
  return b;
}

}  // namespace htetro::host
