// The simulated hTetro behind RobotInterface: the firmware itself
// (fw::Firmware, the code the ATmega2560 runs, with its supervisor, command
// watchdog, slew limits, QPPS rounding and RoboClaw/encoder drivers) on the
// SITL board (sitl_board.hpp), in simulated time, as fast as the CPU allows.
// The host side talks to the firmware through its command interface, the
// calls LinkServer makes when a frame arrives, and behaves like SerialRobot:
// it locks the shape before the run starts and resends the held twist every
// 100 ms so the firmware's 250 ms command watchdog stays fed.
#pragma once

#include <array>
#include <optional>
#include <string>

#include "app/firmware.hpp"
#include "htetro/link/telemetry.hpp"
#include "htetro_host/robot_interface.hpp"
#include "htetro_sim/sensors.hpp"
#include "htetro_sim/sim_config.hpp"
#include "htetro_sim/sitl_board.hpp"

namespace htetro::host {

class SimRobot final : public RobotInterface {
 public:
  /// Boots the firmware, applies `params` through its parameter table,
  /// runs the steering calibration when config.encoder.calibrate is set
  /// (steering_calibration.hpp; modules at beta = 0), selects and locks `shape` (the switches of the shape
  /// are closed in the simulated body). Robot time 0 is the moment the lock is confirmed.
  SimRobot(htetro::Shape shape, const htetro::RobotParams<double>& params, const SimConfig& config,
           const Pose2& start);

  LinkStatus set_shape(htetro::Shape shape) override;
  LinkStatus send_twist(const htetro::BodyTwist<double>& twist) override;
  std::optional<PoseMeasurement> receive_pose() override;
  std::optional<ModuleTelemetry> receive_telemetry() override;
  double now() const override { return board_.time() - t0_; }
  /// Rejected when the firmware latched a fault or refused the twist
  /// (error() says which).
  LinkStatus wait_for(double seconds) override;
  LinkStatus move_hinge(uint8_t hinge, int16_t to_deg) override;
  /// The firmware's Stop: wheels to zero, closed loop left (no held twist).
  LinkStatus stop() override;
  std::string last_error() const override { return error_; }

  /// Ground truth, for logs and tests only (no tracker code reads it).
  const Plant& plant() const { return board_.devices().plant(); }
  const fw::Firmware& firmware() const { return firmware_; }
  /// The firmware's telemetry as the link would carry it (wheel counts positive forward).
  link::Telemetry link_telemetry() const;
  /// The firmware's command interface (calibration, parameters; tests).
  fw::Firmware& firmware() { return firmware_; }
  sim::SitlBoard& board() { return board_; }
  const std::string& error() const { return error_; }

 private:
  void physics_step();
  void on_tick();
  LinkStatus send_held_twist();

  SimConfig config_;
  htetro::RobotParams<double> params_;
  sim::SitlBoard board_;
  fw::Firmware firmware_;
  PoseSensor pose_sensor_;
  htetro::ShapeGeometry<double> geometry_;
  htetro::Shape geometry_shape_;
  htetro::BodyTwist<float> twist_{0.0f, 0.0f, 0.0f};
  double last_twist_sent_ = -1e9;
  double t0_ = 0.0;
  uint32_t last_tick_ = 0;
  std::optional<ModuleTelemetry> telemetry_;
  std::string error_;
};

}  // namespace htetro::host
