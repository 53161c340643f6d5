// Ground truth from htetro-fw-sim (--truth-port): the plant's pose every
// 20 ms tick of simulated time, "t x y theta", at the start pose while the
// robot stands (htetro_sim/truth_publisher.hpp).
#include <gtest/gtest.h>
#include <stdlib.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>

#include "fw_sim_process.hpp"
#include "htetro_host/cli.hpp"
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

// Regression: `sim --sil --start` moved only track's estimate, not the
// simulated robot, and the run had no ground truth. Now the simulator starts
// at --start too and its true pose reaches the summary: from (1, 0.5, 0) to
// a waypoint 0.3 m ahead the true final distance is small (with the old
// start mismatch the plant ends ~1.1 m away, and no true distance is given).
TEST(Truth, SimSilStartsTheSimulatorAtTheStartPoseAndReportsTheTrueError) {
  ::setenv("HTETRO_FW_SIM", HTETRO_FW_SIM_EXE, 1);
  char course[] = "/tmp/htetro_sil_start_XXXXXX";
  const int fd = ::mkstemp(course);
  ASSERT_GE(fd, 0);
  ::close(fd);
  std::ofstream(course) << "x,y,theta\n1.3,0.5,0\n";
  std::ostringstream out, err;
  const int rc = htetro::host::run_cli(
      {"sim", "--sil", "--ideal", "--quiet", "--start", "1,0.5,0", "--course", course, "--timeout", "20"},
      out, err, false);
  std::remove(course);
  ASSERT_EQ(rc, 0) << err.str() << out.str();
  const std::string key = "true distance to the last waypoint: ";
  const size_t at = out.str().find(key);
  ASSERT_NE(at, std::string::npos) << out.str();
  const double d = std::stod(out.str().substr(at + key.size()));
  EXPECT_LT(d, 0.05) << out.str();
}

}  // namespace
