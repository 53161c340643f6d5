// htetro-avr-sim: the real ATmega2560 firmware under simavr (docs/avr_sim.md).
//
//   htetro-avr-sim [--shape S] [--ideal] [--seconds T] FIRMWARE.elf
//       serves the host link on a pseudo-terminal (path = first stdout line),
//       paced to real time; `htetro track --port <path>` drives it.
//   htetro-avr-sim --bench [--shape S] FIRMWARE.elf
//       drives the paper's course itself (tracker in-process over an
//       in-process byte pipe) and prints one JSON object of budget figures.
#include <signal.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstring>
#include <iostream>
#include <string>
#include <thread>
#include <vector>

#include "avr_sim.hpp"
#include "bench.hpp"
#include "budget.hpp"
#include "pty_link.hpp"

namespace {

volatile sig_atomic_t g_stop = 0;
void on_signal(int) { g_stop = 1; }

int usage() {
  std::cerr << "usage: htetro-avr-sim [--bench] [--shape O|S|T|Z|I|L|J] [--ideal] [--seconds T] FIRMWARE.elf\n";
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
  std::vector<uint8_t> out, in;
  sim.on_host_byte = [&out](uint8_t b) { out.push_back(b); };
  std::cout << pty.path() << std::endl;
  std::cerr << "htetro-avr-sim: " << opt.elf << " on simulated atmega2560 @16 MHz, host link " << pty.path()
            << ", shape " << htetro::shape_letter(opt.shape) << "\n";
  const auto wall0 = std::chrono::steady_clock::now();
  double behind_max = 0.0;
  while (!g_stop) {
    in.clear();
    pty.read_available(&in);
    if (!in.empty()) sim.host_write(in.data(), in.size());
    if (!sim.run_for_us(1000)) {
      std::cerr << "htetro-avr-sim: the core stopped (crash)\n";
      return 1;
    }
    if (!out.empty()) {
      pty.write(out);
      out.clear();
    }
    // Pace to real time (simavr runs several times faster than the chip).
    const double sim_t = sim.time_s();
    const double wall_t = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
    if (sim_t > wall_t) {
      std::this_thread::sleep_for(std::chrono::duration<double>(sim_t - wall_t));
    } else if (wall_t - sim_t > behind_max + 0.1) {
      behind_max = wall_t - sim_t;
      std::cerr << "htetro-avr-sim: " << behind_max << " s behind real time\n";
    }
    if (seconds > 0 && sim_t >= seconds) break;
  }
  std::cerr << "htetro-avr-sim: stopped at t = " << sim.time_s() << " s, " << sim.stats().loop_cycles.size()
            << " ticks, " << sim.watchdog_resets() << " resets\n";
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  htetro::avrsim::Options opt;
  bool bench = false;
  double seconds = 0.0;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--bench") {
      bench = true;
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
  if (bench) return htetro::avrsim::run_bench(opt, std::cout, std::cerr);
  return serve(opt, seconds);
}
