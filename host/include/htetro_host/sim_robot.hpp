// The simulated hTetro behind RobotInterface: the plant, its sensors and the
// firmware-side loop. The firmware-side loop is the core's
// htetro::ModuleController<float>, the very code (and scalar type) the AVR
// runs, ticked at firmware_rate_hz from the measured steering angles.
#pragma once

#include <array>
#include <vector>

#include "htetro_host/plant.hpp"
#include "htetro_host/robot_interface.hpp"
#include "htetro_host/sensors.hpp"
#include "htetro_host/sim_config.hpp"

namespace htetro::host {

class SimRobot final : public RobotInterface {
 public:
  SimRobot(htetro::Shape shape, const htetro::RobotParams<double>& params, const SimConfig& config,
           const Pose2& start);

  LinkStatus set_shape(htetro::Shape shape) override;
  LinkStatus send_twist(const htetro::BodyTwist<double>& twist) override;
  std::optional<PoseMeasurement> receive_pose() override;
  std::optional<ModuleTelemetry> receive_telemetry() override;
  double now() const override { return static_cast<double>(step_) * config_.physics_dt; }
  LinkStatus wait_for(double seconds) override;

  /// Ground truth, for logs and tests only (no tracker code reads it).
  const Plant& plant() const { return plant_; }
  /// Last firmware output (true module-controller internals).
  const htetro::ModuleCommand<float>& last_command() const { return last_; }

 private:
  void firmware_tick();

  SimConfig config_;
  Plant plant_;
  std::vector<SteeringEncoder> encoders_;
  PoseSensor pose_sensor_;
  htetro::ModuleController<float> controller_;
  htetro::BodyTwist<float> command_{0.0f, 0.0f, 0.0f};
  htetro::ModuleCommand<float> last_{};
  std::optional<ModuleTelemetry> telemetry_;
  long step_ = 0;
  long firmware_period_steps_ = 20;
};

}  // namespace htetro::host
