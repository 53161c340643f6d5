#include "budget.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>
#include <vector>

namespace htetro::avrsim {

namespace {

template <typename T>
std::string min_med_max(std::vector<T> v) {
  std::ostringstream o;
  if (v.empty()) {
    o << "{\"min\": 0, \"median\": 0, \"max\": 0, \"count\": 0}";
    return o.str();
  }
  std::sort(v.begin(), v.end());
  o << "{\"min\": " << v.front() << ", \"median\": " << v[v.size() / 2] << ", \"max\": " << v.back()
    << ", \"count\": " << v.size() << "}";
  return o.str();
}

std::string num(double x) {
  char b[64];
  std::snprintf(b, sizeof b, "%.5f", x);
  return b;
}

}  // namespace

std::string budget_json(const AvrSim& sim, const BenchExtra& extra) {
  const Stats& s = sim.stats();
  const double f = sim.frequency();
  // Tick period from the tick starts (Timer1), default 20 ms.
  double period_cycles = 0.02 * f;
  if (s.tick_starts.size() > 2) {
    period_cycles = static_cast<double>(s.tick_starts.back() - s.tick_starts.front()) /
                    static_cast<double>(s.tick_starts.size() - 1);
  }
  // CPU load: cycles inside the tick markers over all cycles since the first tick.
  double busy = 0.0;
  for (uint64_t c : s.loop_cycles) busy += static_cast<double>(c);
  const double span = static_cast<double>(s.loop_cycles.size()) * period_cycles;
  const double load = span > 0 ? busy / span : 0.0;
  uint64_t loop_max = 0;
  for (uint64_t c : s.loop_cycles) loop_max = std::max(loop_max, c);

  // Bus: bytes x 10-bit byte time at the real baud (117,647) per tick.
  const double byte_s = 10.0 / (f / (8.0 * 17.0));
  const double tick_s = period_cycles / f;
  std::ostringstream bus;
  double worst = 0.0;
  bus << "{";
  for (size_t l = 0; l < 2; ++l) {
    std::vector<double> occ;
    for (uint32_t b : s.bus_bytes_per_tick[l]) occ.push_back(b * byte_s / tick_s);
    std::sort(occ.begin(), occ.end());
    const double med = occ.empty() ? 0.0 : occ[occ.size() / 2];
    const double mx = occ.empty() ? 0.0 : occ.back();
    worst = std::max(worst, mx);
    bus << "\"serial" << (l + 1) << "\": {\"min\": " << num(occ.empty() ? 0.0 : occ.front())
        << ", \"median\": " << num(med) << ", \"max\": " << num(mx) << "}, ";
  }
  bus << "\"worst\": " << num(worst) << "}";

  // simavr completes every SPI byte after a fixed 100 us; on the board a byte
  // at 500 kHz takes 16 us. The loop figure is also given without that excess.
  std::vector<uint64_t> loop_hw;
  const size_t n = std::min(s.loop_cycles.size(), s.spi_bytes_per_tick.size());
  for (size_t i = 0; i < n; ++i) {
    const uint64_t excess = static_cast<uint64_t>(s.spi_bytes_per_tick[i]) * (100 - 16) * 16;
    loop_hw.push_back(s.loop_cycles[i] > excess ? s.loop_cycles[i] - excess : 0);
  }
  double busy_hw = 0.0;
  for (uint64_t c : loop_hw) busy_hw += static_cast<double>(c);
  const double load_hw = (loop_hw.empty() || period_cycles <= 0)
                             ? 0.0
                             : busy_hw / (static_cast<double>(loop_hw.size()) * period_cycles);

  // LinkServer::poll (0x21/0x22), run once per main-loop pass: the idle
  // pass costs the minimum; the link's work is what passes cost above it.
  uint64_t link_min = 0;
  double link_busy = 0.0, link_total = 0.0;
  if (!s.link_cycles.empty()) {
    link_min = *std::min_element(s.link_cycles.begin(), s.link_cycles.end());
    for (uint64_t c : s.link_cycles) {
      link_busy += static_cast<double>(c - link_min);
      link_total += static_cast<double>(c);
    }
  }
  const double all_cycles =
      (s.tick_starts.empty() ? 0.0 : static_cast<double>(sim.cycle() - s.tick_starts.front()));
  const double link_load = all_cycles > 0 ? link_busy / all_cycles : 0.0;
  const double link_poll_share = all_cycles > 0 ? link_total / all_cycles : 0.0;
  // Firmware::poll's MotorBus::poll between ticks (0x91/0x92), measured like
  // the link: what its passes cost above the idle pass.
  double bus_busy = 0.0, bus_total = 0.0;
  if (!s.bus_poll_cycles.empty()) {
    const uint64_t bus_min = *std::min_element(s.bus_poll_cycles.begin(), s.bus_poll_cycles.end());
    for (uint64_t c : s.bus_poll_cycles) {
      bus_busy += static_cast<double>(c - bus_min);
      bus_total += static_cast<double>(c);
    }
  }
  const double bus_poll_load = all_cycles > 0 ? bus_busy / all_cycles : 0.0;
  // The same passes with their idle part (like link_poll_share): the CPU
  // the bus poll takes between ticks in all.
  const double bus_poll_share = all_cycles > 0 ? bus_total / all_cycles : 0.0;
  // ISR bodies outside the tick, the link poll and the bus poll (the encoder sampler).
  const double isr_outside_load =
      all_cycles > 0 ? static_cast<double>(s.isr_cycles_outside) / all_cycles : 0.0;
  // Missed Timer1 ticks: intervals between tick starts longer than one
  // nominal period are overruns (the firmware merges the pending ticks).
  const double nominal = 0.02 * f;
  uint64_t missed = 0;
  for (size_t i = 1; i < s.tick_starts.size(); ++i) {
    const double k = std::floor(static_cast<double>(s.tick_starts[i] - s.tick_starts[i - 1]) / nominal + 0.5);
    if (k > 1) missed += static_cast<uint64_t>(k - 1);
  }

  // Per-mode core cycles and the tick's other regions (probe markers, hal/probe.hpp).
  const char* mode_names[6] = {"idle", "parallel", "lambda_tan", "lambda_cot", "proportional", "icr_path"};
  std::ostringstream by_mode;
  by_mode << "{";
  for (size_t m = 0; m < 6; ++m) {
    by_mode << (m ? ", " : "") << "\"" << mode_names[m] << "\": " << min_med_max(s.core_cycles_by_mode[m]);
  }
  by_mode << "}";
  std::ostringstream o;
  o << "{\"core_tick_cycles\": " << min_med_max(s.core_cycles)
    << ", \"loop_cycles\": " << min_med_max(s.loop_cycles)
    << ", \"loop_cycles_spi_at_500khz\": " << min_med_max(loop_hw) << ", \"cpu_load_50hz\": " << num(load)
    << ", \"cpu_load_50hz_worst_tick\": " << num(static_cast<double>(loop_max) / period_cycles)
    << ", \"cpu_load_50hz_spi_at_500khz\": " << num(load_hw)
    << ", \"link_poll_cycles\": " << min_med_max(s.link_cycles) << ", \"link_load\": " << num(link_load)
    << ", \"link_poll_share\": " << num(link_poll_share)
    << ", \"cpu_load_with_link\": " << num(load + link_load)
    << ", \"isr_load_outside\": " << num(isr_outside_load)
    << ", \"bus_poll_cycles\": " << min_med_max(s.bus_poll_cycles)
    << ", \"bus_poll_load\": " << num(bus_poll_load) << ", \"bus_poll_share\": " << num(bus_poll_share)
    << ", \"cpu_load_all\": " << num(load + link_load + bus_poll_load + isr_outside_load)
    << ", \"missed_ticks\": " << missed << ", \"bus_occupancy\": " << bus.str()
    << ", \"stack_high_water_bytes\": " << sim.stack_high_water_bytes()
    << ", \"stack_area_bytes\": " << sim.stack_area_bytes()
    << ", \"static_ram_bytes\": " << sim.static_ram_bytes() << ", \"flash_bytes\": " << sim.flash_bytes()
    << ", \"tick_period_cycles\": " << num(period_cycles) << ", \"ticks\": " << s.loop_cycles.size()
    << ", \"sim_seconds\": " << num(sim.time_s()) << ", \"watchdog_resets\": " << sim.watchdog_resets()
    << ", \"course_completed\": " << (extra.course_completed ? "true" : "false")
    << ", \"course_time_s\": " << num(extra.course_time_s)
    << ", \"final_position_error_m\": " << num(extra.final_position_error_m)
    << ", \"pacing\": {\"sim_s\": " << num(extra.pacing.sim_s) << ", \"wall_s\": " << num(extra.pacing.wall_s)
    << ", \"max_lag_s\": " << num(extra.pacing.max_lag_s)
    << ", \"dropped_s\": " << num(extra.pacing.dropped_s) << ", \"resyncs\": " << extra.pacing.resyncs << "}"
    << ", \"core_tick_cycles_by_mode\": " << by_mode.str()
    << ", \"encoder_cycles\": " << min_med_max(s.encoder_cycles)
    << ", \"output_cycles\": " << min_med_max(s.output_cycles)
    << ", \"telemetry_cycles\": " << min_med_max(s.telemetry_cycles)
    << ", \"residual_cycles\": " << min_med_max(s.residual_cycles)
    << ", \"isr_cycles_per_tick\": " << min_med_max(s.isr_cycles_per_tick)
    << ", \"isr_count_per_tick\": " << min_med_max(s.isr_count_per_tick)
    << ", \"firmware_overruns\": " << extra.firmware_overruns << ", \"shape\": \"" << extra.shape << "\"}";
  return o.str();
}

}  // namespace htetro::avrsim
