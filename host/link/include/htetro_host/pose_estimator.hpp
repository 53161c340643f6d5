// Odometry fused with an external localiser (LIDAR/SLAM over UDP, or the
// simulator's pose sensor), latency-compensated the way WPILib's
// SwerveDrivePoseEstimator does it: the estimator keeps a short history of
// odometry poses; a localiser pose stamped t (taken t, arriving later) is
// compared with the estimate *at t*, the correction is applied there, and the
// odometry since t is replayed on top of the corrected pose.
//
// The replay is implicit: the estimate is an anchor (the corrected pose at
// the last fix, and the odometry pose then) composed with the odometry motion
// since, est(t) = anchor_est (+) (anchor_odom^-1 (+) odom(t)), so a fix at t
// moves every later estimate by the same rigid correction.
//
// Gains per axis as a scalar Kalman update: each axis has a variance that
// grows with the odometry's own motion (odom_xy_std^2 per metre travelled,
// odom_theta_std^2 per metre travelled plus per radian turned) and shrinks at
// a fix, K = P / (P + R) with R = pose_*_std^2. The position correction is
// taken in the estimate's body frame at t (x along, y across), where
// odometry errors are separate.
//
// Jump gate: a fix whose position innovation exceeds gate_sigma * sqrt(P + R)
// (per axis, and likewise the heading) is refused and counted; after
// gate_reset refusals in a row the next fix is accepted whatever it says
// (the estimate, not the localiser, was wrong: e.g. a wheel slipped).
#pragma once

#include <deque>
#include <optional>

#include "htetro_host/pose.hpp"

namespace htetro::host {

struct FusionConfig {
  double odom_xy_std = 0.02;     ///< odometry position error growth [m per sqrt(m) travelled]
  double odom_theta_std = 0.02;  ///< odometry heading error growth [rad per sqrt(m travelled + rad turned)]
  double pose_xy_std = 0.03;     ///< localiser position noise per axis [m]
  double pose_theta_std = 0.02;  ///< localiser heading noise [rad]
  double history = 1.5;          ///< odometry kept for rewinding [s]; older fixes are refused
  double gate_sigma = 5.0;       ///< refuse fixes further than this many sigma; 0 = no gate
  int gate_reset = 3;            ///< accept the fix after this many refusals in a row
  /// Fused poses are handed on only this long after the last accepted fix [s]
  /// (then the stale-pose rule stops the robot: no unbounded dead reckoning).
  double dead_reckoning_max = 1.0;
  double start_xy_std = 0.5;     ///< uncertainty of the start pose [m]
  double start_theta_std = 0.2;  ///< [rad]
};

struct FusionCounts {
  long accepted = 0;
  long gated = 0;    ///< refused by the jump gate
  long too_old = 0;  ///< stamped before the odometry history or before the last fix
};

class PoseEstimator {
 public:
  PoseEstimator(const FusionConfig& config, const Pose2& start, double t0);

  /// One odometry pose at time t [s] (non-decreasing; an older t is ignored).
  void add_odometry(double t, const Pose2& odom);
  /// A localiser pose taken at t [s]; false when refused (gate, too old).
  bool add_fix(double t, const Pose2& measured);

  /// The estimate at the newest odometry time.
  Pose2 estimate() const;
  /// The estimate at time t within the history (clamped to it).
  Pose2 estimate_at(double t) const;
  /// Standard deviations of the current estimate: position per axis [m], heading [rad].
  double xy_std() const;
  double theta_std() const;
  /// Time of the last accepted fix (nullopt before the first).
  std::optional<double> last_fix_time() const { return last_fix_; }
  double newest_time() const { return history_.empty() ? anchor_.t : history_.back().t; }
  const FusionCounts& counts() const { return counts_; }
  const FusionConfig& config() const { return config_; }

 private:
  struct Sample {
    double t;
    Pose2 odom;
    double travel;  ///< cumulative metres travelled
    double turn;    ///< cumulative |radians| turned
  };
  struct Anchor {
    double t;
    Pose2 est;             ///< corrected pose at t
    Sample odom;           ///< odometry at t
    double p_xy, p_theta;  ///< variances at t [m^2], [rad^2]
  };
  Sample sample_at(double t) const;
  Pose2 estimate_from(const Sample& s) const;
  void variances_at(const Sample& s, double* p_xy, double* p_theta) const;

  FusionConfig config_;
  std::deque<Sample> history_;
  Anchor anchor_;
  std::optional<double> last_fix_;
  int refused_in_row_ = 0;
  FusionCounts counts_;
};

/// The rigid motion b relative to a, expressed in a's frame: a^-1 (+) b.
Pose2 pose_between(const Pose2& a, const Pose2& b);
/// a (+) d: d applied in a's frame.
Pose2 pose_compose(const Pose2& a, const Pose2& d);

}  // namespace htetro::host
