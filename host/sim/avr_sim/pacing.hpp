// Runs an AvrSim against a host endpoint (the pty, or one end of an
// in-process byte pipe) with its simulated time locked to the wall clock.
//
// The firmware only knows simulated time (its 250 ms command watchdog, its
// 50 Hz tick); the host knows wall time (its keep-alive: a Twist or a Stop at
// least every 100 ms). Host bytes enter the simulation when they arrive, so a
// gap of G wall seconds between two host commands is a gap of G * (simulated
// rate) in the firmware's time. The pacer never lets the simulation run
// faster than real time for more than kMaxCatchUp: when it falls behind (the
// machine is loaded, the process was descheduled), the lag is dropped
// instead of caught up, so host commands never appear further apart to the
// firmware than they were sent (catching up 0.4 s at simavr's ~3x would have
// stretched a 100 ms keep-alive to 300 ms and tripped the watchdog). Falling
// behind only makes the firmware's time run slower than the host's.
#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <ostream>
#include <vector>

#include "avr_sim.hpp"

namespace htetro::avrsim {

struct HostIo {
  /// Appends the bytes the host sent since the last call (non-blocking).
  std::function<void(std::vector<uint8_t>*)> read;
  /// Bytes the firmware sent to the host.
  std::function<void(const std::vector<uint8_t>&)> write;
};

struct PacingReport {
  double sim_s = 0.0;      ///< simulated time run [s]
  double wall_s = 0.0;     ///< wall time it took [s]
  double max_lag_s = 0.0;  ///< largest lag behind the wall clock seen [s]
  double dropped_s = 0.0;  ///< lag dropped (not caught up) in total [s]
  uint64_t resyncs = 0;    ///< times the lag was dropped
};

/// Largest lag caught up by running faster than real time [s].
constexpr double kMaxCatchUp = 0.010;

/// Runs in 1 ms slices until `stop` is set or `seconds` (> 0) of simulated
/// time passed. False when the core stopped (crash). `log` (may be null)
/// gets a line when a lag of more than 0.1 s was dropped.
bool run_real_time(AvrSim& sim, const HostIo& io, const std::atomic<bool>& stop, double seconds,
                   PacingReport* report, std::ostream* log);

}  // namespace htetro::avrsim
