// The stale-pose rule of run_course (runner.hpp): when poses stop the robot
// is commanded to a zero twist within pose_timeout, the held twist is not
// resent, fresh poses resume the run, and pose_give_up ends it. A scripted
// RobotInterface: an ideal kinematic robot whose pose sensor can go silent.
#include <gtest/gtest.h>

#include <cmath>
#include <sstream>
#include <vector>

#include "htetro_host/runner.hpp"

using namespace htetro::host;

namespace {

struct SentTwist {
  double t;
  htetro::BodyTwist<double> twist;
};

/// Integrates the held twist exactly; poses every pose_period while
/// t < silent_from or t >= silent_until; telemetry every 20 ms.
class ScriptedRobot final : public RobotInterface {
 public:
  ScriptedRobot(double silent_from, double silent_until)
      : silent_from_(silent_from), silent_until_(silent_until) {}
  LinkStatus set_shape(htetro::Shape) override { return LinkStatus::Ok; }
  LinkStatus send_twist(const htetro::BodyTwist<double>& t) override {
    held_ = t;
    sent.push_back({t_, t});
    return LinkStatus::Ok;
  }
  std::optional<PoseMeasurement> receive_pose() override {
    std::optional<PoseMeasurement> p = pose_;
    pose_.reset();
    return p;
  }
  std::optional<ModuleTelemetry> receive_telemetry() override {
    std::optional<ModuleTelemetry> m = tel_;
    tel_.reset();
    return m;
  }
  double now() const override { return t_; }
  LinkStatus wait_for(double seconds) override {
    const double until = t_ + seconds;
    while (t_ < until - 1e-12) {
      const double dt = std::min(1e-3, until - t_);
      const double mid = pose.theta + 0.5 * held_.omega * dt;
      pose.x += (std::cos(mid) * held_.vx - std::sin(mid) * held_.vy) * dt;
      pose.y += (std::sin(mid) * held_.vx + std::cos(mid) * held_.vy) * dt;
      pose.theta += held_.omega * dt;
      t_ += dt;
      if (t_ >= next_pose_) {
        next_pose_ += 0.1;
        if (t_ < silent_from_ || t_ >= silent_until_) pose_ = PoseMeasurement{t_, pose};
      }
      if (t_ >= next_tel_) {
        next_tel_ += 0.02;
        ModuleTelemetry m;
        m.stamp = t_;
        tel_ = m;
      }
    }
    return LinkStatus::Ok;
  }
  double speed() const { return std::hypot(held_.vx, held_.vy) + std::fabs(held_.omega); }

  Pose2 pose;
  std::vector<SentTwist> sent;

 private:
  double silent_from_, silent_until_;
  double t_ = 0.0, next_pose_ = 0.1, next_tel_ = 0.02;
  htetro::BodyTwist<double> held_{0.0, 0.0, 0.0};
  std::optional<PoseMeasurement> pose_;
  std::optional<ModuleTelemetry> tel_;
};

RunOptions options(std::ostream* notices) {
  RunOptions o;
  o.course.waypoints = {{{0.0, 1.0, 0.0}}};
  o.timeout = 60.0;
  o.notices = notices;
  return o;
}

bool is_zero(const htetro::BodyTwist<double>& t) {
  return t.vx == 0.0 && t.vy == 0.0 && t.omega == 0.0;
}

TEST(StalePose, PosesStopRobotStopsWithinTheLimitAndTheRunGivesUp) {
  ScriptedRobot robot(3.0, 1e9);
  std::ostringstream notes;
  const RunOptions o = options(&notes);
  const RunSummary s = run_course(robot, nullptr, o);
  EXPECT_FALSE(s.completed);
  EXPECT_TRUE(s.pose_lost);
  EXPECT_EQ(s.pose_stale_stops, 1);
  // It was moving before the poses stopped.
  bool moving_before = false;
  for (const SentTwist& t : robot.sent) moving_before |= t.t < 3.0 && !is_zero(t.twist);
  ASSERT_TRUE(moving_before);
  // The first zero twist after the last pose (arrived at ~2.9x s) comes within
  // pose_timeout plus one poll; no moving twist follows it.
  double stop_at = -1.0;
  for (const SentTwist& t : robot.sent) {
    if (t.t > 2.95 && is_zero(t.twist) && stop_at < 0.0) stop_at = t.t;
    if (stop_at >= 0.0) {
      EXPECT_TRUE(is_zero(t.twist)) << "moving twist at t = " << t.t;
    }
  }
  ASSERT_GT(stop_at, 0.0);
  EXPECT_GT(stop_at, 3.0 + o.pose_timeout - 0.1);
  EXPECT_LT(stop_at, 3.0 + o.pose_timeout + 0.01);
  EXPECT_LE(s.time, 3.0 + o.pose_give_up + 0.01);
  EXPECT_GE(s.time, 2.9 + o.pose_give_up);
  EXPECT_NE(notes.str().find("robot stopped, waiting for poses"), std::string::npos) << notes.str();
  EXPECT_NE(notes.str().find("giving up"), std::string::npos) << notes.str();
}

TEST(StalePose, FreshPosesResumeAndTheCourseCompletes) {
  ScriptedRobot robot(2.0, 3.5);
  std::ostringstream notes;
  const RunSummary s = run_course(robot, nullptr, options(&notes));
  EXPECT_TRUE(s.completed) << notes.str();
  EXPECT_FALSE(s.pose_lost);
  EXPECT_EQ(s.pose_stale_stops, 1);
  EXPECT_NE(notes.str().find("resuming"), std::string::npos) << notes.str();
  EXPECT_NEAR(robot.pose.y, 1.0, 0.02);
  // Held stopped from the stale stop until the first fresh pose.
  for (const SentTwist& t : robot.sent) {
    if (t.t > 2.6 && t.t < 3.5) {
      EXPECT_TRUE(is_zero(t.twist)) << "moving twist at t = " << t.t;
    }
  }
}

TEST(StalePose, NoPoseEverWarnsThenGivesUp) {
  ScriptedRobot robot(0.0, 1e9);
  std::ostringstream notes;
  const RunOptions o = options(&notes);
  const RunSummary s = run_course(robot, nullptr, o);
  EXPECT_TRUE(s.pose_lost);
  EXPECT_NEAR(s.time, o.pose_give_up, 0.01);
  EXPECT_NE(notes.str().find("no pose has arrived 2.0 s after the start"), std::string::npos) << notes.str();
  for (const SentTwist& t : robot.sent) EXPECT_TRUE(is_zero(t.twist));
}

TEST(StalePose, InterruptFlagEndsTheRun) {
  ScriptedRobot robot(1e9, 1e9);
  volatile sig_atomic_t flag = 0;
  RunOptions o = options(nullptr);
  o.interrupt = &flag;
  flag = SIGTERM;
  const RunSummary s = run_course(robot, nullptr, o);
  EXPECT_EQ(s.interrupted_by, SIGTERM);
  EXPECT_FALSE(s.completed);
  EXPECT_LT(s.time, 0.01);
}

}  // namespace
