// Ground truth from htetro-fw-sim (--truth-port): the plant's pose every
// 20 ms tick of simulated time, "t x y theta", at the start pose while the
// robot stands (htetro_sim/truth_publisher.hpp).
#include <gtest/gtest.h>

#include <cmath>

#include "fw_sim_process.hpp"
#include "htetro_sim/truth_publisher.hpp"
#include "truth_receiver.hpp"

namespace {

using htetro_test::FwSim;
using htetro_test::TruthReceiver;

TEST(Truth, PublisherSendsOnePosePerTickPeriod) {
  TruthReceiver rx;
  ASSERT_TRUE(rx.ok());
  htetro::sim::TruthPublisher pub(rx.port());
  ASSERT_TRUE(pub.ok()) << pub.error();
  for (int ms = 0; ms <= 100; ++ms) pub.update(ms * 1e-3, {0.5, -0.25, 0.1});
  EXPECT_EQ(pub.sent(), 6);  // t = 0, 0.02, ..., 0.1
}

TEST(Truth, FwSimPublishesThePlantPoseEveryTick) {
  TruthReceiver rx;
  ASSERT_TRUE(rx.ok());
  FwSim sim({"--ideal", "--start", "0.4,-0.3,30", "--truth-port", std::to_string(rx.port())});
  ASSERT_FALSE(sim.path().empty()) << sim.stderr_text();
  const std::vector<htetro::host::PoseMeasurement> poses = rx.collect(1.0);
  htetro_test::expect_one_pose_per_tick(poses, 30u);
  ASSERT_FALSE(HasFatalFailure()) << sim.stderr_text();
  EXPECT_NEAR(poses.back().pose.x, 0.4, 1e-6);
  EXPECT_NEAR(poses.back().pose.y, -0.3, 1e-6);
  EXPECT_NEAR(poses.back().pose.theta, 30.0 * M_PI / 180.0, 1e-6);
}

}  // namespace
