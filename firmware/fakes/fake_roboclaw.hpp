// A fake RoboClaw line: a ByteStream that behaves like up to eight units in
// packet-serial multi-unit mode. It parses what the firmware writes and
// queues replies at once (ACK for valid writes, data + CRC for reads, nothing
// for bad packets). Test-side setters give each unit encoder counts, status
// flags and battery, and failure modes (silent, bad CRC, short reply,
// garbage).
#pragma once

#include <stdint.h>

#include <map>
#include <vector>

#include "fakes/fake_hal.hpp"

namespace htetro {
namespace fw {
namespace fake {

class RoboClawLine : public ByteStream {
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

  Unit& unit(uint8_t address) { return units_[address]; }
  uint32_t bad_packets = 0;

 protected:
  void on_tx_byte(uint8_t b) override;

 private:
  void reply_data(const std::vector<uint8_t>& data, Unit& u);
  void ack(Unit& u);
  std::map<uint8_t, Unit> units_;
  std::vector<uint8_t> packet_;
};

}  // namespace fake
}  // namespace fw
}  // namespace htetro
