// Parameters through the firmware: every writable id of the one parameter
// list round-trips through set_param/get_param, out-of-range values are
// refused, and the values survive a reboot on the SITL board (EEPROM block,
// app/param_store.hpp); a corrupt or foreign block falls back to the
// defaults and raises params_defaulted (telemetry flag kParamsDefaulted).
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <vector>

#include "app/firmware.hpp"
#include "app/link_server.hpp"
#include "app/param_store.hpp"
#include "htetro/link/param_table.hpp"
#include "htetro_sim/sitl_board.hpp"

namespace {

using namespace htetro;
using fw::ParamId;
namespace hl = htetro::link;

std::vector<uint8_t> writable_ids() {
  std::vector<uint8_t> ids;
  for (uint8_t id = 0; id < hl::kParamIdLimit; ++id) {
    hl::ParamInfo info;
    if (hl::param_info(id, &info) && info.writable) ids.push_back(id);
  }
  return ids;
}

/// A value inside id's range, different from `now`, exact in float, and
/// acceptable to the firmware's own rules (a switch mask watches every hinge).
float other_value(uint8_t id, float now) {
  hl::ParamInfo info{};
  EXPECT_TRUE(hl::param_info(id, &info));
  const uint8_t ls = static_cast<uint8_t>(ParamId::LockSwitches);
  if (id >= ls && id < ls + kShapeCount) return now == 0x7F ? 0x25 : 0x7F;
  if (id == static_cast<uint8_t>(ParamId::TelemetryHz))
    return now == 50.0f ? 10.0f : 50.0f;  // 50, 25 or 10 only
  float v = info.min + 0.375f * (info.max - info.min);
  if (info.integer) v = static_cast<float>(static_cast<int32_t>(v));
  // Three decimals: a value the scaled fields (watchdog_timeout in ms) hold exactly.
  if (!info.integer && info.max - info.min > 0.01f)
    v = static_cast<float>(static_cast<double>(std::round(v * 1000.0f)) / 1000.0);
  if (v == now) v = info.integer ? v + 1.0f : info.min + 0.625f * (info.max - info.min);
  return v;
}

// fw::Firmware has virtual functions (the CommandInterface) and no virtual
// destructor; clang rejects deleting such a class unless it is final
// (-Wdelete-non-abstract-non-virtual-dtor). The fixture owns this final one.
struct BootedFirmware final : fw::Firmware {
  using fw::Firmware::Firmware;
};

class ParamBoardTest : public ::testing::Test {
 protected:
  ParamBoardTest() : board(Shape::O, RobotParams<double>(), host::SimConfig::ideal(), host::Pose2{}) {
    boot();
  }
  /// A fresh fw::Firmware on the same board (same EEPROM): a reset.
  void boot() {
    firmware.reset();
    firmware = std::make_unique<BootedFirmware>(board.hal(), board.encoder());
    firmware->begin();
  }
  float get(uint8_t id) {
    float v = -12345.0f;
    EXPECT_EQ(firmware->get_param(static_cast<ParamId>(id), &v), hl::Error::Ok) << hl::param_name(id);
    return v;
  }
  bool flag_in_telemetry() {
    hl::Telemetry lt;
    firmware->telemetry(&lt);
    return (lt.flags & hl::flag::kParamsDefaulted) != 0;
  }

