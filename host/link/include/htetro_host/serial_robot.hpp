// The real (or firmware-in-the-loop) hTetro behind RobotInterface, over a
// LinkClient: odometry from telemetry through the core's forward
// kinematics, or external poses over UDP (pose_input.hpp).
#pragma once

#include <memory>
#include <optional>
#include <ostream>
#include <string>

#include "htetro/htetro.hpp"
#include "htetro_host/link_client.hpp"
#include "htetro_host/pose.hpp"
#include "htetro_host/pose_estimator.hpp"
#include "htetro_host/pose_input.hpp"
#include "htetro_host/robot_interface.hpp"

namespace htetro::host {

/// Dead reckoning from telemetry: per tick, wheel angle increments from the
/// encoder counts (positive forward), module speeds v_i = r_w (dphi_L +
/// dphi_R) / 2 / dt (core module_speed_from_wheels), headings alpha_i +
/// beta_i, the body twist by the core's forward_kinematics, integrated with
/// the midpoint rule on theta.
class Odometry {
 public:
  Odometry(htetro::Shape shape, const htetro::RobotParams<double>& params, double counts_per_wheel_rev,
           const Pose2& start);
  /// Feeds one telemetry frame; true when the pose advanced (from the second frame on).
  bool update(const link::Telemetry& t);
  const Pose2& pose() const { return pose_; }
  const htetro::BodyTwist<double>& twist() const { return twist_; }

 private:
  htetro::RobotParams<double> params_;
  htetro::ShapeGeometry<double> geometry_;
  double counts_per_rev_;
  Pose2 pose_;
  htetro::BodyTwist<double> twist_{0.0, 0.0, 0.0};
  bool have_last_ = false;
  uint32_t last_time_us_ = 0;
  int32_t last_counts_[link::kWheels] = {};
};

struct SerialRobotConfig {
  int udp_port = 0;  ///< 0: poses from odometry; else UDP on pose_bind:port
  /// With a UDP port: fuse the UDP poses with odometry (PoseEstimator) and
  /// hand the tracker the fused pose at odom_pose_rate_hz, while the last
  /// accepted fix is at most fusion.dead_reckoning_max old; false: the UDP
  /// poses themselves (pose-only).
  bool fuse = true;
  FusionConfig fusion;
  std::string pose_bind = "127.0.0.1";  ///< address the UDP pose socket binds to
  std::string pose_sender;              ///< accepted sender "ADDR:PORT"; empty: the first one
  double pose_jump_m = 0.5;             ///< refuse a UDP pose this far from the dead-reckoned prediction [m]
  double pose_jump_rad = 0.5235987755982988;  ///< ... or this far in heading [rad] (30 deg)
  bool clear_faults = false;        ///< connect() clears latched faults; false: it refuses to run with any
  std::ostream* notices = nullptr;  ///< optional: warnings (other pose senders, cleared faults)
  double odom_pose_rate_hz = 10;    ///< odometry poses handed to the tracker per second
  double twist_resend = 0.05;       ///< the held twist is resent at least this often [s] (watchdog 0.25 s)
  /// A command-watchdog trip while the link is alive (the host was stalled,
  /// or its bytes were lost, for longer than the watchdog; the firmware has
  /// already ramped the wheels to zero and latched the fault): wait_for
  /// clears it, resends the held twist and carries on, with a warning on
  /// `notices`, at most this many times per run; the next trip is an error
  /// (Rejected) as before. 0: every trip is an error. Only a watchdog fault
  /// alone is recovered; any other fault still ends the run.
  int watchdog_recoveries = 3;
};

class SerialRobot final : public RobotInterface {
 public:
  SerialRobot(LinkClient& client, htetro::Shape shape, const htetro::RobotParams<double>& params,
              const Pose2& start, const SerialRobotConfig& config);

  /// Handshake (with retries), reads the motor parameters for odometry,
  /// checks the latched faults (with clear_faults: clears and reports them;
  /// without: fails naming them, Rejected), sets and locks the shape.
  /// *error is one line on failure.
  LinkStatus connect(std::string* error, double lock_timeout = 3.0);

  LinkStatus set_shape(htetro::Shape shape) override;
  LinkStatus send_twist(const htetro::BodyTwist<double>& twist) override;
  /// Sends Stop (the firmware goes Idle, where its command watchdog does not
  /// apply) and resends nothing until the next send_twist.
  LinkStatus stop() override;
  std::optional<PoseMeasurement> receive_pose() override;
  std::optional<ModuleTelemetry> receive_telemetry() override;
  double now() const override;
  /// Reads the link for `seconds`: Closed when the port failed, Timeout when
  /// telemetry stopped (link lost), Rejected when the firmware faulted or
  /// refused the twist. error() says which.
  LinkStatus wait_for(double seconds) override;

  const std::string& error() const { return error_; }
  LinkStatus move_hinge(uint8_t hinge, int16_t to_deg) override;
  std::string last_error() const override { return error_; }
  const Odometry& odometry() const { return *odometry_; }
  std::optional<link::Telemetry> last_raw() const { return last_raw_; }
  /// Watchdog trips wait_for recovered from (SerialRobotConfig::watchdog_recoveries).
  int watchdog_recoveries() const { return recovered_trips_; }
  /// The longest the host went without sending a motion command while one
  /// was held, in its own wall time [s] (the stall a trip came from).
  double longest_host_silence() const { return longest_silence_; }
  /// UDP pose input (nullptr in odometry mode).
  const UdpPoseInput* pose_input() const { return udp_.get(); }
  /// The fusion (nullptr unless fusing UDP poses with odometry).
  const PoseEstimator* estimator() const { return estimator_.get(); }

 private:
  void on_telemetry(const link::Telemetry& t);
  /// Gates a UDP pose against the last accepted one moved by odometry since.
  bool accept_udp_pose(const PoseMeasurement& p);
  /// The firmware reports Faulted: true when it was a watchdog trip this run
  /// may recover from and the recovery (ClearFaults, the held twist again)
  /// was acknowledged; false: the run must end (error_ set by the caller).
  bool recover_watchdog_trip();
  /// Reads telemetry for up to `seconds` until a frame arrives.
  bool await_telemetry(double seconds);
  LinkStatus fail(LinkStatus s, const std::string& e) {
    error_ = e;
    return s;
  }

  LinkClient& client_;
  htetro::Shape shape_;
  htetro::RobotParams<double> params_;
  Pose2 start_;
  SerialRobotConfig config_;
  LinkClient::Clock::time_point t0_;
  std::unique_ptr<Odometry> odometry_;
  std::unique_ptr<UdpPoseInput> udp_;
  std::unique_ptr<PoseEstimator> estimator_;
  htetro::BodyTwist<float> twist_{0.0f, 0.0f, 0.0f};
  double last_twist_sent_ = -1e9;
  bool stopped_ = false;  ///< stop() sent; the held twist is not resent
  double next_odom_pose_ = 0.0;
  std::optional<PoseMeasurement> pose_;
  std::optional<ModuleTelemetry> telemetry_;
  std::optional<link::Telemetry> last_raw_;
  uint16_t rejected_seen_ = 0;
  int recovered_trips_ = 0;
  double longest_silence_ = 0.0;
  /// After a recovery: frames still reporting the cleared trip (sent before
  /// the firmware saw ClearFaults) are ignored until this host time [s].
  double ignore_trip_until_ = -1.0;
  bool have_fix_ = false;
  Pose2 fix_;          ///< last accepted UDP pose
  Pose2 odom_at_fix_;  ///< odometry when it arrived
  std::string error_;
};

}  // namespace htetro::host
