// The simulated RoboClaw line: a firmware ByteStream that behaves like up to
// eight units in packet-serial multi-unit mode (docs/hardware.md). It parses
// what the firmware writes and queues replies at once (ACK for valid writes,
// data + CRC for reads, nothing for bad packets). Per-unit state (speeds,
// encoder counts, status, battery) and failure modes (silent, bad CRC, short
// reply, garbage) are set by the plant coupling (plant_devices.hpp) and by
// tests. One model, used by the in-process simulator, htetro-fw-sim, the
// simavr harness and the firmware tests.
#pragma once

#include <stdint.h>

#include <deque>
#include <map>
#include <vector>

#include "hal/byte_stream.hpp"

namespace htetro {
namespace sim {

class RoboClawLine : public fw::hal::ByteStream {
 public:
  enum class Failure : uint8_t { None, Silent, BadCrc, Short, Garbage };
  struct Unit {
    int32_t speed_m1 = 0;  ///< last cmd 35/37 speed [QPPS]
    int32_t speed_m2 = 0;
    uint32_t drive_commands = 0;  ///< valid cmd 37 packets received
    int serial_timeout = -1;      ///< last cmd 14 value
    int32_t enc_m1 = 0;
    int32_t enc_m2 = 0;
    uint32_t status = 0;
    uint16_t battery_dv = 120;
    Failure failure = Failure::None;
  };

  // --- fw::hal::ByteStream (the firmware's end of the line) ---
  uint8_t write(const uint8_t* data, uint8_t n) override;
  uint8_t tx_free() const override { return tx_capacity; }
  uint8_t available() const override { return static_cast<uint8_t>(rx.size() > 255 ? 255 : rx.size()); }
  int16_t read() override;

  Unit& unit(uint8_t address) { return units_[address]; }
  uint32_t bad_packets = 0;

  std::vector<uint8_t> tx;   ///< every byte the firmware wrote (callers may clear it)
  std::deque<uint8_t> rx;    ///< bytes the units answered, not yet read
  uint8_t tx_capacity = 64;  ///< write() accepts at most this many per call

 private:
  void on_byte(uint8_t b);
  void reply_data(const std::vector<uint8_t>& data, Unit& u);
  void ack(Unit& u);
  std::map<uint8_t, Unit> units_;
  std::vector<uint8_t> packet_;
};

}  // namespace sim
}  // namespace htetro
