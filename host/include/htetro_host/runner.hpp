// Runs a course: the tracker drives a RobotInterface until the last waypoint
// is reached or the timeout expires; logs and metrics per control tick.
#pragma once

#include <ostream>
#include <string>

#include "htetro/htetro.hpp"
#include "htetro_host/course.hpp"
#include "htetro_host/log_writer.hpp"
#include "htetro_host/metrics.hpp"
#include "htetro_host/robot_interface.hpp"
#include "htetro_sim/sim_config.hpp"
#include "htetro_host/tracker.hpp"

namespace htetro::host {

class Plant;

struct RunSummary {
  bool completed = false;
  double time = 0.0;               ///< robot time at completion or timeout [s]
  size_t waypoints_reached = 0;
  size_t waypoint_count = 0;
  double rms_x = 0.0, rms_y = 0.0;           ///< cross-track error vs the segment [m]
  double rms_track_x = 0.0, rms_track_y = 0.0;  ///< vs the moving reference point [m]
  double err_max = 0.0;            ///< [m]
  double slip_rms = 0.0, slip_max = 0.0;    ///< [m/s]
  double wheel_rate_peak = 0.0;    ///< actual [rad/s]
  double wheel_cmd_peak = 0.0;     ///< commanded [rad/s]
  double residual_max_m = 0.0, residual_rms_m = 0.0;  ///< commanded non-concurrency [m]
  double wall_seconds = 0.0;       ///< wall-clock time of the run [s]
  long ticks = 0;
  LinkStatus link = LinkStatus::Ok;  ///< not Ok: the robot's link failed and the run stopped early
  /// False on a real robot (no ground truth): errors are against the host's
  /// own pose estimate; slip and the metre non-concurrency are not measured.
  bool has_truth = true;
};

struct RunOptions {
  Course course;
  Pose2 start;
  htetro::Shape shape = htetro::Shape::O;
  htetro::RobotParams<double> params;
  TrackerConfig tracker;
  double timeout = 300.0;       ///< robot time limit [s]
  double poll_period = 0.001;   ///< how often the loop polls the robot [s]
  LogWriter* log = nullptr;     ///< optional
  std::ostream* progress = nullptr;  ///< optional progress display
  bool progress_tty = false;    ///< rewrite one line (\r) instead of printing lines
};

/// The generic loop. truth (may be nullptr on hardware) supplies the true
/// pose and module states for logs and metrics; without it the tracker's
/// estimate and the telemetry are logged.
RunSummary run_course(RobotInterface& robot, const Plant* truth, const RunOptions& options);

/// Builds a SimRobot from `sim` and runs the course on it.
RunSummary run_simulation(const RunOptions& options, const SimConfig& sim);

/// The summary as human-readable lines.
void print_summary(std::ostream& out, const RunSummary& s, htetro::Shape shape);

}  // namespace htetro::host
