// The real AVR firmware under simavr (host/sim/avr_sim): // the fault scenarios, driven in-process over the
// simulated USART0 by the host's LinkClient (docs/avr_sim.md). Times are simulated time.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <deque>
#include <optional>
#include <string>

#include "app/config.hpp"
#include "avr_sim.hpp"
#include "drivers/roboclaw_engine.hpp"
#include "htetro_host/byte_transport.hpp"
#include "htetro_host/link_client.hpp"

namespace {

using htetro::avrsim::AvrSim;
using htetro::avrsim::Options;
using htetro::avrsim::RoboClawFailure;
namespace hl = htetro::link;

constexpr double kTick = 0.02;             // firmware control period [s]
constexpr double kCommandWatchdog = 0.25;  // fw SafetyConfig::command_timeout_ms
constexpr double kStopWindow = 0.10;       // the watchdog may start stopping this long before expiry
constexpr double kDebounce = 0.005;        // fw SafetyConfig::debounce_ms

Options options(htetro::Shape s) {
  Options o;
  const char* elf = std::getenv("HTETRO_AVR_SIM_ELF");  // another firmware build (optional)
  o.elf = elf && *elf ? elf : HTETRO_AVR_SIM_FIRMWARE;
  o.shape = s;
  return o;
}

double max_wheel_command(const AvrSim& sim) {
  double m = 0.0;
  for (int i = 0; i < 4; ++i)
    m = std::max({m, std::fabs(sim.wheel_command_left(i)), std::fabs(sim.wheel_command_right(i))});
  return m;
}

// The host's LinkClient (issue 5) over a transport that runs the simulation
// while the client waits for bytes, in simulated time: read(timeout) advances
// the core by up to `timeout` simulated seconds until the firmware answers.
class SimTransport final : public htetro::host::ByteTransport {
 public:
  explicit SimTransport(AvrSim& sim) : sim_(sim) {
    sim_.on_host_byte = [this](uint8_t b) { rx_.push_back(b); };
  }
  bool write(const uint8_t* data, size_t n) override {
    if (!cut_) sim_.host_write(data, n);
    return true;
  }
  long read(uint8_t* out, size_t cap, double timeout_s) override {
    const double end = sim_.time_s() + timeout_s;
    while (rx_.empty() && sim_.time_s() < end) {
      if (!sim_.run_for_us(100)) return -1;
    }
    size_t n = 0;
    while (n < cap && !rx_.empty()) {
      out[n++] = rx_.front();
      rx_.pop_front();
    }
    return static_cast<long>(n);
  }
  /// Cuts the link toward the firmware (nothing more arrives) or restores it.
  void cut(bool on) { cut_ = on; }

