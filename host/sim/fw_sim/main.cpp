// htetro-fw-sim: the firmware application (fw::Firmware + fw::LinkServer)
// compiled natively, its RoboClaw units, steering encoders, switches and
// magnets simulated by the plant (htetro_sim/plant_devices.hpp), the host
// link served on a pseudo-terminal whose path is the first line of stdout.
// Runs in real time: 1 ms plant steps paced by the wall clock, a 50 Hz tick.
//
//   htetro-fw-sim [--shape S] [--ideal] [--seed N] [--start X,Y,THETA_DEG]   (--help: every option)
//                 [--protocol N] [--cut-link-after SECONDS] [--duration SECONDS] [--truth-port PORT]
// --truth-port: every tick (20 ms) the plant's true pose goes to UDP
// 127.0.0.1:PORT as one line "t x y theta" (simulated time [s], [m], [m],
// [rad]; the localiser format), for `htetro track --truth udp:PORT`.
// --cut-link-after: SECONDS after the first wheel motion the pty goes silent
//   both ways (link loss); the simulator reports on stderr when the command
//   watchdog tripped and when the wheels stood still, then keeps running.
#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <string>
#include <thread>

#include "app/firmware.hpp"
#include "app/link_server.hpp"
#include "drivers/amt20x.hpp"
#include "htetro_host/command_line.hpp"
#include "htetro_host/number_parse.hpp"
#include "htetro_sim/sim_config.hpp"
#include "htetro_sim/sitl_board.hpp"
#include "htetro_sim/truth_publisher.hpp"
#include "pty_stream.hpp"

using namespace htetro;

