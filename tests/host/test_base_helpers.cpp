// The base room's shared helpers: the mask formatter of the planner's table
// and the transformer's messages, and the bounded "stop, then wait for the
// wheels at zero" of the runner and `htetro track`.
#include <gtest/gtest.h>

#include <cmath>
#include <deque>

#include "../support/tolerances.hpp"
#include "htetro_host/mask_text.hpp"
#include "htetro_host/robot_stop.hpp"

namespace htetro::host {
namespace {

TEST(MaskItems, NamesTheSetBitsFromFirst) {
  EXPECT_EQ(mask_items(0b1101), "0,2,3");
  EXPECT_EQ(mask_items(0b1101, 1), "1,3,4");
  EXPECT_EQ(mask_items(0x80), "7");
  EXPECT_EQ(mask_items(0xFF, 1), "1,2,3,4,5,6,7,8");
  EXPECT_EQ(mask_items(0), "-");
  EXPECT_EQ(mask_items(0, 1), "-");
}

/// A robot whose telemetry frames are scripted: one frame (or none) per
/// 10 ms wait; counts Stop and waits.
class ScriptedRobot : public RobotInterface {
 public:
  std::deque<std::optional<ModuleTelemetry>> frames;
  int stops = 0, waits = 0, fail_at_wait = -1;
  double t = 0.0;
  LinkStatus set_shape(htetro::Shape) override { return LinkStatus::Ok; }
  LinkStatus send_twist(const htetro::BodyTwist<double>&) override { return LinkStatus::Ok; }
  LinkStatus stop() override { return ++stops, LinkStatus::Ok; }
  std::optional<PoseMeasurement> receive_pose() override { return std::nullopt; }
  std::optional<ModuleTelemetry> receive_telemetry() override {
    if (frames.empty()) return std::nullopt;
    std::optional<ModuleTelemetry> f = frames.front();
    frames.pop_front();
    return f;
  }
  double now() const override { return t; }
  LinkStatus wait_for(double s) override {
    if (waits++ == fail_at_wait) return LinkStatus::Closed;
    t += s;
    return LinkStatus::Ok;
  }
};

ModuleTelemetry wheels(double left0) {
  ModuleTelemetry m;
  m.frame.wheel_mrad[0] = static_cast<int16_t>(std::lround(left0 * 1e3));  // wheel 0: module 1's left
  return m;
}

TEST(StopAndWaitForZeroWheels, StopsAndReturnsTheTimeToTheFirstFrameAtRest) {
  ScriptedRobot r;
  r.frames = {wheels(3.0), std::nullopt, wheels(-0.5), wheels(0.0), wheels(2.0)};
  const double took = stop_and_wait_for_zero_wheels(r, 1.0);
  EXPECT_EQ(r.stops, 1);
  EXPECT_EQ(r.waits, 4);  // the 4th frame is the first at rest
  EXPECT_NEAR(took, 0.04, htetro_test::kDoubleRoundoff);
}

TEST(StopAndWaitForZeroWheels, ARightWheelStillTurningIsNotAtRest) {
  ScriptedRobot r;
  ModuleTelemetry right;
  right.frame.wheel_mrad[7] = 100;  // module 4's right wheel, 0.1 rad/s
  r.frames = {right, wheels(0.0)};
  EXPECT_NEAR(stop_and_wait_for_zero_wheels(r, 1.0), 0.02, htetro_test::kDoubleRoundoff);
}

TEST(StopAndWaitForZeroWheels, GivesUpAfterTheBoundWithoutAFrameAtRest) {
  ScriptedRobot r;
  for (int k = 0; k < 500; ++k) r.frames.push_back(wheels(1.0));
  EXPECT_LT(stop_and_wait_for_zero_wheels(r, 2.0), 0.0);
  EXPECT_EQ(r.waits, 200);  // 2 s in 10 ms steps, a whole number of them
}

TEST(StopAndWaitForZeroWheels, ALinkFailureWhileWaitingEndsTheWait) {
  ScriptedRobot r;
  r.fail_at_wait = 2;
  for (int k = 0; k < 10; ++k) r.frames.push_back(wheels(1.0));
  r.frames.push_back(wheels(0.0));
  EXPECT_LT(stop_and_wait_for_zero_wheels(r, 1.0), 0.0);
  EXPECT_EQ(r.waits, 3);
}

}  // namespace
}  // namespace htetro::host
