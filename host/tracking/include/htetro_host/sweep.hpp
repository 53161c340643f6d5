// `htetro experiment --sweep`: the paper's course for the seven shapes at
// 1x, 2x, 3x and 4x a disturbance profile (scaled_disturbances(), every
// effect's magnitude times the level), three seeds each.
#pragma once

#include <ostream>
#include <string>

#include "htetro_host/config_file.hpp"

namespace htetro::host {

struct SweepOptions {
  std::string dir;          ///< output folder (exists)
  RunConfig config;         ///< the 1x configuration (profile + config file)
  std::string config_path;  ///< for the report ("" = none)
  unsigned jobs = 2;        ///< worker threads
  bool plots = true;
};

/// Runs the sweep, writes DIR/sweep.md (tables), DIR/sweep.csv (one row per
/// run: shape,level,seed,completed,time,rms_x,rms_y,slip_rms,slip_max) and,
/// with plots, DIR/sweep.png (tools/plot_sweep.py: RMS against level, one
/// line per shape). Returns 0 when every run completed, kExitTimeout otherwise.
int run_sweep(const SweepOptions& o, std::ostream& out, std::ostream& err);

}  // namespace htetro::host
