// htetro-avr-sim: the real ATmega2560 firmware under simavr (docs/avr_sim.md).
//
//   htetro-avr-sim [--shape S] [--ideal] [--seconds T] [--truth-port PORT] FIRMWARE.elf
//       serves the host link on a pseudo-terminal (path = first stdout line),
//       paced to real time; `htetro track --port <path>` drives it.
//       --truth-port: the plant's true pose to UDP 127.0.0.1:PORT every
//       20 ms of simulated time, "t x y theta" (htetro_sim/truth_publisher.hpp),
//       for `htetro track --truth udp:PORT`, as htetro-fw-sim does.
//   htetro-avr-sim --bench [--shape S] FIRMWARE.elf
//       drives the paper's course itself with the host code `htetro track`
//       runs (LinkClient + SerialRobot) over an in-process byte pipe, in real
//       time, and prints one JSON object of budget figures.
#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "avr_sim.hpp"
#include "bench.hpp"
#include "budget.hpp"
#include "htetro_host/command_line.hpp"
#include "htetro_host/transient_mode.hpp"
#include "htetro_sim/pty.hpp"
#include "htetro_sim/truth_publisher.hpp"
#include "pacing.hpp"

namespace {

std::atomic<bool> g_stop{false};  // lock-free: safe to set from a signal handler
void on_signal(int) {
  g_stop = true;
}

int serve(htetro::avrsim::Options opt, double seconds, int truth_port) {
  using namespace htetro::avrsim;
  htetro::sim::Pty pty;
  if (!pty.ok()) {
    std::cerr << "htetro-avr-sim: " << pty.error() << "\n";
    return 1;
  }
  std::string err;
  AvrSim sim(opt);
  if (!sim.load(&err)) {
    std::cerr << "htetro-avr-sim: " << err << "\n";
    return 1;
  }
  std::cout << pty.path() << std::endl;
  std::cerr << "htetro-avr-sim: " << opt.elf << " on simulated atmega2560 @16 MHz, host link " << pty.path()
            << ", shape " << htetro::shape_letter(opt.shape) << "\n";
  std::unique_ptr<htetro::sim::TruthPublisher> truth;
  if (truth_port > 0) {
    truth = std::make_unique<htetro::sim::TruthPublisher>(truth_port);
    if (!truth->ok()) {
      std::cerr << "htetro-avr-sim: --truth-port: " << truth->error() << "\n";
      return 1;
    }
  }
  HostIo io;
  // Called once per 1 ms slice of simulated time (pacing.hpp).
  io.read = [&pty, &truth, &sim](std::vector<uint8_t>* in) {
    if (truth) truth->update(sim.time_s(), sim.plant().pose());
    pty.read_available(in);
  };
  io.write = [&pty](const std::vector<uint8_t>& out) { pty.write(out.data(), out.size()); };
  // Real time (pacing.hpp): simavr runs a few times faster than the chip.
  PacingReport rep;
  const bool ok = run_real_time(sim, io, g_stop, seconds, &rep, &std::cerr);
  std::cerr << "htetro-avr-sim: stopped at t = " << sim.time_s() << " s (" << rep.wall_s
            << " s wall, largest lag " << rep.max_lag_s << " s, " << rep.dropped_s << " s dropped in "
            << rep.resyncs << " resyncs), " << sim.stats().loop_cycles.size() << " ticks, "
            << sim.watchdog_resets() << " resets\n";
  std::vector<uint64_t> loop =
      sim.stats().loop_cycles;  // the tick's cycles, for a served session (e.g. a shape move)
  if (!loop.empty()) {
    std::sort(loop.begin(), loop.end());
    std::cerr << "htetro-avr-sim: loop cycles min " << loop.front() << " median " << loop[loop.size() / 2]
              << " max " << loop.back() << "\n";
  }
  if (!ok) {
    std::cerr << "htetro-avr-sim: the core stopped (crash)\n";
    return 1;
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  htetro::avrsim::Options opt;
  bool bench = false, ideal = false;
  double seconds = 0.0;
  std::string shape = "O";
  CLI::App app(
      "The real ATmega2560 firmware (FIRMWARE.elf) under simavr, its devices simulated: serves the host "
      "link on a pseudo-terminal (its path is the first line of stdout) in real time, or with --bench "
      "drives the paper's course itself and prints one JSON object of budget figures (docs/avr_sim.md).",
      "htetro-avr-sim");
  app.add_option("FIRMWARE.elf", opt.elf, "the firmware to run (an AVR ELF file)")->required();
  app.add_flag("--bench", bench,
               "drive the paper's course in-process with the host's tracker; print JSON figures");
  app.add_option("--shape", shape, "the shape the robot starts in")
      ->check(htetro::host::shape_letter_check())
      ->capture_default_str();
  app.add_flag("--ideal", ideal, "no disturbances (noise, slip, delays) in the simulated devices and plant");
  app.add_option("--seconds", seconds, "serve for this long [s] of simulated time; 0: until SIGINT/SIGTERM")
      ->check(htetro::host::decimal_in(0.0, 1e7, true))
      ->capture_default_str();
  std::string transient = "firmware";
  app.add_option("--transient", transient,
                 "with --bench: set the firmware's transient_mode first (lambda rule "
                 "or ICR path); default: the firmware's own")
      ->check(CLI::IsMember({"lambda", "icr-path", "firmware"}));
  int truth_port = 0;
  app.add_option("--truth-port", truth_port,
                 "UDP port on 127.0.0.1 for the plant's true pose every 20 ms, "
                 "\"t x y theta\" ([s] [m] [m] [rad]); default: none")
      ->check(htetro::host::unsigned_in(1, 65535));
  if (const int rc = htetro::host::parse_command_line(app, argc, argv, std::cout, std::cerr); rc >= 0)
    return rc;
  htetro::shape_from_letter(shape[0], &opt.shape);
  if (ideal) opt.sim = htetro::host::SimConfig::ideal();
  signal(SIGINT, on_signal);
  signal(SIGTERM, on_signal);
  signal(SIGPIPE, SIG_IGN);
  double transient_mode = -1.0;  // < 0: the firmware's default
  if (transient != "firmware") htetro::host::parse_transient_mode(transient, &transient_mode);
  if (bench) return htetro::avrsim::run_bench(opt, std::cout, std::cerr, transient_mode);
  return serve(opt, seconds, truth_port);
}