namespace {

volatile sig_atomic_t g_stop = 0;
void on_signal(int) {
  g_stop = 1;
}

/// "X,Y,THETA_DEG": three strict decimals [m], [m], [deg].
bool parse_start(const std::string& text, host::Pose2* out) {
  double v[3];
  size_t from = 0;
  for (int i = 0; i < 3; ++i) {
    const size_t comma = i < 2 ? text.find(',', from) : text.size();
    if (comma == std::string::npos) return false;
    if (!host::parse_decimal(text.substr(from, comma - from), &v[i])) return false;
    from = comma + 1;
  }
  *out = {v[0], v[1], v[2] * M_PI / 180.0};
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  Shape shape = Shape::O;
  host::SimConfig sim = host::SimConfig::disturbed();
  host::Pose2 start;
  long protocol = -1;
  double cut_after = -1.0, duration = -1.0;
  long truth_port = 0;
  std::string shape_text = "O", start_text = "0,0,0";
  bool ideal = false;
  uint64_t seed = sim.seed;
  CLI::App app(
      "The firmware application compiled natively, its devices simulated by the plant, the host link on a "
      "pseudo-terminal whose path is the first line of stdout; real time (1 ms plant steps, a 50 Hz tick).",
      "htetro-fw-sim");
  app.add_option("--shape", shape_text, "the shape the robot starts in")
      ->check(host::shape_letter_check())
      ->capture_default_str();
  app.add_flag("--ideal", ideal, "no disturbances (noise, slip, delays) in the simulated devices and plant");
  app.add_option("--seed", seed, "seed of the disturbances' random numbers")
      ->check(host::unsigned_in(0, UINT64_MAX))
      ->capture_default_str();
  app.add_option("--start", start_text, "start pose X,Y [m] and heading THETA_DEG [deg]")
      ->type_name("X,Y,THETA_DEG")
      ->check(CLI::Validator(
          [](std::string& t) -> std::string {
            host::Pose2 p;
            return parse_start(t, &p) ? "" : "'" + t + "' is not X,Y,THETA_DEG (three decimal numbers)";
          },
          "X,Y,THETA_DEG"))
      ->capture_default_str();
  app.add_option("--protocol", protocol,
                 "link protocol version the firmware reports (tests a mismatch); "
                 "default: the firmware's own")
      ->check(host::unsigned_in(0, 65535));
  app.add_option("--cut-link-after", cut_after,
                 "[s] after the first wheel motion the pty goes silent both ways "
                 "(link loss); default: never")
      ->check(host::decimal_in(0.0, 1e7, true));
  app.add_option("--duration", duration,
                 "run for this long [s] of wall time, then exit; default: until "
                 "SIGINT/SIGTERM")
      ->check(host::decimal_in(0.0, 1e7));
  app.add_option("--truth-port", truth_port,
                 "UDP port on 127.0.0.1 for the plant's true pose every tick, "
                 "\"t x y theta\" ([s] [m] [m] [rad]); default: none")
      ->check(host::unsigned_in(1, 65535));
  if (const int rc = host::parse_command_line(app, argc, argv, std::cout, std::cerr); rc >= 0) return rc;
  shape_from_letter(shape_text[0], &shape);
  if (ideal) sim = host::SimConfig::ideal();
  sim.seed = seed;
  parse_start(start_text, &start);

  std::unique_ptr<sim::TruthPublisher> truth;
  if (truth_port > 0) {
    truth = std::make_unique<sim::TruthPublisher>(static_cast<int>(truth_port));
    if (!truth->ok()) {
      std::fprintf(stderr, "htetro-fw-sim: --truth-port: %s\n", truth->error().c_str());
      return 1;
    }
  }
  sim::PtyStream pty;
  if (!pty.ok()) {
    std::fprintf(stderr, "htetro-fw-sim: %s\n", pty.error().c_str());
    return 1;
  }
  sim::SitlBoard board(shape, RobotParams<double>(), sim, start);
  sim::PlantDevices& devices = board.devices();
  fw::Firmware firmware(board.hal(&pty), board.encoder());
  fw::LinkServer server(firmware, pty);
  if (protocol >= 0) server.set_protocol_version(static_cast<uint16_t>(protocol));
  firmware.begin();

  std::printf("%s\n", pty.path().c_str());
  std::fflush(stdout);
  std::fprintf(stderr, "htetro-fw-sim: shape %c, serving the host link on %s\n", shape_letter(shape),
               pty.path().c_str());
  signal(SIGINT, on_signal);
  signal(SIGTERM, on_signal);
  signal(SIGPIPE, SIG_IGN);

  const auto t0 = std::chrono::steady_clock::now();
  long ms = 0;
  uint64_t ticks_run = 0;
  double first_motion = -1.0, cut_at = -1.0, last_rx = -1.0, tripped = -1.0, still = -1.0;
  uint64_t rx_seen = 0;
  // Real-time margin figures (docs/sil.md "Real-time margins"): the longest
  // gap between host bytes that the host ended before the watchdog tripped
  // while a motion was commanded [firmware s] (the watchdog allows 250 ms),
  // how often the watchdog tripped, and the wall-clock lag the pacing
  // dropped [s].
  double max_watched_silence = 0.0, dropped_lag = 0.0;
  unsigned watchdog_trips = 0, resyncs = 0;
  bool was_tripped = false, watched_gap = false;  // watched_gap: a motion ran since the last host byte
  // Real-time pacing that drops a lag instead of catching it up: after a
  // stall of the machine the firmware must not see a burst of simulated time
  // in which the host (stalled too) could not send its keep-alive.
  auto base = t0;
  long base_ms = 0;
  while (!g_stop) {
    ++ms;
    const auto target = base + std::chrono::milliseconds(ms - base_ms);
    const auto now = std::chrono::steady_clock::now();
    if (now > target + std::chrono::milliseconds(10)) {
      const double lag = std::chrono::duration<double>(now - target).count();
      dropped_lag += lag;
      // A stall of the simulator this long is seen by the host as silence
      // (its telemetry_timeout is 0.5 s): say when it happened.
      if (lag > 0.1)
        std::fprintf(stderr, "htetro-fw-sim: pacing: dropped %.0f ms of lag at t = %.3f s\n", lag * 1e3,
                     board.time());
      ++resyncs;
      base = now;
      base_ms = ms;
    } else {
      std::this_thread::sleep_until(target);
    }
    board.advance(1e-3);
    const double t = board.time();
    if (ms % 20 == 0) ++ticks_run;
    if (truth && ms % 20 == 0) truth->update(t, devices.plant().pose());
    pty.pump();
    if (pty.bytes_in() != rx_seen) {
      // A silence the host ended in time while a motion ran: its margin.
      if (watched_gap && last_rx >= 0.0) max_watched_silence = std::max(max_watched_silence, t - last_rx);
      watched_gap = false;
      rx_seen = pty.bytes_in();
      last_rx = t;
    }
    for (int k = 0; k < 2; ++k) {
      firmware.poll();
      server.poll();
    }
    const bool tripped_now = (firmware.faults() & htetro::link::fault::kWatchdog) != 0;
    if (tripped_now && !was_tripped) ++watchdog_trips;
    was_tripped = tripped_now;
    if (firmware.mode() != htetro::link::RunMode::Idle) watched_gap = true;
    if (tripped_now) watched_gap = false;
    if (first_motion < 0.0 && devices.max_wheel_command() > 0.0) first_motion = t;
    if (cut_after >= 0.0 && first_motion >= 0.0 && cut_at < 0.0 && t >= first_motion + cut_after) {
      cut_at = t;
      pty.cut(true);
      std::fprintf(stderr, "htetro-fw-sim: link cut at t = %.3f s (last byte from the host at %.3f s)\n", t,
                   last_rx);
    }
    if (cut_at >= 0.0 && tripped < 0.0 && (firmware.faults() & htetro::link::fault::kWatchdog)) {
      tripped = t;
      std::fprintf(stderr, "htetro-fw-sim: watchdog tripped %.0f ms after the last command byte\n",
                   (tripped - last_rx) * 1e3);
    }
    // The first moment after the cut that every wheel is commanded to zero
    // (the watchdog's stop window ends there, before the fault latches).
    if (cut_at >= 0.0 && still < 0.0 && devices.max_wheel_command() == 0.0) {
      still = t;
      std::fprintf(stderr, "htetro-fw-sim: wheels commanded to zero %.0f ms after the last command byte\n",
                   (still - last_rx) * 1e3);
    }
    if (duration > 0.0 && t >= duration) break;
  }
  const double n = ticks_run > 0 ? static_cast<double>(ticks_run) : 1.0;
  std::fprintf(
      stderr,
      "htetro-fw-sim: %llu ticks; host->fw %llu bytes (%.1f B/tick), fw->host %llu bytes (%.1f B/tick); "
      "bad frames %u, bad CRC %u, rejected %u, tx dropped %u\n",
      static_cast<unsigned long long>(ticks_run), static_cast<unsigned long long>(pty.bytes_in()),
      static_cast<double>(pty.bytes_in()) / n, static_cast<unsigned long long>(pty.bytes_out()),
      static_cast<double>(pty.bytes_out()) / n,
      static_cast<unsigned>(server.counters().bad_frame + server.counters().overlong),
      static_cast<unsigned>(server.counters().bad_crc), static_cast<unsigned>(server.rejected()),
      static_cast<unsigned>(server.tx_dropped()));
  std::fprintf(stderr,
               "htetro-fw-sim: margin: longest gap between host bytes under a motion, ended in time, "
               "%.0f ms of the %u ms watchdog, watchdog trips %u; pacing dropped %.0f ms of lag in %u "
               "resyncs\n",
               max_watched_silence * 1e3,
               static_cast<unsigned>(fw::FirmwareConfig().safety.command_timeout_ms), watchdog_trips,
               dropped_lag * 1e3, resyncs);
  return 0;
}
