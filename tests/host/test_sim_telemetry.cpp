// The simulated robot reports what a real one's link would carry: SimRobot's
// ModuleTelemetry is the firmware's frame as the wire delivers it, mapped by
// the same module_telemetry_from() as SerialRobot's. (Before, SimRobot copied
// the firmware's floats field by field: its beta_d, propulsion scale and
// hinge estimate were finer than any real robot's, so the simulator's tracker
// saw other numbers than the hardware's would.)
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "htetro/link/send.hpp"
#include "htetro/link/telemetry.hpp"
#include "htetro_sim/sim_robot.hpp"

namespace htetro::host {
namespace {

namespace hl = htetro::link;

TEST(SimTelemetry, TheSimulatorsViewIsTheWiresView) {
  const htetro::RobotParams<double> params;
  SimRobot robot(htetro::Shape::O, params, SimConfig{}, Pose2{});
  ASSERT_TRUE(robot.error().empty()) << robot.error();
  int frames = 0;
  bool steered = false;
  for (int k = 0; k < 50; ++k) {
    ASSERT_EQ(robot.send_twist({0.1, 0.05, 0.3}), LinkStatus::Ok) << robot.last_error();
    ASSERT_EQ(robot.wait_for(0.02), LinkStatus::Ok) << robot.last_error();
    const std::optional<ModuleTelemetry> t = robot.receive_telemetry();
    if (!t) continue;
    ++frames;
    // The same firmware state through the wire's bytes.
    uint8_t payload[hl::kTelemetrySize];
    ASSERT_EQ(hl::encode(robot.link_telemetry(), payload, sizeof payload), hl::kTelemetrySize);
    hl::Telemetry decoded{};
    ASSERT_TRUE(hl::decode(payload, sizeof payload, &decoded).ok());
    const ModuleTelemetry wire = module_telemetry_from(decoded, t->stamp, params.wheel_radius);
    uint8_t sim_payload[hl::kTelemetrySize];
    ASSERT_EQ(hl::encode(t->frame, sim_payload, sizeof sim_payload), hl::kTelemetrySize);
    EXPECT_EQ(std::memcmp(payload, sim_payload, sizeof payload), 0) << "frame " << frames;
    for (size_t i = 0; i < 4; ++i) {
      EXPECT_EQ(t->beta(i), wire.beta(i)) << i;
      EXPECT_EQ(t->beta_d(i), wire.beta_d(i)) << i;
      EXPECT_EQ(t->wheel_left(i), wire.wheel_left(i)) << i;
      EXPECT_EQ(t->wheel_right(i), wire.wheel_right(i)) << i;
      EXPECT_EQ(t->speed[i], wire.speed[i]) << i;
      // beta_d in whole 1e-4 rad, as the wire carries it.
      EXPECT_NEAR(t->beta_d(i) * 1e4, std::round(t->beta_d(i) * 1e4), 1e-6) << i;
      steered = steered || std::fabs(t->beta_d(i)) > 0.01;
    }
    EXPECT_EQ(t->propulsion_scale(), wire.propulsion_scale());
    EXPECT_EQ(t->frame.mode, hl::RunMode::Twist);
    EXPECT_TRUE(t->frame.flags & hl::flag::kHandshake);
    // No link in process: its counters are zero, not whatever was in memory.
    EXPECT_EQ(t->frame.bad_frames, 0);
    EXPECT_EQ(t->frame.bad_crc, 0);
    EXPECT_EQ(t->frame.rejected, 0);
    EXPECT_EQ(t->frame.last_seq, 0);
  }
  EXPECT_GE(frames, 40);
  EXPECT_TRUE(steered);
}

}  // namespace
}  // namespace htetro::host
