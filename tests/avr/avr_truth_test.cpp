// Ground truth from htetro-avr-sim (--truth-port), the real .elf under
// simavr: the plant's pose every 20 ms of simulated time, as htetro-fw-sim
// publishes it (tests/sil/test_sil_truth.cpp), for `htetro track --truth`.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdio>

#include "fw_sim_process.hpp"
#include "truth_receiver.hpp"

namespace {

TEST(AvrSimTruth, PublishesThePlantPoseEveryTick) {
  htetro_test::TruthReceiver rx;
  ASSERT_TRUE(rx.ok());
  htetro_test::FwSim sim(HTETRO_AVR_SIM_EXE, {"--ideal", "--shape", "O", "--truth-port",
                                              std::to_string(rx.port()), HTETRO_AVR_SIM_FIRMWARE});
  ASSERT_FALSE(sim.path().empty()) << sim.stderr_text();
  // 60 ticks (1.2 s simulated), however slowly a loaded machine runs simavr;
  // 30 s of wall time is a give-up bound.
  const auto w0 = std::chrono::steady_clock::now();
  const std::vector<htetro::host::PoseMeasurement> poses = rx.collect_count(60u, 30.0);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - w0).count();
  std::printf(
      "real-time margin: %zu ticks (%.2f s simulated) took %.2f s of wall time (%.2fx real time); "
      "%ld received, so %ld replaced before the receiver polled\n",
      poses.size(), 0.02 * static_cast<double>(poses.size()), wall,
      0.02 * static_cast<double>(poses.size()) / wall, rx.received(),
      rx.received() - static_cast<long>(poses.size()));
  htetro_test::expect_one_pose_per_tick(poses, 60u);
  ASSERT_FALSE(HasFatalFailure()) << sim.stderr_text();
  // Nobody drives it: the plant stands at the start pose (the origin).
  EXPECT_NEAR(poses.back().pose.x, 0.0, 1e-6);
  EXPECT_NEAR(poses.back().pose.y, 0.0, 1e-6);
  EXPECT_NEAR(poses.back().pose.theta, 0.0, 1e-6);
  EXPECT_TRUE(sim.alive());
}

}  // namespace
