// The real AVR firmware under simavr (tools/avr_sim): the paper's course and
// the fault scenarios, driven in-process over the simulated USART0 with the
// shared protocol (docs/avr_sim.md). Times are simulated time.
#include <gtest/gtest.h>

#include <cmath>

#include "app/config.hpp"
#include "avr_sim.hpp"
#include "htetro_host/course.hpp"
#include "htetro_host/runner.hpp"
#include "link_robot.hpp"

namespace {

using htetro::avrsim::AvrSim;
using htetro::avrsim::FirmwareLink;
using htetro::avrsim::LinkRobot;
using htetro::avrsim::Options;
using htetro::avrsim::RoboClawFailure;
namespace hl = htetro::link;

constexpr double kTick = 0.02;                 // firmware control period [s]
constexpr double kCommandWatchdog = 0.25;      // fw SafetyConfig::command_timeout_ms
constexpr double kDebounce = 0.005;            // fw SafetyConfig::debounce_ms

Options options(htetro::Shape s) {
  Options o;
  o.elf = HTETRO_AVR_SIM_FIRMWARE;
  o.shape = s;
  return o;
}

double max_wheel_command(const AvrSim& sim) {
  double m = 0.0;
  for (int i = 0; i < 4; ++i) m = std::max({m, std::fabs(sim.wheel_command_left(i)), std::fabs(sim.wheel_command_right(i))});
  return m;
}

// Boots, locks the shape and drives straight ahead (body x) for `seconds`.
struct Driving {
  explicit Driving(htetro::Shape s = htetro::Shape::O) : sim(options(s)), link(sim) {
    std::string e;
    ok = sim.load(&e);
    EXPECT_TRUE(ok) << e;
    if (!ok) return;
    ok = link.connect(s, &e);
    EXPECT_TRUE(ok) << e;
  }
  void drive(double seconds, double vx = 0.2) {
    hl::TwistCmd c{};
    c.vx = static_cast<float>(vx);
    const double end = sim.time_s() + seconds;
    while (sim.time_s() < end) {
      link.send(c);
      sim.run_for_us(20000);
    }
  }
  // Runs until every RoboClaw holds zero speeds; returns the elapsed time or a large value.
  double time_to_stop(double limit) {
    const double t0 = sim.time_s();
    while (sim.time_s() - t0 < limit) {
      if (sim.all_wheel_commands_zero()) return sim.time_s() - t0;
      sim.run_for_us(100);
    }
    return 1e9;
  }
  AvrSim sim;
  FirmwareLink link;
  bool ok = false;
};

void run_course(htetro::Shape shape) {
  Options o = options(shape);
  AvrSim sim(o);
  std::string e;
  ASSERT_TRUE(sim.load(&e)) << e;
  FirmwareLink link(sim);
  ASSERT_TRUE(link.connect(shape, &e)) << e;
  LinkRobot robot(link, o.sim.pose, o.sim.seed);
  htetro::host::RunOptions ro;
  ro.course = htetro::host::default_course();
  ro.shape = shape;
  ro.timeout = 200.0;
  const htetro::host::RunSummary s = htetro::host::run_course(robot, &sim.plant(), ro);
  EXPECT_TRUE(s.completed);
  EXPECT_EQ(s.waypoints_reached, ro.course.waypoints.size());
  // The true pose ends at the last waypoint (the plant, not the tracker's estimate).
  const auto& last = ro.course.waypoints.back();
  EXPECT_LT(std::hypot(sim.plant().pose().x - last.x, sim.plant().pose().y - last.y), 0.10);
  ASSERT_TRUE(link.telemetry());
  EXPECT_EQ(link.telemetry()->faults & ~hl::fault::kWatchdog, 0u);
  EXPECT_EQ(sim.watchdog_resets(), 0u);
  EXPECT_GT(sim.stats().core_cycles.size(), 100u);
}

TEST(AvrSimCourse, ShapeOCompletesThePapersCourse) { run_course(htetro::Shape::O); }
TEST(AvrSimCourse, ShapeZCompletesThePapersCourse) { run_course(htetro::Shape::Z); }

TEST(AvrSimFaults, LinkCutStopsTheWheelsAfterTheWatchdog) {
  Driving d;
  ASSERT_TRUE(d.ok);
  d.drive(2.0);
  const double v0 = max_wheel_command(d.sim);
  ASSERT_GT(v0, 1.0) << "the robot should be moving before the cut";
  d.link.set_enabled(false);
  const double t_cut = d.sim.time_s();
  // Nothing changes before the watchdog expires ...
  d.sim.run_for_us(static_cast<uint64_t>((kCommandWatchdog - 2 * kTick) * 1e6));
  EXPECT_GT(max_wheel_command(d.sim), 0.5 * v0);
  // ... then the firmware ramps the wheels to zero (watchdog_ramp, docs/firmware.md).
  const double ramp = v0 / htetro::fw::SafetyConfig().watchdog_ramp;
  ASSERT_LT(d.time_to_stop(2.0), 2.0);
  const double t_stop = d.sim.time_s() - t_cut;
  std::printf("link cut: wheels %.2f rad/s -> 0 at %.3f s after the cut (watchdog %.3f s + ramp %.3f s)\n", v0,
              t_stop, kCommandWatchdog, ramp);
  EXPECT_GE(t_stop, kCommandWatchdog - kTick);
  EXPECT_LE(t_stop, kCommandWatchdog + ramp + 3 * kTick);
  ASSERT_TRUE(d.link.wait_telemetry(0.1));
  EXPECT_NE(d.link.telemetry()->faults & hl::fault::kWatchdog, 0u);
  EXPECT_EQ(d.link.telemetry()->mode, hl::RunMode::Faulted);
}

// Mean interval between control ticks so far [s] (overruns make it longer than 20 ms).
double observed_tick(const AvrSim& sim) {
  const auto& t = sim.stats().tick_starts;
  if (t.size() < 2) return kTick;
  return static_cast<double>(t.back() - t.front()) / (t.size() - 1) / sim.frequency();
}

bool healthy_zero(const AvrSim& sim, int except) {
  for (int m = 0; m < 4; ++m) {
    if (m == except) continue;
    if (sim.wheel_command_left(m) != 0.0 || sim.wheel_command_right(m) != 0.0) return false;
  }
  return true;
}

TEST(AvrSimFaults, RequiredSwitchOpeningStopsTheMotorsWithinOneTick) {
  Driving d;
  ASSERT_TRUE(d.ok);
  d.drive(2.0);
  ASSERT_GT(max_wheel_command(d.sim), 1.0);
  const uint8_t required = htetro::fw::default_lock_table().shape[static_cast<int>(htetro::Shape::O)].switches;
  int k = 0;
  while (!(required & (1u << k))) ++k;
  const double t0 = d.sim.time_s();
  d.sim.force_switch_open(k, true);
  // The tick whose telemetry first shows the switch open (debounced) ...
  double t_seen = -1.0, t_zero = -1.0;
  const uint64_t n0 = d.link.telemetry_count();
  while (d.sim.time_s() - t0 < 0.5 && (t_seen < 0 || t_zero < 0)) {
    d.sim.run_for_us(100);
    if (t_zero < 0 && d.sim.all_wheel_commands_zero()) t_zero = d.sim.time_s() - t0;
    if (t_seen < 0 && d.link.telemetry_count() > n0 && !(d.link.telemetry()->switches & (1u << k))) {
      t_seen = d.link.telemetry_time() - t0;
    }
  }
  ASSERT_GE(t_seen, 0.0) << "telemetry never showed the switch open";
  ASSERT_GE(t_zero, 0.0) << "the motors did not stop";
  const double tick = observed_tick(d.sim);
  std::printf("switch %d opened: seen by the firmware after %.4f s, all RoboClaws at zero after %.4f s "
              "(tick %.4f s)\n", k, t_seen, t_zero, tick);
  // ... queues zero speeds: every unit holds zero within one tick of it.
  EXPECT_LE(t_zero, t_seen + tick);
  // End to end: the debouncer takes debounce_ms samples, one per main-loop
  // pass, and a pass lasts up to one tick; then one tick to act on it.
  EXPECT_LE(t_zero, (htetro::fw::SafetyConfig().debounce_ms + 1) * tick + kTick);
  ASSERT_TRUE(d.link.wait_telemetry(0.1));
  EXPECT_NE(d.link.telemetry()->faults & hl::fault::kShapeMismatch, 0u) << "morphology fault in telemetry";
  EXPECT_EQ(d.link.telemetry()->mode, hl::RunMode::Faulted);
}

void roboclaw_failure(RoboClawFailure f) {
  Driving d;
  ASSERT_TRUE(d.ok);
  d.drive(2.0);
  ASSERT_GT(max_wheel_command(d.sim), 1.0);
  const int bad = 1;
  d.sim.set_roboclaw_failure(bad, f);
  const double t0 = d.sim.time_s();
  hl::TwistCmd c{};
  c.vx = 0.2f;  // the host keeps commanding: the fault must win
  double t_fault = -1.0, t_healthy = -1.0, t_all = -1.0;
  double next_cmd = 0.0;
  while (d.sim.time_s() - t0 < 1.0 && t_all < 0) {
    const double t = d.sim.time_s() - t0;
    if (t >= next_cmd) {
      d.link.send(c);
      next_cmd = t + kTick;
    }
    d.sim.run_for_us(100);
    if (t_fault < 0 && d.link.telemetry() && (d.link.telemetry()->faults & hl::fault::kMotorComms)) t_fault = t;
    if (t_fault >= 0 && t_healthy < 0 && healthy_zero(d.sim, bad)) t_healthy = t;
    if (t_fault >= 0 && d.sim.all_wheel_commands_zero()) t_all = t;
  }
  std::printf("RoboClaw failure: fault reported after %.3f s, healthy units at zero %.3f s, the failed unit %.3f s\n",
              t_fault, t_healthy, t_all);
  ASSERT_GE(t_fault, 0.0) << "motor-comms fault not reported";
  ASSERT_GE(t_all, 0.0) << "the motors did not stop";
  // Detection: three tries of a 10 ms reply timeout (docs/firmware.md), the
  // outcome taken at the next tick, the telemetry of that tick.
  EXPECT_LE(t_fault, 3 * (0.010 + 0.002) + 3 * observed_tick(d.sim));
  EXPECT_EQ(d.link.telemetry()->mode, hl::RunMode::Faulted);
  EXPECT_EQ(d.link.telemetry()->flags & hl::flag::kMotorPower, 0u);
  // The healthy units get zero speeds in the tick that latched the fault;
  // the failed unit no longer hears valid speeds and stops by its own
  // serial timeout (cmd 14, serial_timeout_tenths).
  // (The unit sharing the failed unit's line may wait behind its retries:
  // three tries of 10 ms + the request.)
  EXPECT_LE(t_healthy, t_fault + observed_tick(d.sim) + 3 * (0.010 + 0.002));
  EXPECT_LE(t_all, t_fault + htetro::fw::BusConfig().serial_timeout_tenths * 0.1 + kTick);
}

TEST(AvrSimFaults, SilentRoboClawFaultsAndStops) { roboclaw_failure(RoboClawFailure::Silent); }
TEST(AvrSimFaults, RoboClawWithBadCrcFaultsAndStops) { roboclaw_failure(RoboClawFailure::BadCrc); }

}  // namespace
