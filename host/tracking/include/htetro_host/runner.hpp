// Runs a course: the tracker drives a RobotInterface until the last waypoint
// is reached or the timeout expires; logs and metrics per control tick.
#pragma once

#include <signal.h>

#include <functional>
#include <optional>
#include <ostream>
#include <string>

#include "htetro/htetro.hpp"
#include "htetro_host/course.hpp"
#include "htetro_host/log_writer.hpp"
#include "htetro_host/metrics.hpp"
#include "htetro_host/robot_interface.hpp"
#include "htetro_host/tracker.hpp"
#include "htetro_sim/sim_config.hpp"

namespace htetro::host {

class Plant;

struct RunSummary {
  bool completed = false;
  double time = 0.0;  ///< robot time at completion or timeout [s]
  size_t waypoints_reached = 0;
  size_t waypoint_count = 0;
  double rms_x = 0.0, rms_y = 0.0;                    ///< cross-track error vs the segment [m]
  double rms_track_x = 0.0, rms_track_y = 0.0;        ///< vs the moving reference point [m]
  double err_max = 0.0;                               ///< [m]
  double slip_rms = 0.0, slip_max = 0.0;              ///< [m/s]
  double wheel_rate_peak = 0.0;                       ///< actual [rad/s]
  double wheel_cmd_peak = 0.0;                        ///< commanded [rad/s]
  double residual_max_m = 0.0, residual_rms_m = 0.0;  ///< commanded non-concurrency [m]
  double wall_seconds = 0.0;                          ///< wall-clock time of the run [s]
  long ticks = 0;
  LinkStatus link = LinkStatus::Ok;  ///< not Ok: the robot's link failed and the run stopped early
  int transformations = 0;           ///< shape transformations carried out
  htetro::Shape final_shape = htetro::Shape::O;  ///< the shape at the end of the run
  double transform_seconds = 0.0;                ///< robot time spent in them [s] (not in the RMS figures)
  std::string transform_error;                   ///< one line when a transformation failed (the run stops)
  /// False on a real robot (no ground truth): errors are against the host's
  /// own pose estimate; slip and the metre non-concurrency are not measured.
  bool has_truth = true;
  /// True when the run gave up because no fresh pose arrived for
  /// RunOptions::pose_give_up seconds (the robot had been stopped).
  bool pose_lost = false;
  /// Times the robot was stopped because the newest pose was too old.
  long pose_stale_stops = 0;
  /// Non-zero: the run was stopped by this signal (SIGINT, SIGTERM).
  int interrupted_by = 0;
  /// With ground truth (a plant, or RunOptions::true_pose): the same
  /// cross-track error computed from the host's pose estimate instead of the
  /// true pose, the estimate's own error, and where the robot truly ended.
  double est_rms_x = 0.0, est_rms_y = 0.0;  ///< estimate vs the segment [m]
  double pose_error_rms = 0.0;              ///< |estimate - truth| per tick [m]
  bool slip_measured = false;               ///< a plant was there (slip, metre non-concurrency)
  double final_true_error = -1.0;  ///< true distance to the last waypoint at the end [m]; < 0: unknown
  /// Sum over the modules of slip^2 dt over the run [m^2/s] (with a plant):
  /// unlike slip_rms not divided by the run's length, so a run that ends
  /// sooner (fewer near-zero ticks of Align and Settle) is not charged for it.
  double slip_energy = 0.0;
};

struct RunOptions {
  Course course;
  Pose2 start;
  htetro::Shape shape = htetro::Shape::O;
  htetro::RobotParams<double> params;
  TrackerConfig tracker;
  double timeout = 300.0;            ///< robot time limit [s]
  double poll_period = 0.001;        ///< how often the loop polls the robot [s]
  LogWriter* log = nullptr;          ///< optional
  std::ostream* progress = nullptr;  ///< optional progress display
  bool progress_tty = false;         ///< rewrite one line (\r) instead of printing lines
  /// Optional: rows of every transformation (truth from the plant), for the
  /// transformation figure (tools/plot_transform.py).
  class TransformLog* transform_log = nullptr;
  /// Transform into this shape before the course (htetro sim --reshape).
  bool reshape = false;
  htetro::Shape reshape_to = htetro::Shape::O;
  /// Stale-pose rule: when no pose has arrived for pose_timeout seconds the
  /// robot is commanded to a zero twist and the tracker holds; the first
  /// fresh pose resumes it. After pose_give_up seconds without a pose (also
  /// before the first one) the run ends with RunSummary::pose_lost.
  double pose_timeout = 0.5;        ///< [s]
  double pose_give_up = 5.0;        ///< [s]
  double no_pose_warning = 2.0;     ///< warn once when no pose has arrived this long after the start [s]
  std::ostream* notices = nullptr;  ///< optional: one line per stale stop / resume / warning
  /// Optional: the loop ends as soon as *interrupt is non-zero (its value,
  /// a signal number, goes into RunSummary::interrupted_by).
  const volatile sig_atomic_t* interrupt = nullptr;
  /// Optional ground truth without a plant (SIL: the simulator publishes its
  /// plant's pose, `track --truth udp:PORT`): the newest true pose, if any.
  std::function<std::optional<Pose2>()> true_pose;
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
