// The firmware fuzzer's rig run as a test: every seed script holds every
// invariant and reaches the state it was written for, so the fuzzer starts
// from inputs that move the robot.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>

#include "app/command_interface.hpp"
#include "firmware_rig.hpp"

namespace {

using DriveMode = htetro::link::RunMode;
using namespace htetro_fuzz;

bool entered(const RigResult& r, DriveMode m) {
  return (r.modes_seen >> static_cast<uint8_t>(m)) & 1u;
}

RigResult run(const std::vector<uint8_t>& s) {
  return run_firmware_input(s.data(), s.size());
}

TEST(FirmwareFuzzRig, EverySeedHoldsTheInvariantsAndReachesItsState) {
  const std::vector<Seed> seeds = firmware_seeds();
  ASSERT_GE(seeds.size(), 8u);
  for (const Seed& s : seeds) {
    const RigResult r = run(s.script);
    EXPECT_EQ(r.violation, "") << s.name;
    EXPECT_TRUE(r.locked_seen) << s.name;
    EXPECT_GT(r.moving_ticks, 5u) << s.name << ": the seed must move the robot";
    EXPECT_GT(r.accepted, 4u) << s.name;
    if (s.name.find("twist") != std::string::npos) {
      EXPECT_TRUE(entered(r, DriveMode::Twist)) << s.name;
    }
    if (s.name.find("direct") != std::string::npos || s.name.find("manual") != std::string::npos) {
      EXPECT_TRUE(entered(r, DriveMode::DirectDrive)) << s.name;
    }
    if (s.name == "hinge_move") {
      EXPECT_TRUE(entered(r, DriveMode::Transform)) << s.name;
    }
    if (s.name.find("replay") != std::string::npos) {
      EXPECT_GE(r.rejected, 2u) << s.name;
    }
  }
}

TEST(FirmwareFuzzRig, ATruncatedOrEmptyScriptIsHandled) {
  EXPECT_EQ(run({}).violation, "");
  const std::vector<Seed> seeds = firmware_seeds();
  for (size_t cut : {1u, 2u, 7u, 33u}) {
    std::vector<uint8_t> s(seeds[0].script.begin(), seeds[0].script.begin() + static_cast<long>(cut));
    EXPECT_EQ(run(s).violation, "") << "cut at " << cut;
  }
}

// Every input the fuzzer once found breaking an invariant
// (tests/fuzz/regressions/, one file each, named after what broke) holds
// them all now.
TEST(FirmwareFuzzRig, EveryInputTheFuzzerFoundHoldsTheInvariantsNow) {
  size_t n = 0;
  for (const auto& e : std::filesystem::directory_iterator(HTETRO_FUZZ_REGRESSIONS_DIR)) {
    std::ifstream in(e.path(), std::ios::binary);
    const std::vector<uint8_t> script((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    ASSERT_FALSE(script.empty()) << e.path();
    EXPECT_EQ(run(script).violation, "") << e.path().filename();
    ++n;
  }
  EXPECT_GE(n, 1u);
}

}  // namespace
