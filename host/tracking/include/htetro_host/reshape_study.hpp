// `htetro experiment --reshape`: all 42 shape transitions in the in-process
// simulator (the real firmware on the SITL board executes the core's plan,
// the articulated plant turns the hinges), measured against the plant's
// truth (host/tracking/src/reshape_study.cpp).
#pragma once

#include <ostream>
#include <string>
#include <vector>

#include "htetro/htetro.hpp"
#include "htetro_host/config_file.hpp"

namespace htetro::host {

class TransformLog;

/// One transition's figures, from the plant's truth.
struct ReshapeRow {
  htetro::Shape from = htetro::Shape::O, to = htetro::Shape::O;
  int steps = 0;                 ///< moves of the plan
  int steps_done = 0;            ///< moves latched
  double swept_deg = 0.0;        ///< the plan's cost [deg]
  double seconds = 0.0;          ///< robot time from the first move request to the last latch [s]
  double drift_m = 0.0;          ///< anchor (block 2) centre displacement, start to end [m]
  double turn_rad = 0.0;         ///< anchor heading change, start to end, |wrapped| [rad]
  double wheel_rate_peak = 0.0;  ///< max |actual wheel rate| over the run, any wheel [rad/s]
  double slip_max = 0.0;         ///< max |module slip velocity| over the run [m/s]
  uint32_t collisions = 0;       ///< plant steps with overlapping blocks
  bool ok = false;
  std::string error;  ///< the transformer's line when !ok
};

/// Runs one transition from rest at the origin in the simulation of cfg;
/// with log, records every telemetry frame into it.
ReshapeRow run_reshape(htetro::Shape from, htetro::Shape to, const RunConfig& cfg,
                       TransformLog* log = nullptr);

/// The 42 ordered pairs of distinct shapes, I L Z O T S J order.
std::vector<std::pair<htetro::Shape, htetro::Shape>> all_transitions();

/// Writes the markdown table (header + one row per transition) and the summary line.
void write_reshape_table(std::ostream& f, const std::vector<ReshapeRow>& rows);

struct ReshapeStudyOptions {
  std::string dir = "experiment";  ///< reshape.md, reshape.csv, reshape.png
  std::string plot_dir;            ///< non-empty: transform_<A>_<B>.csv/.png of kFigureTransitions here
  RunConfig cfg;
  unsigned jobs = 2;
  bool plots = true;
};

/// Runs all 42 and writes the files; returns kExitOk when every transition
/// completed, kExitTimeout when one did not, kExitBadInput (one line on err)
/// when a folder cannot be written; a plot failure is reported on err.
int run_reshape_study(const ReshapeStudyOptions& opt, std::ostream& out, std::ostream& err);

}  // namespace htetro::host
