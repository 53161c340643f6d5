// The estimator in the loop of the in-process simulator: a SimRobot whose
// tracker is handed the pose one source gives, built the way SerialRobot
// builds it on the real link (`htetro track`):
//   Odometry   dead reckoning from the firmware's telemetry (encoder counts,
//              steering angles; Odometry) at pose_rate_hz, no localiser;
//   Localiser  the localiser's poses themselves (the simulated LIDAR/SLAM
//              sensor: rate, latency, noise, jumps, dropouts of
//              SimConfig::pose), as `htetro sim` and `track --pose raw:udp:`;
//   Fused      odometry and the localiser fused by PoseEstimator (latency
//              replay, jump gate), the estimate at pose_rate_hz while the
//              last accepted fix is at most fusion.dead_reckoning_max old
//              (as `track --pose fused:udp:`).
// Everything else (twists, shape, hinge moves, telemetry) passes through.
#pragma once

#include <memory>
#include <optional>
#include <string>

#include "htetro_host/pose_estimator.hpp"
#include "htetro_host/robot_interface.hpp"
#include "htetro_host/serial_robot.hpp"
#include "htetro_sim/sim_robot.hpp"

namespace htetro::host {

enum class PoseSource : uint8_t { Odometry, Localiser, Fused };
/// "odometry", "localiser", "fused".
const char* pose_source_name(PoseSource s);

class LocalisedSimRobot final : public RobotInterface {
 public:
  /// `robot` must outlive this; its shape, parameters and start pose are
  /// the odometry's.
  LocalisedSimRobot(SimRobot& robot, PoseSource source, const FusionConfig& fusion, htetro::Shape shape,
                    const htetro::RobotParams<double>& params, const Pose2& start,
                    double pose_rate_hz = 10.0);

  LinkStatus set_shape(htetro::Shape shape) override { return robot_.set_shape(shape); }
  LinkStatus send_twist(const htetro::BodyTwist<double>& t) override { return robot_.send_twist(t); }
  LinkStatus stop() override { return robot_.stop(); }
  std::optional<PoseMeasurement> receive_pose() override;
  std::optional<ModuleTelemetry> receive_telemetry() override { return robot_.receive_telemetry(); }
  double now() const override { return robot_.now(); }
  LinkStatus wait_for(double seconds) override;
  LinkStatus move_hinge(uint8_t hinge, int16_t to_deg) override { return robot_.move_hinge(hinge, to_deg); }
  std::string last_error() const override { return robot_.last_error(); }

  /// The fusion (nullptr unless Fused).
  const PoseEstimator* estimator() const { return estimator_.get(); }
  long localiser_poses() const { return localiser_poses_; }  ///< poses the localiser delivered

 private:
  /// After each firmware tick: odometry, the fusion, the pose handed on.
  void on_tick();

  SimRobot& robot_;
  PoseSource source_;
  double pose_period_;
  Odometry odometry_;
  std::unique_ptr<PoseEstimator> estimator_;
  uint32_t last_tick_ = 0;
  double next_pose_ = 0.0;
  long localiser_poses_ = 0;
  std::optional<PoseMeasurement> pose_;
};

}  // namespace htetro::host
