// The shared vocabulary (htetro/link/vocabulary.hpp): the wire values of
// protocol 3 stay what they were, the generated masks equal the firmware's
// former hand-written ones, and every word has one unique name.
#include <gtest/gtest.h>

#include <set>
#include <string>

#include "htetro/link/vocabulary.hpp"

namespace hl = htetro::link;

TEST(Vocabulary, FaultBitsAreTheWireBitsOfProtocol3) {
  EXPECT_EQ(hl::fault::kWatchdog, 1u << 0);
  EXPECT_EQ(hl::fault::kMotorComms, 1u << 1);
  EXPECT_EQ(hl::fault::kEncoder, 1u << 2);
  EXPECT_EQ(hl::fault::kMotorDriver, 1u << 3);
  EXPECT_EQ(hl::fault::kLock, 1u << 5);
  EXPECT_EQ(hl::fault::kShapeMismatch, 1u << 6);
  EXPECT_EQ(hl::fault::kCalibration, 1u << 9);
  EXPECT_EQ(hl::fault::kWatchdogReset, 1u << 10);
  EXPECT_EQ(hl::fault::kController, 1u << 11);
  EXPECT_EQ(hl::fault::kHingeStall, 1u << 12);
}

TEST(Vocabulary, StopMasksAreGeneratedFromTheList) {
  // Hard stop: shape mismatch, encoder, motor comms, motor driver, watchdog
  // reset, controller, hinge stall. The command watchdog ramps; lock and
  // calibration faults do not block motion by themselves.
  EXPECT_EQ(hl::fault::kHardStop,
            (1u << 1) | (1u << 2) | (1u << 3) | (1u << 6) | (1u << 10) | (1u << 11) | (1u << 12));
  EXPECT_EQ(hl::fault::kMotionBlocking, hl::fault::kHardStop | hl::fault::kWatchdog);
  EXPECT_EQ(hl::fault::kMotionBlocking & (hl::fault::kLock | hl::fault::kCalibration), 0u);
}

TEST(Vocabulary, FaultNamesAreUniqueAndReservedBitsHaveNone) {
  std::set<std::string> names;
  int named = 0;
  for (uint8_t b = 0; b < 16; ++b) {
    const char* n = hl::fault_name(b);
    if (!n) continue;
    ++named;
    names.insert(n);
  }
  EXPECT_EQ(named, 10);
  EXPECT_EQ(names.size(), 10u);
  EXPECT_STREQ(hl::fault_name(0), "watchdog");
  EXPECT_STREQ(hl::fault_name(12), "hinge_stall");
  for (uint8_t reserved : std::initializer_list<uint8_t>{4, 7, 8, 13, 14, 15})
    EXPECT_EQ(hl::fault_name(reserved), nullptr) << int(reserved);
}

TEST(Vocabulary, RunModesAndErrorsKeepTheirValuesAndNames) {
  EXPECT_EQ(hl::kRunModeCount, 7);
  EXPECT_EQ(static_cast<int>(hl::RunMode::Faulted), 5);
  EXPECT_EQ(static_cast<int>(hl::RunMode::Transform), 6);
  EXPECT_STREQ(hl::mode_name(hl::RunMode::DirectDrive), "DirectDrive");
  EXPECT_STREQ(hl::mode_name(static_cast<hl::RunMode>(7)), "?");
  EXPECT_EQ(hl::kErrorCount, 17);
  std::set<std::string> names;
  for (uint8_t e = 0; e < hl::kErrorCount; ++e) names.insert(hl::error_name(static_cast<hl::Error>(e)));
  EXPECT_EQ(names.size(), 17u);
  EXPECT_EQ(names.count("?"), 0u);
  EXPECT_STREQ(hl::error_name(hl::Error::WrongState), "WrongState");
  EXPECT_EQ(static_cast<int>(hl::Error::NoFreeMove), 16);
  EXPECT_STREQ(hl::error_name(static_cast<hl::Error>(17)), "?");
}

// The names are constant expressions: a table can be checked at compile time.
static_assert(hl::fault_name(3)[0] == 'm', "fault_name is constexpr");
static_assert(hl::fault::kHardStop != 0, "kHardStop is generated at compile time");
