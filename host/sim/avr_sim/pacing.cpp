#include "pacing.hpp"

#include <chrono>
#include <thread>

namespace htetro::avrsim {

bool run_real_time(AvrSim& sim, const HostIo& io, const std::atomic<bool>& stop, double seconds,
                   PacingReport* report, std::ostream* log) {
  using Clock = std::chrono::steady_clock;
  using Sec = std::chrono::duration<double>;
  std::vector<uint8_t> in, out;
  auto prev = sim.on_host_byte;
  sim.on_host_byte = [&out](uint8_t b) { out.push_back(b); };
  const auto wall0 = Clock::now();
  const double sim0 = sim.time_s();
  // sim time sim_ref corresponds to wall time wall_ref (moved when a lag is dropped).
  auto wall_ref = wall0;
  double sim_ref = sim0;
  PacingReport r;
  bool ok = true;
  while (!stop.load(std::memory_order_relaxed)) {
    in.clear();
    io.read(&in);
    if (!in.empty()) sim.host_write(in.data(), in.size());
    if (!sim.run_for_us(1000)) {
      ok = false;
      break;
    }
    if (!out.empty()) {
      io.write(out);
      out.clear();
    }
    const double sim_t = sim.time_s();
    const auto target = wall_ref + std::chrono::duration_cast<Clock::duration>(Sec(sim_t - sim_ref));
    const auto now = Clock::now();
    if (now < target) {
      std::this_thread::sleep_until(target);
    } else {
      const double lag = Sec(now - target).count();
      if (lag > r.max_lag_s) r.max_lag_s = lag;
      if (lag > kMaxCatchUp) {  // drop the lag: never run ahead to catch up
        wall_ref = now;
        sim_ref = sim_t;
        r.dropped_s += lag;
        ++r.resyncs;
        if (log && lag > 0.1)
          *log << "htetro-avr-sim: " << lag << " s behind real time, dropped (not caught up)\n";
      }
    }
    if (seconds > 0 && sim_t - sim0 >= seconds) break;
  }
  r.sim_s = sim.time_s() - sim0;
  r.wall_s = Sec(Clock::now() - wall0).count();
  sim.on_host_byte = prev;
  if (report) *report = r;
  return ok;
}

}  // namespace htetro::avrsim