  sim::SitlBoard board;
  std::unique_ptr<BootedFirmware> firmware;
};

TEST_F(ParamBoardTest, EveryWritableIdRoundTripsThroughTheFirmware) {
  const std::vector<uint8_t> ids = writable_ids();
  ASSERT_EQ(ids.size(), 40u);  // 14 RobotParams + 12 firmware + 2 x 7 lock entries
  for (uint8_t id : ids) {
    const float v = other_value(id, get(id));
    ASSERT_EQ(firmware->set_param(static_cast<ParamId>(id), v), hl::Error::Ok)
        << hl::param_name(id) << " = " << v;
    EXPECT_FLOAT_EQ(get(id), v) << hl::param_name(id);
  }
}

TEST_F(ParamBoardTest, OutOfRangeAndFractionalValuesAreRefusedAndChangeNothing) {
  for (uint8_t id : writable_ids()) {
    hl::ParamInfo info;
    ASSERT_TRUE(hl::param_info(id, &info));
    const float before = get(id);
    const float span = info.max - info.min;
    EXPECT_EQ(firmware->set_param(static_cast<ParamId>(id), info.max + 0.01f * span + 1.0f),
              hl::Error::OutOfRange)
        << hl::param_name(id);
    EXPECT_EQ(firmware->set_param(static_cast<ParamId>(id), info.min - 0.01f * span - 1.0f),
              hl::Error::OutOfRange)
        << hl::param_name(id);
    if (info.integer) {
      EXPECT_EQ(firmware->set_param(static_cast<ParamId>(id), info.min + 0.5f), hl::Error::OutOfRange)
          << hl::param_name(id);
    }
    EXPECT_EQ(get(id), before) << hl::param_name(id);
  }
  // Read-only ids are refused too.
  EXPECT_EQ(firmware->set_param(ParamId::BlockSide, 0.25f), hl::Error::OutOfRange);
}

TEST_F(ParamBoardTest, FlipHysteresisIsAParameterOfTheController) {
  EXPECT_FLOAT_EQ(get(static_cast<uint8_t>(ParamId::FlipHysteresis)), 10.0f * 3.14159265f / 180.0f);
  ASSERT_EQ(firmware->set_param(ParamId::FlipHysteresis, 0.25f), hl::Error::Ok);
  boot();
  EXPECT_EQ(get(static_cast<uint8_t>(ParamId::FlipHysteresis)), 0.25f);
}

TEST_F(ParamBoardTest, ParametersSurviveAReset) {
  EXPECT_FALSE(firmware->params_defaulted());  // blank EEPROM: defaults, not an error
  std::vector<std::pair<uint8_t, float>> set;
  for (uint8_t id : writable_ids()) {
    const float v = other_value(id, get(id));
    ASSERT_EQ(firmware->set_param(static_cast<ParamId>(id), v), hl::Error::Ok) << hl::param_name(id);
    set.emplace_back(id, v);
  }
  boot();
  EXPECT_FALSE(firmware->params_defaulted());
  EXPECT_FALSE(flag_in_telemetry());
  for (const auto& p : set) EXPECT_FLOAT_EQ(get(p.first), p.second) << hl::param_name(p.first);
  // The calibration beside the block is intact.
  EXPECT_EQ(firmware->faults() & hl::fault::kCalibration, 0u);
}

TEST_F(ParamBoardTest, ACorruptBlockFallsBackToTheDefaultsAndSaysSo) {
  ASSERT_EQ(firmware->set_param(ParamId::SteerKp, 9.0f), hl::Error::Ok);
  ASSERT_EQ(firmware->set_param(ParamId::DebounceMs, 9.0f), hl::Error::Ok);
  boot();
  ASSERT_EQ(get(static_cast<uint8_t>(ParamId::SteerKp)), 9.0f);
  board.storage().bytes[fw::kParamEepromAddress + fw::kParamHeaderSize + 7] ^= 0x10;  // one bit of entry 1
  boot();
  EXPECT_TRUE(firmware->params_defaulted());
  EXPECT_TRUE(flag_in_telemetry());
  hl::ParamInfo info;
  for (uint8_t id = 0; id < static_cast<uint8_t>(ParamId::LockMagnets); ++id) {
    if (hl::param_info(id, &info)) {
      EXPECT_FLOAT_EQ(get(id), info.def) << hl::param_name(id);
    }
  }
  EXPECT_EQ(firmware->config().safety.debounce_ms, 5u);
  // The next accepted set stores a good block and clears the flag.
  ASSERT_EQ(firmware->set_param(ParamId::SteerKp, 7.0f), hl::Error::Ok);
  EXPECT_FALSE(firmware->params_defaulted());
  boot();
  EXPECT_FALSE(firmware->params_defaulted());
  EXPECT_EQ(get(static_cast<uint8_t>(ParamId::SteerKp)), 7.0f);
}

TEST_F(ParamBoardTest, ABlockOfAnotherVersionFallsBackToTheDefaults) {
  ASSERT_EQ(firmware->set_param(ParamId::SteerKp, 9.0f), hl::Error::Ok);
  board.storage().bytes[fw::kParamEepromAddress + 2] = fw::kParamBlockVersion + 1;
  boot();
  EXPECT_TRUE(firmware->params_defaulted());
  EXPECT_EQ(get(static_cast<uint8_t>(ParamId::SteerKp)), 6.0f);
}

TEST_F(ParamBoardTest, AStoredValueTheTableRefusesFallsBackToTheDefaults) {
  // A block with a valid CRC whose switch mask watches no hinge (as an older
  // firmware with looser rules might have written): refused as a whole.
  struct Src {
    static bool next(const void*, uint8_t i, uint8_t* id, float* v) {
      if (i > 1) return false;
      *id = i == 0 ? static_cast<uint8_t>(ParamId::SteerKp) : static_cast<uint8_t>(ParamId::LockSwitches);
      *v = i == 0 ? 9.0f : 0.0f;
      return true;
    }
  };
  ASSERT_EQ(fw::store_param_block(board.storage(), Src::next, nullptr), fw::ParamBlockStatus::Ok);
  boot();
  EXPECT_TRUE(firmware->params_defaulted());
  EXPECT_EQ(get(static_cast<uint8_t>(ParamId::SteerKp)), 6.0f);
}

TEST(ParamStore, TheBlockFitsItsReserveAndLeavesTheCalibrationAlone) {
  EXPECT_GE(fw::kParamEepromAddress, fw::kCalEepromAddress + fw::kCalImageSize);
  EXPECT_LE(writable_ids().size(), fw::kParamBlockMaxEntries);
  EXPECT_LE(fw::kParamEepromAddress + fw::kParamBlockReserved, 4096);
}

}  // namespace
