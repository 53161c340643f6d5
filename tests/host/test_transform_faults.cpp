// Faults during a hinge move, on the real firmware in the in-process
// simulator: every wheel at zero within one tick of the fault, the fault
// latched, the magnets of the latched hinges still on; and the refusals of
// a move requested in the wrong state.
#include <gtest/gtest.h>

#include <cmath>

#include "htetro/htetro.hpp"
#include "htetro_sim/sim_robot.hpp"

using namespace htetro::host;
using htetro::Shape;
namespace fw = htetro::fw;

namespace {

constexpr double kTick = 0.02;  // [s]

bool wheels_zero(const fw::Firmware& f) {
  for (int i = 0; i < 4; ++i) {
    if (f.output().left[i] != 0.0f || f.output().right[i] != 0.0f) return false;
  }
  return true;
}

/// Runs until pred() or `seconds`; returns the robot time it held (or -1).
template <typename P>
double run_until(SimRobot& r, double seconds, P pred) {
  const double end = r.now() + seconds;
  while (r.now() < end) {
    r.wait_for(0.001);
    if (pred()) return r.now();
  }
  return -1.0;
}

/// O -> I is one move: hinge 2 from 180 to 0 deg, blocks 3 and 4 turn;
/// hinges 1 and 3 stay latched by sets 0 and 5.
constexpr uint8_t kHinge = 1;
constexpr int16_t kTo = 0;
constexpr uint8_t kHeldSets = 0x01 | 0x20;

/// Starts the O -> I move and runs until the hinge is turning, feeding the
/// move's keep-alive.
void start_turning(SimRobot& r) {
  ASSERT_EQ(r.move_hinge(kHinge, kTo), LinkStatus::Ok) << r.last_error();
  double sent = r.now();
  const double t = run_until(r, 5.0, [&] {
    if (r.now() - sent >= 0.1) {
      r.move_hinge(kHinge, kTo);
      sent = r.now();
    }
    return r.firmware().mover().phase() == fw::MovePhase::Turning &&
           std::fabs(r.plant().hinge(kHinge) - M_PI) > 0.2;
  });
  ASSERT_GT(t, 0.0) << "the hinge never started turning";
}

}  // namespace

TEST(TransformFaults, LatchedHingeSwitchOpeningMidMoveStopsAtOnce) {
  SimRobot r(Shape::O, htetro::RobotParams<double>(), SimConfig::ideal(), Pose2{});
  start_turning(r);
  r.board().devices().force_switch_open(5, true);  // hinge 3's latch opens
  const double opened = r.now();
  const double stopped =
      run_until(r, 0.5, [&] { return (r.firmware().faults() & htetro::link::fault::kShapeMismatch) != 0; });
  ASSERT_GT(stopped, 0.0);
  r.wait_for(kTick);  // the tick that latched it sends zero
  EXPECT_TRUE(wheels_zero(r.firmware()));
  EXPECT_LE(r.now() - opened, 2 * kTick + 0.006) << "debounce (5 ms) + the tick that sees it + its output";
  EXPECT_EQ(r.board().devices().magnets() & 0x01, 0x01) << "hinge 1's magnet stays on";
  EXPECT_EQ(r.firmware().lock().state(), fw::LockState::Lost);
  EXPECT_EQ(r.move_hinge(kHinge, kTo), LinkStatus::Rejected);  // faulted: refused
}

TEST(TransformFaults, BlockedHingeIsAStallFault) {
  SimRobot r(Shape::O, htetro::RobotParams<double>(), SimConfig::ideal(), Pose2{});
  r.board().devices().jam_hinge(kHinge, true);
  ASSERT_EQ(r.move_hinge(kHinge, kTo), LinkStatus::Ok);
  double sent = r.now();
  const double t = run_until(r, 30.0, [&] {
    if (r.now() - sent >= 0.1) {
      r.move_hinge(kHinge, kTo);
      sent = r.now();
    }
    return (r.firmware().faults() & htetro::link::fault::kHingeStall) != 0;
  });
  ASSERT_GT(t, 0.0) << "a jammed hinge must end in a stall fault";
  r.wait_for(kTick);
  EXPECT_TRUE(wheels_zero(r.firmware()));
  EXPECT_EQ(r.board().devices().magnets() & kHeldSets, kHeldSets);
  EXPECT_NEAR(r.plant().hinge(kHinge), M_PI, 1e-6);  // it never moved
}

TEST(TransformFaults, LinkCutMidMoveStopsByTheWatchdog) {
  SimRobot r(Shape::O, htetro::RobotParams<double>(), SimConfig::ideal(), Pose2{});
  start_turning(r);
  const double cut = r.now();  // no keep-alive from here on
  const double zero = run_until(r, 1.0, [&] { return wheels_zero(r.firmware()); });
  ASSERT_GT(zero, 0.0);
  EXPECT_LE(zero - cut, 0.25 + kTick);
  const double tripped =
      run_until(r, 1.0, [&] { return (r.firmware().faults() & htetro::link::fault::kWatchdog) != 0; });
  EXPECT_GT(tripped + 1e-9, zero - kTick);
  EXPECT_EQ(r.board().devices().magnets() & kHeldSets, kHeldSets);
}

TEST(TransformFaults, MovesAreRefusedWhileDrivingFaultedOrUnlatched) {
  SimRobot r(Shape::O, htetro::RobotParams<double>(), SimConfig::ideal(), Pose2{});
  // While driving.
  ASSERT_EQ(r.send_twist({0.1, 0.0, 0.0}), LinkStatus::Ok);
  r.wait_for(0.2);
  EXPECT_EQ(r.move_hinge(kHinge, kTo), LinkStatus::Rejected);
  EXPECT_NE(r.last_error().find("WrongState (mode Twist)"), std::string::npos) << r.last_error();
  // A move through another block: O's hinge 1 to 180 folds block 1 onto block 4.
  r.send_twist({0.0, 0.0, 0.0});
  r.firmware().stop();
  r.wait_for(0.5);
  EXPECT_EQ(r.move_hinge(0, 180), LinkStatus::Rejected);
  EXPECT_NE(r.last_error().find("collide"), std::string::npos) << r.last_error();
  // Not latched in a known state (lock released).
  ASSERT_EQ(r.firmware().release_lock(), htetro::link::Error::Ok);
  EXPECT_EQ(r.move_hinge(kHinge, kTo), LinkStatus::Rejected);
  EXPECT_NE(r.last_error().find("WrongState (mode Unlocked)"), std::string::npos) << r.last_error();
  // Faulted.
  r.board().devices().force_switch_open(0, true);
  ASSERT_EQ(r.firmware().confirm_shape(Shape::O), htetro::link::Error::Ok);
  r.wait_for(2.5);  // the lock times out: fault
  EXPECT_NE(r.firmware().faults(), 0);
  EXPECT_EQ(r.move_hinge(kHinge, kTo), LinkStatus::Rejected);
}
