// In-process host end over the simulated USART0, for the bench and the
// tests: FirmwareLink speaks the shared protocol (common/include/htetro/link:
// encode_message_frame, FrameDecoder, parse_reply) byte by byte into AvrSim;
// LinkRobot puts the tracker's RobotInterface on top of it.
//
// Thin adapter (docs/avr_sim.md): the project's LinkClient/SerialRobot
// (issue 5) speak to a serial port; this one shares the protocol code but
// not a port, so the bench runs without a pseudo-terminal or real time.
// The pose comes from the plant through the host's LIDAR/SLAM model
// (PoseSensor), as on the paper's robot.
#pragma once

#include <cstdint>
#include <map>
#include <optional>

#include "avr_sim.hpp"
#include "htetro/link/link.hpp"
#include "htetro_host/robot_interface.hpp"
#include "htetro_host/sensors.hpp"

namespace htetro::avrsim {

class FirmwareLink {
 public:
  explicit FirmwareLink(AvrSim& sim);

  template <typename M>
  uint16_t send(M m) {
    m.seq = ++seq_;
    uint8_t buf[htetro::link::kMaxWireFrame];
    const size_t n = htetro::link::encode_message_frame(m, buf, sizeof buf);
    if (enabled_) sim_.host_write(buf, n);
    return m.seq;
  }
  /// Runs the simulation until the command `seq` is answered (Ack, Nack,
  /// ParamValue, HelloReply) or `timeout` [s]. True on Ack/HelloReply Ok/ParamValue.
  bool wait_answer(uint16_t seq, double timeout, htetro::link::Error* nack = nullptr);
  /// Hello, then ConfirmShape(shape) and waits until the telemetry reports
  /// the lock engaged. Message in *why on failure.
  bool connect(htetro::Shape shape, std::string* why);
  /// Runs the simulation until a telemetry frame newer than now arrives.
  bool wait_telemetry(double timeout);

  const std::optional<htetro::link::Telemetry>& telemetry() const { return telemetry_; }
  uint64_t telemetry_count() const { return telemetry_count_; }
  double telemetry_time() const { return telemetry_time_; }  ///< sim time the last one arrived [s]
  /// Cuts the link (nothing more is sent) or restores it.
  void set_enabled(bool on) { enabled_ = on; }
  AvrSim& sim() { return sim_; }

 private:
  void on_byte(uint8_t b);
  AvrSim& sim_;
  htetro::link::FrameDecoder rx_;
  uint16_t seq_ = 100;
  bool enabled_ = true;
  std::optional<htetro::link::Telemetry> telemetry_;
  uint64_t telemetry_count_ = 0;
  double telemetry_time_ = 0.0;
  std::map<uint16_t, htetro::link::Reply> answers_;
};

class LinkRobot final : public htetro::host::RobotInterface {
 public:
  LinkRobot(FirmwareLink& link, const htetro::host::PoseSensorConfig& pose, uint64_t seed);

  htetro::host::LinkStatus set_shape(htetro::Shape shape) override;
  htetro::host::LinkStatus send_twist(const htetro::BodyTwist<double>& twist) override;
  std::optional<htetro::host::PoseMeasurement> receive_pose() override;
  std::optional<htetro::host::ModuleTelemetry> receive_telemetry() override;
  double now() const override;
  htetro::host::LinkStatus wait_for(double seconds) override;

 private:
  FirmwareLink& link_;
  htetro::host::PoseSensor pose_;
  double t0_;
  htetro::BodyTwist<double> twist_{0.0, 0.0, 0.0};
  double last_sent_ = -1.0;
  uint64_t seen_telemetry_ = 0;
};

}  // namespace htetro::avrsim
