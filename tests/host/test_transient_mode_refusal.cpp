// The host's line when the firmware refuses transient_mode
// (host/link/transient_mode_refusal.hpp): an image built without the
// ICR-path mode is named as such with the way to build one with it; any
// other refusal shows the firmware's error; no answer says so.
#include <gtest/gtest.h>

#include <string>

#include "htetro_host/transient_mode_refusal.hpp"

namespace htetro::host {
namespace {

link::Nack set_param_nack(link::Error e) {
  return link::Nack{7, static_cast<uint8_t>(link::MsgType::SetParam), e, 3};
}

TEST(TransientModeRefusal, IcrPathRefusedOutOfRangeIsAFirmwareWithoutTheMode) {
  const link::Nack n = set_param_nack(link::Error::OutOfRange);
  EXPECT_TRUE(firmware_lacks_icr_path(LinkStatus::Rejected, n, 1.0));
  const std::string line = transient_mode_refusal(LinkStatus::Rejected, n, 1.0);
  EXPECT_NE(line.find("transient_mode = 1 (icr-path)"), std::string::npos) << line;
  EXPECT_NE(line.find("built without the ICR-path mode"), std::string::npos) << line;
  EXPECT_NE(line.find("-DHTETRO_FW_ICR_PATH=ON"), std::string::npos) << line;
  EXPECT_EQ(line.find('\n'), std::string::npos) << line;
}

TEST(TransientModeRefusal, OtherRefusalsShowTheFirmwaresError) {
  // Not at rest: the mode may well be built.
  const link::Nack busy = set_param_nack(link::Error::WrongState);
  EXPECT_FALSE(firmware_lacks_icr_path(LinkStatus::Rejected, busy, 1.0));
  EXPECT_EQ(transient_mode_refusal(LinkStatus::Rejected, busy, 1.0),
            "the firmware refused transient_mode = 1 (icr-path): WrongState (detail 3)");
  // The lambda rule refused: every build has it.
  const link::Nack range = set_param_nack(link::Error::OutOfRange);
  EXPECT_FALSE(firmware_lacks_icr_path(LinkStatus::Rejected, range, 0.0));
  EXPECT_EQ(transient_mode_refusal(LinkStatus::Rejected, range, 0.0),
            "the firmware refused transient_mode = 0 (lambda): OutOfRange (detail 3)");
  // A timeout leaves an older Nack in the client: not a refusal.
  EXPECT_FALSE(firmware_lacks_icr_path(LinkStatus::Timeout, range, 1.0));
  EXPECT_EQ(transient_mode_refusal(LinkStatus::Timeout, range, 1.0),
            "no answer from the firmware to transient_mode = 1 (icr-path): the link timed out");
}

}  // namespace
}  // namespace htetro::host
