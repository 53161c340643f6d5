// The firmware's devices, coupled to the simulator's plant (host/plant.hpp):
// two RoboClaw packet-serial lines whose speed commands drive the plant's
// wheels and whose encoder counts come from the plant; four AMT20x steering
// encoders on SPI reading the plant's module angles through the sim's
// encoder model (sensors.hpp); limit switches that close when their hinge is
// within kSwitchToleranceDeg of the lattice angle they belong to
// (lock_points.hpp); magnets as the firmware sets them, each holding its
// hinge rigid only while energised with its switch closed (the plant's
// hinges are free otherwise: plant.hpp).
//
// Byte-level API, for a native firmware (htetro-fw-sim, through the hal
// adapters below) and for an instruction-set simulator (simavr) alike:
//   - UART: roboclaw_rx(line, byte) = a byte the firmware sent on line 0/1;
//     roboclaw_tx(line, &byte) = next byte the units answer (false: none);
//   - SPI: spi_select(cs) / spi_deselect(), spi_exchange(mosi) -> miso;
//   - GPIO: switches_closed() mask, set_magnets(mask);
//   - time: step(dt) advances the plant [s]; the caller paces it. The
//     RoboClaw lines keep the devices' time: a byte carries the time of the
//     last step (roboclaw_model.hpp: inter-byte packet timeout, serial
//     timeout, acceleration ramps).
// Configuration (counts per wheel revolution, motor inversion, lock table)
// is the firmware's own defaults (fw::FirmwareConfig); so is the wiring of
// the RoboClaw units (BusConfig line/address per module) unless
// wire_units() changes it. Only the wired units answer on a line.
#pragma once

#include <array>
#include <cstdint>
#include <deque>
#include <memory>
#include <vector>

#include "app/config.hpp"
#include "hal/digital_io.hpp"
#include "hal/spi_bus.hpp"
#include "htetro_sim/plant.hpp"
#include "htetro_sim/roboclaw_model.hpp"
#include "htetro_sim/sensors.hpp"
#include "htetro_sim/sim_config.hpp"

namespace htetro::sim {

class PlantDevices {
 public:
  PlantDevices(htetro::Shape shape, const htetro::RobotParams<double>& params, const host::SimConfig& config,
               const host::Pose2& start);

  // --- RoboClaw lines (0: Serial1, 1: Serial2) ---
  void roboclaw_rx(int line, uint8_t byte);
  bool roboclaw_tx(int line, uint8_t* byte);
  /// The line as a firmware ByteStream (native builds).
  fw::hal::ByteStream& roboclaw_stream(int line);

  // --- SPI, AMT20x on chip selects 0..3 ---
  void spi_select(uint8_t cs);
  void spi_deselect();
  uint8_t spi_exchange(uint8_t mosi);
  /// The SPI bus as a firmware SpiBus (native builds).
  fw::hal::SpiBus& spi_bus() { return spi_; }

  // --- GPIO ---
  uint8_t switches_closed() const;
  void set_magnets(uint8_t mask) { magnets_ = mask; }
  uint8_t magnets() const { return magnets_; }
  fw::hal::SwitchBank& switch_bank() { return switches_; }
  fw::hal::MagnetBank& magnet_bank() { return magnet_bank_; }

  /// Advances the plant by dt [s]: wheel commands from the units' speed
  /// setpoints (ramped, zero once a unit's serial timeout stopped it); then
  /// the lines' time moves on, and each unit's encoder counters advance by
  /// the wheels' turn and its measured speeds follow the wheel rates.
  void step(double dt);
  double time() const { return time_; }

  const host::Plant& plant() const { return plant_; }
  /// The shape the simulated robot was built in.
  htetro::Shape shape() const { return shape_; }
  /// A switch closes within this of its hinge's lattice angle [deg].
  static constexpr double kSwitchToleranceDeg = 1.0;
  /// Bit k: hinge k+1 is held (a magnet of its own energised, that magnet's
  /// switch closed), as the plant was last told.
  uint8_t held_hinges() const;
  /// Tells the plant which hinges are held and the latch angle each holding
  /// set pulls its hinge to.
  void update_latches();
  /// Largest |commanded wheel rate| any unit holds now [rad/s].
  double max_wheel_command() const;
  uint32_t drive_commands() const;

  /// The robot's wiring: module i's RoboClaw is unit wiring.address[i] on
  /// line wiring.line[i] (other fields unused). Replaces every unit (fresh
  /// state); no unit answers any other address. Default: the firmware's
  /// default BusConfig. A wiring that differs from the firmware's bus
  /// configuration is a miswired robot (tests).
  void wire_units(const fw::BusConfig& wiring);
  /// Module's RoboClaw unit as the line model holds it (tests, harnesses).
  RoboClawLine::Unit& roboclaw_unit(int module) { return unit(module); }

  // --- fault injection (tests, the simavr harness) ---
  /// The RoboClaw unit of `module` answers normally, stays silent, answers
  /// with bad CRCs, ... (the byte-level fake's failure modes).
  void set_roboclaw_failure(int module, RoboClawLine::Failure f);
  /// Switch k (0..6) reads open whatever the shape (true), or follows the
  /// shape again (false).
  void force_switch_open(int k, bool open);
  /// Hinge k+1 (k = 0..2) cannot turn (an obstacle blocks it), or turns again.
  void jam_hinge(int k, bool jammed);

 private:
  struct Spi final : fw::hal::SpiBus {
    explicit Spi(PlantDevices& d) : dev(d) {}
    void begin(uint8_t cs, fw::hal::SpiMode) override { dev.spi_select(cs); }
    uint8_t transfer(uint8_t out) override { return dev.spi_exchange(out); }
    void end(uint8_t) override { dev.spi_deselect(); }
    PlantDevices& dev;
  };
  struct Switches final : fw::hal::SwitchBank {
    explicit Switches(PlantDevices& d) : dev(d) {}
    uint8_t read_closed_mask() override { return dev.switches_closed(); }
    PlantDevices& dev;
  };
  struct Magnets final : fw::hal::MagnetBank {
    explicit Magnets(PlantDevices& d) : dev(d) {}
    void set_mask(uint8_t m) override { dev.set_magnets(m); }
    PlantDevices& dev;
  };
  RoboClawLine::Unit& unit(int module);
  double counts_per_wheel_rev() const { return fw_.motor.counts_per_wheel_rev(); }
  uint16_t encoder_counts(int module);

  htetro::Shape shape_;
  host::SimConfig config_;
  fw::FirmwareConfig fw_;
  host::Plant plant_;
  std::vector<host::SteeringEncoder> encoders_;
  RoboClawLine lines_[2];
  fw::BusConfig wiring_;
  /// Encoder position of each motor [counts, fractional], wheel 2i + side,
  /// in the unit's sense (motor inversion applied); the units' counters
  /// advance by its whole-count increments (counted_), so cmd 20 sticks.
  std::array<double, 8> enc_position_{};
  std::array<int64_t, 8> counted_{};
  Spi spi_{*this};
  Switches switches_{*this};
  Magnets magnet_bank_{*this};
  int selected_ = -1;
  std::deque<uint8_t> spi_reply_[4];
  uint8_t magnets_ = 0;
  uint8_t forced_open_ = 0;  ///< switches held open by force_switch_open()
  uint8_t jammed_ = 0;       ///< hinges blocked by jam_hinge()
  double time_ = 0.0;
};

}  // namespace htetro::sim
