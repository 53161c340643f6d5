// Run metrics, accumulated once per control tick while the course runs.
//
// Position error (docs/simulation.md): e = p - q, where p is the true
// centroid and q the point of the active reference segment (previous
// waypoint -> current waypoint, straight) nearest to p. RMS X = sqrt(mean
// e_x^2), RMS Y = sqrt(mean e_y^2) over all ticks from start to completion.
// Tracking error: the same against the time-parameterised reference point
// (x_ref, y_ref), which also counts lag along the path.
#pragma once

#include <cstddef>

namespace htetro::host {

class RmsAccumulator {
 public:
  void add(double v) {
    sum_sq_ += v * v;
    ++n_;
  }
  double rms() const;
  size_t count() const { return n_; }

 private:
  double sum_sq_ = 0.0;
  size_t n_ = 0;
};

struct RunMetrics {
  RmsAccumulator err_x, err_y;      ///< cross-track error vs the segment [m]
  RmsAccumulator track_x, track_y;  ///< error vs the moving reference point [m]
  RmsAccumulator slip;              ///< module slip speed, every module every tick [m/s]
  double slip_max = 0.0;            ///< [m/s]
  double err_max = 0.0;             ///< max |e| [m]
  double wheel_rate_peak = 0.0;     ///< max |actual wheel rate| [rad/s]
  double wheel_cmd_peak = 0.0;      ///< max |commanded wheel rate| [rad/s]
  double residual_max_m = 0.0;      ///< max commanded non-concurrency [m]
  double residual_rms_m = 0.0;      ///< filled at the end
  RmsAccumulator residual;          ///< [m]
  /// Sum over the modules of slip^2 times the time since the last tick
  /// accumulated [m^2/s]; unlike slip.rms() not divided by the run's length.
  double slip_energy = 0.0;
  /// Time of the last tick accumulated [s]; < 0: none yet, or after a gap.
  double last_tick_t = -1.0;
};

}  // namespace htetro::host
