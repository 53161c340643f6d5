// htetro-avr-sim: the real ATmega2560 firmware under simavr (docs/avr_sim.md).
//
//   htetro-avr-sim [--shape S] [--ideal] [--seconds T] FIRMWARE.elf
//       serves the host link on a pseudo-terminal (path = first stdout line),
//       paced to real time; `htetro track --port <path>` drives it.
//   htetro-avr-sim --bench [--shape S] FIRMWARE.elf
//       drives the paper's course itself with the host code `htetro track`
//       runs (LinkClient + SerialRobot) over an in-process byte pipe, in real
//       time, and prints one JSON object of budget figures.
#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cstdio>
#include <cstring>
#include <iostream>
#include <string>
#include <vector>

#include "avr_sim.hpp"
#include "bench.hpp"
#include "htetro_host/cli.hpp"
#include "budget.hpp"
#include "pacing.hpp"
#include "pty_link.hpp"

namespace {

std::atomic<bool> g_stop{false};  // lock-free: safe to set from a signal handler
void on_signal(int) { g_stop = true; }

int usage() {
  std::cerr << "usage: htetro-avr-sim [--bench [--transient lambda|icr-path]] [--shape O|S|T|Z|I|L|J] [--ideal] [--seconds T]"
               " FIRMWARE.elf\n";
  return 2;
}

int serve(htetro::avrsim::Options opt, double seconds) {
  using namespace htetro::avrsim;
  PtyLink pty;
  std::string err;
  if (!pty.open(&err)) {
    std::cerr << "htetro-avr-sim: " << err << "\n";
    return 1;
  }
  AvrSim sim(opt);
  if (!sim.load(&err)) {
    std::cerr << "htetro-avr-sim: " << err << "\n";
    return 1;
  }
  std::cout << pty.path() << std::endl;
  std::cerr << "htetro-avr-sim: " << opt.elf << " on simulated atmega2560 @16 MHz, host link " << pty.path()
            << ", shape " << htetro::shape_letter(opt.shape) << "\n";
  HostIo io;
  io.read = [&pty](std::vector<uint8_t>* in) { pty.read_available(in); };
  io.write = [&pty](const std::vector<uint8_t>& out) { pty.write(out); };
  // Real time (pacing.hpp): simavr runs a few times faster than the chip.
  PacingReport rep;
  const bool ok = run_real_time(sim, io, g_stop, seconds, &rep, &std::cerr);
  std::cerr << "htetro-avr-sim: stopped at t = " << sim.time_s() << " s (" << rep.wall_s << " s wall, largest lag "
            << rep.max_lag_s << " s, " << rep.dropped_s << " s dropped in " << rep.resyncs << " resyncs), "
            << sim.stats().loop_cycles.size() << " ticks, " << sim.watchdog_resets() << " resets\n";
  std::vector<uint64_t> loop = sim.stats().loop_cycles;  // the tick's cycles, for a served session (e.g. a shape move)
  if (!loop.empty()) {
    std::sort(loop.begin(), loop.end());
    std::cerr << "htetro-avr-sim: loop cycles min " << loop.front() << " median " << loop[loop.size() / 2] << " max "
              << loop.back() << "\n";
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
  bool bench = false;
  double seconds = 0.0;
  double transient_mode = -1.0;  // < 0: the firmware's default
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--bench") {
      bench = true;
    } else if (a == "--transient" && i + 1 < argc) {
      if (!htetro::host::parse_transient_mode(argv[++i], &transient_mode)) {
        std::cerr << "htetro-avr-sim: --transient needs lambda or icr-path\n";
        return 2;
      }
    } else if (a == "--ideal") {
      opt.sim = htetro::host::SimConfig::ideal();
    } else if (a == "--shape" && i + 1 < argc) {
      const std::string s = argv[++i];
      if (s.size() != 1 || !htetro::shape_from_letter(s[0], &opt.shape)) return usage();
    } else if (a == "--seconds" && i + 1 < argc) {
      seconds = std::atof(argv[++i]);
    } else if (!a.empty() && a[0] == '-') {
      return usage();
    } else {
      opt.elf = a;
    }
  }
  if (opt.elf.empty()) return usage();
  signal(SIGINT, on_signal);
  signal(SIGTERM, on_signal);
  signal(SIGPIPE, SIG_IGN);
  if (bench) return htetro::avrsim::run_bench(opt, std::cout, std::cerr, transient_mode);
  return serve(opt, seconds);
}
