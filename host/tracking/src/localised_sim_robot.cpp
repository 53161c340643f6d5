#include "htetro_host/localised_sim_robot.hpp"

namespace htetro::host {

const char* pose_source_name(PoseSource s) {
  switch (s) {
    case PoseSource::Odometry:
      return "odometry";
    case PoseSource::Localiser:
      return "localiser";
    case PoseSource::Fused:
      return "fused";
  }
  return "?";
}

LocalisedSimRobot::LocalisedSimRobot(SimRobot& robot, PoseSource source, const FusionConfig& fusion,
                                     htetro::Shape shape, const htetro::RobotParams<double>& params,
                                     const Pose2& start, double pose_rate_hz)
    : robot_(robot),
      source_(source),
      pose_period_(1.0 / pose_rate_hz),
      odometry_(shape, params, static_cast<double>(robot.firmware().config().motor.counts_per_wheel_rev()),
                start) {
  if (source_ == PoseSource::Fused) estimator_ = std::make_unique<PoseEstimator>(fusion, start, robot_.now());
  last_tick_ = robot_.firmware().tick_count();
}

LinkStatus LocalisedSimRobot::wait_for(double seconds) {
  const LinkStatus s = robot_.wait_for(seconds);
  if (robot_.firmware().tick_count() != last_tick_) {
    last_tick_ = robot_.firmware().tick_count();
    on_tick();
  }
  return s;
}

void LocalisedSimRobot::on_tick() {
  const link::Telemetry lt = robot_.link_telemetry();
  const double t = robot_.now();
  const bool moved = odometry_.update(lt);
  // The localiser: its poses as they arrive (taken latency earlier).
  std::optional<PoseMeasurement> fix = robot_.receive_pose();
  if (fix) ++localiser_poses_;
  switch (source_) {
    case PoseSource::Localiser:
      if (fix) pose_ = fix;
      break;
    case PoseSource::Odometry:
      if (moved && t >= next_pose_) {
        next_pose_ = t + pose_period_;
        pose_ = PoseMeasurement{t, odometry_.pose()};
      }
      break;
    case PoseSource::Fused: {
      estimator_->add_odometry(t, odometry_.pose());
      if (fix) estimator_->add_fix(fix->stamp, fix->pose);
      const std::optional<double> last = estimator_->last_fix_time();
      if (last && t - *last <= estimator_->config().dead_reckoning_max && t >= next_pose_) {
        next_pose_ = t + pose_period_;
        pose_ = PoseMeasurement{t, estimator_->estimate()};
      }
      break;
    }
  }
}

std::optional<PoseMeasurement> LocalisedSimRobot::receive_pose() {
  std::optional<PoseMeasurement> p = pose_;
  pose_.reset();
  return p;
}

}  // namespace htetro::host
