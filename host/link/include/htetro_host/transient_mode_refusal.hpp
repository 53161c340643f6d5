// The one line the host prints when the firmware does not take
// transient_mode (SetParam after connect: `htetro track --transient`,
// `htetro-avr-sim --bench --transient`).
#pragma once

#include <string>

#include "htetro/link/replies.hpp"
#include "htetro_host/link_status.hpp"

namespace htetro::host {

/// Whether the firmware refused transient_mode = mode because it is built
/// without the ICR-path mode: mode is icr-path (1, inside the parameter's
/// range, so only that firmware build refuses it: HTETRO_FW_ICR_PATH=OFF,
/// the AVR image's default) and the SetParam came back Rejected with
/// OutOfRange (nack: the client's last).
bool firmware_lacks_icr_path(LinkStatus s, const link::Nack& nack, double mode);

/// "the firmware refused transient_mode = 1 (icr-path): ..." naming the
/// parameter and why: the missing build capability and how to build a
/// firmware with it, the firmware's refusal (nack), or no answer.
std::string transient_mode_refusal(LinkStatus s, const link::Nack& nack, double mode);

}  // namespace htetro::host