 private:
  AvrSim& sim_;
  std::deque<uint8_t> rx_;
  bool cut_ = false;
};

// Boots, locks the shape (as SerialRobot::connect does) and drives straight
// ahead (body x) for `seconds`.
struct Driving {
  explicit Driving(htetro::Shape s = htetro::Shape::O)
      : sim(options(s)), transport(sim), client(transport, client_config()) {
    std::string e;
    ok = sim.load(&e);
    EXPECT_TRUE(ok) << e;
    if (!ok) return;
    sim.run_for_us(200000);  // boot: bytes sent before the UART is enabled are lost
    ok = client.handshake(&e) == htetro::host::LinkStatus::Ok;
    EXPECT_TRUE(ok) << e;
    ok = ok && client.clear_faults() == htetro::host::LinkStatus::Ok;
    ok = ok && client.set_shape(s) == htetro::host::LinkStatus::Ok;
    ok = ok && client.confirm_shape(s) == htetro::host::LinkStatus::Ok;
    EXPECT_TRUE(ok) << client.nack_text();
    const double until = sim.time_s() + 3.0;
    bool locked = false;
    while (ok && !locked && sim.time_s() < until) {
      pump(0.02);
      locked = telemetry && (telemetry->flags & hl::flag::kLocked) && telemetry->shape == s &&
               telemetry->mode == hl::RunMode::Idle;
    }
    EXPECT_TRUE(locked) << "the firmware did not lock shape " << htetro::shape_letter(s);
    ok = ok && locked;
  }
  // The client's timeouts are wall time, the transport runs simulated time:
  // one long attempt, so that a slow (loaded) machine never makes it resend
  // a command the firmware already executed.
  static htetro::host::LinkClientConfig client_config() {
    htetro::host::LinkClientConfig c;
    c.reply_timeout = 10.0;
    c.attempts = 2;
    return c;
  }
  // Reads the link (up to `timeout` of simulated time for the first byte).
  void pump(double timeout = 0.0) {
    client.poll(timeout);
    for (const hl::Telemetry& t : client.take_telemetry()) {
      telemetry = t;
      ++telemetry_count;
      telemetry_time = sim.time_s();
    }
  }
  // Runs `us` of simulated time, reading the link every 100 us.
  void run(uint64_t us) {
    for (uint64_t k = 0; k < us; k += 100) {
      sim.run_for_us(100);
      pump();
    }
  }
  bool wait_telemetry(double timeout) {
    const uint64_t n0 = telemetry_count;
    const double until = sim.time_s() + timeout;
    while (telemetry_count == n0 && sim.time_s() < until) run(100);
    return telemetry_count > n0;
  }
  void twist(double vx) { client.send_twist(static_cast<float>(vx), 0.0f, 0.0f); }
  void drive(double seconds, double vx = 0.2) {
    const double end = sim.time_s() + seconds;
    while (sim.time_s() < end) {
      twist(vx);
      run(20000);
    }
  }
  // Runs until every RoboClaw holds zero speeds; returns the elapsed time or a large value.
  double time_to_stop(double limit) {
    const double t0 = sim.time_s();
    while (sim.time_s() - t0 < limit) {
      if (sim.all_wheel_commands_zero()) return sim.time_s() - t0;
      run(100);
    }
    return 1e9;
  }
  AvrSim sim;
  SimTransport transport;
  htetro::host::LinkClient client;
  std::optional<hl::Telemetry> telemetry;
  uint64_t telemetry_count = 0;
  double telemetry_time = 0.0;  ///< simulated time the last telemetry frame was read [s]
  bool ok = false;
};

// The paper's course runs in real time through the host code `htetro track`
// runs: ctest avr_track_course_O/Z (pty) and avr_sim_bench_json (in-process
// pipe, LinkClient + SerialRobot).

TEST(AvrSimFaults, LinkCutStopsTheWheelsAfterTheWatchdog) {
  Driving d;
  ASSERT_TRUE(d.ok);
  d.drive(2.0);
  const double v0 = max_wheel_command(d.sim);
  ASSERT_GT(v0, 1.0) << "the robot should be moving before the cut; last NACK: " << d.client.nack_text();
  d.transport.cut(true);
  const double t_cut = d.sim.time_s();
  // Nothing changes for a while: the firmware starts stopping at the latest
  // kStopWindow before the watchdog expires (docs/firmware.md) ...
  d.run(static_cast<uint64_t>((kCommandWatchdog - kStopWindow - 2 * kTick) * 1e6));
  EXPECT_GT(max_wheel_command(d.sim), 0.5 * v0);
  // ... then ramps the wheels to zero (watchdog_ramp at the latest).
  const double ramp = v0 / static_cast<double>(htetro::fw::SafetyConfig().watchdog_ramp);
  ASSERT_LT(d.time_to_stop(2.0), 2.0);
  const double t_stop = d.sim.time_s() - t_cut;
  std::printf("link cut: wheels %.2f rad/s -> 0 at %.3f s after the cut (watchdog %.3f s, ramp %.3f s)\n", v0,
              t_stop, kCommandWatchdog, ramp);
  EXPECT_GE(t_stop, kCommandWatchdog - kStopWindow - kTick);
  EXPECT_LE(t_stop, kCommandWatchdog + ramp + 3 * kTick);
  // The expiry latches the watchdog fault.
  while (d.sim.time_s() - t_cut < kCommandWatchdog + 2 * kTick) d.run(1000);
  ASSERT_TRUE(d.wait_telemetry(0.1));
  EXPECT_NE(d.telemetry->faults & hl::fault::kWatchdog, 0u);
  EXPECT_EQ(d.telemetry->mode, hl::RunMode::Faulted);
}

// Mean interval between control ticks so far [s] (overruns make it longer than 20 ms).
double observed_tick(const AvrSim& sim) {
  const auto& t = sim.stats().tick_starts;
  if (t.size() < 2) return kTick;
  return static_cast<double>(t.back() - t.front()) / static_cast<double>(t.size() - 1) / sim.frequency();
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
  const uint8_t required =
      htetro::fw::default_lock_table().shape[static_cast<int>(htetro::Shape::O)].switches;
  int k = 0;
  while (!(required & (1u << k))) ++k;
  const double t0 = d.sim.time_s();
  d.sim.force_switch_open(k, true);
  // The tick whose telemetry first shows the switch open (debounced) ...
  double t_seen = -1.0, t_zero = -1.0;
  const uint64_t n0 = d.telemetry_count;
  while (d.sim.time_s() - t0 < 0.5 && (t_seen < 0 || t_zero < 0)) {
    d.run(100);
    if (t_zero < 0 && d.sim.all_wheel_commands_zero()) t_zero = d.sim.time_s() - t0;
    if (t_seen < 0 && d.telemetry_count > n0 && !(d.telemetry->switches & (1u << k))) {
      t_seen = d.telemetry_time - t0;
    }
  }
  ASSERT_GE(t_seen, 0.0) << "telemetry never showed the switch open";
  ASSERT_GE(t_zero, 0.0) << "the motors did not stop";
  const double tick = observed_tick(d.sim);
  std::printf(
      "switch %d opened: seen by the firmware after %.4f s, all RoboClaws at zero after %.4f s "
      "(tick %.4f s)\n",
      k, t_seen, t_zero, tick);
  // ... queues zero speeds: every unit holds zero within one tick of it.
  EXPECT_LE(t_zero, t_seen + tick);
  // End to end: the debounce is debounce_ms of time (by the samples'
  // timestamps, also when a main-loop pass lasts most of a tick), then the
  // next tick acts on it. (The pass-counting debouncer took ~5 passes: 75-96 ms.)
  EXPECT_LE(t_zero, kDebounce + tick + kTick);
  ASSERT_TRUE(d.wait_telemetry(0.1));
  EXPECT_NE(d.telemetry->faults & hl::fault::kShapeMismatch, 0u) << "morphology fault in telemetry";
  EXPECT_EQ(d.telemetry->mode, hl::RunMode::Faulted);
}

void roboclaw_failure(RoboClawFailure f) {
  Driving d;
  ASSERT_TRUE(d.ok);
  d.drive(2.0);
  ASSERT_GT(max_wheel_command(d.sim), 1.0);
  const int bad = 1;
  d.sim.set_roboclaw_failure(bad, f);
  const double t0 = d.sim.time_s();
  // The host keeps commanding (vx 0.2 m/s): the fault must win.
  double t_fault = -1.0, t_healthy = -1.0, t_all = -1.0;
  double next_cmd = 0.0;
  while (d.sim.time_s() - t0 < 1.0 && t_all < 0) {
    const double t = d.sim.time_s() - t0;
    if (t >= next_cmd) {
      d.twist(0.2);
      next_cmd = t + kTick;
    }
    d.run(100);
    if (t_fault < 0 && d.telemetry && (d.telemetry->faults & hl::fault::kMotorComms)) t_fault = t;
    if (t_fault >= 0 && t_healthy < 0 && healthy_zero(d.sim, bad)) t_healthy = t;
    if (t_fault >= 0 && d.sim.all_wheel_commands_zero()) t_all = t;
  }
  std::printf(
      "RoboClaw failure: fault reported after %.3f s, healthy units at zero %.3f s, the failed unit %.3f s\n",
      t_fault, t_healthy, t_all);
  ASSERT_GE(t_fault, 0.0) << "motor-comms fault not reported";
  ASSERT_GE(t_all, 0.0) << "the motors did not stop";
  // Detection: three tries of a 10 ms reply timeout with the line quiet for
  // Engine::kNoReplyGapUs (12 ms) between them (docs/firmware.md), the
  // outcome taken at the next tick, the telemetry of that tick.
  const double quiet_gaps = 2 * htetro::fw::roboclaw::Engine::kNoReplyGapUs * 1e-6;
  EXPECT_LE(t_fault, 3 * (0.010 + 0.002) + quiet_gaps + 3 * observed_tick(d.sim));
  EXPECT_EQ(d.telemetry->mode, hl::RunMode::Faulted);
  EXPECT_EQ(d.telemetry->flags & hl::flag::kMotorPower, 0u);
  // The healthy units get zero speeds in the tick that latched the fault;
  // the failed unit no longer hears valid speeds and stops by its own
  // serial timeout (cmd 14, serial_timeout_tenths).
  // (The unit sharing the failed unit's line may wait behind its retries:
  // three tries of 10 ms + the request.)
  EXPECT_LE(t_healthy, t_fault + observed_tick(d.sim) + 3 * (0.010 + 0.002));
  EXPECT_LE(t_all, t_fault + htetro::fw::BusConfig().serial_timeout_tenths * 0.1 + kTick);
}

TEST(AvrSimFaults, SilentRoboClawFaultsAndStops) {
  roboclaw_failure(RoboClawFailure::Silent);
}
TEST(AvrSimFaults, RoboClawWithBadCrcFaultsAndStops) {
  roboclaw_failure(RoboClawFailure::BadCrc);
}

}  // namespace
