// The simulated RoboClaw line: a firmware ByteStream that behaves like the
// RoboClaw units wired to one serial line in packet-serial multi-unit mode
// (docs/hardware.md, "RoboClaw packet serial"). It parses what the firmware
// writes and queues replies at once (ACK for valid writes, data + CRC for
// reads, nothing for bad packets).
//
// Only the units added with add_unit() exist: a packet to any other address
// is framed (so the line stays in step) and answered by nobody.
//
// The line keeps time (set_time, seconds, monotonic; the plant coupling sets
// it every step, bytes written in between carry the latest time):
//   - a partly received packet is dropped when more than kPacketTimeout
//     passes between two of its bytes;
//   - a packet the units cannot frame (an unknown command, a first byte that
//     is no address) is dropped with every byte that follows until the line
//     has been quiet for kPacketTimeout;
//   - each unit ramps its speed setpoint toward the commanded speed at the
//     acceleration of cmd 38/39/40 (cmd 35/36/37: at once);
//   - each unit's serial timeout (cmd 14) stops its motors when no valid
//     packet addressed to it arrived within the timeout.
//
// Per-unit state (speeds, encoder counts, status, battery) and failure modes
// (silent, bad CRC, short reply, garbage) are set by the plant coupling
// (plant_devices.hpp) and by tests. One model, used by the in-process
// simulator, htetro-fw-sim, the simavr harness and the firmware tests.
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
  /// Longest gap between two bytes of one packet [s]; also the quiet time
  /// after which a unit frames packets again after an unframeable one.
  static constexpr double kPacketTimeout = 0.010;
  static constexpr uint8_t kFirstAddress = 0x80;
  static constexpr uint8_t kLastAddress = 0x87;

  enum class Failure : uint8_t { None, Silent, BadCrc, Short, Garbage };

  /// Encoder status bits (cmd 16/17).
  static constexpr uint8_t kEncUnderflow = 0x01;
  static constexpr uint8_t kEncBackward = 0x02;
  static constexpr uint8_t kEncOverflow = 0x04;

  struct Unit {
    // --- what the unit was told (valid packets addressed to it) ---
    int32_t speed_m1 =
        0;  ///< commanded speed (cmd 35-40) [QPPS]; 0 once the serial timeout stopped the motors
    int32_t speed_m2 = 0;
    uint32_t accel_m1 = 0;  ///< ramp toward speed_m1 [QPPS/s] (cmd 38/40); 0: no ramp (cmd 35/37)
    uint32_t accel_m2 = 0;
    double setpoint_m1 = 0.0;  ///< speed the unit's velocity loop holds now [QPPS]
    double setpoint_m2 = 0.0;
    uint32_t drive_commands = 0;    ///< valid cmd 37 packets received
    uint32_t packets = 0;           ///< valid packets addressed to this unit (writes and reads)
    int serial_timeout = -1;        ///< last cmd 14 value [x 100 ms]; -1 never set, 0 disabled
    double last_packet_time = 0.0;  ///< line time of the last valid packet to this unit [s]
    uint32_t serial_timeouts = 0;   ///< times the serial timeout stopped the motors

    // --- what the unit measures (the plant coupling or tests set these) ---
    int32_t enc_m1 = 0;  ///< 32-bit encoder counter (cmd 16/17/78; cmd 20 zeroes it)
    int32_t enc_m2 = 0;
    uint8_t enc_status_m1 = 0;  ///< kEnc* bits; under/overflow clear once read (cmd 16/17)
    uint8_t enc_status_m2 = 0;
    int32_t measured_m1 = 0;  ///< speed the encoder measures [QPPS] (cmd 18/19/79)
    int32_t measured_m2 = 0;
    uint32_t status = 0;  ///< cmd 90 flags
    uint16_t battery_dv = 120;
    Failure failure = Failure::None;  ///< how the unit answers (it always listens)

    /// Moves motor 1 or 2's encoder counter by delta counts: the counter
    /// wraps as a 32-bit register (underflow below 0, overflow past
    /// 0xFFFFFFFF, as unsigned), a non-zero delta sets the direction bit.
    void count(uint8_t motor, int64_t delta);
  };

  // --- fw::hal::ByteStream (the firmware's end of the line) ---
  uint8_t write(const uint8_t* data, uint8_t n) override;
  uint8_t tx_free() const override { return tx_capacity; }
  uint8_t available() const override { return static_cast<uint8_t>(rx.size() > 255 ? 255 : rx.size()); }
  int16_t read() override;

  /// Adds a unit at address (0x80..0x87; else std::invalid_argument) and
  /// returns it; an existing unit is returned as it is.
  Unit& add_unit(uint8_t address);
  /// Removes every unit (the line then answers nothing).
  void remove_units() { units_.clear(); }
  bool has_unit(uint8_t address) const { return units_.count(address) != 0; }
  /// The unit at address; std::out_of_range when there is none.
  Unit& unit(uint8_t address) { return units_.at(address); }
  const Unit& unit(uint8_t address) const { return units_.at(address); }

  /// Moves the line's clock to t [s] (earlier times are ignored): ramps the
  /// units' setpoints and applies their serial timeouts.
  void set_time(double t);
  double time() const { return now_; }

  uint32_t bad_packets = 0;      ///< bad CRCs and unframeable packets
  uint32_t dropped_partial = 0;  ///< partial packets dropped after an inter-byte gap

  std::vector<uint8_t> tx;   ///< every byte the firmware wrote (callers may clear it)
  std::deque<uint8_t> rx;    ///< bytes the units answered, not yet read
  uint8_t tx_capacity = 64;  ///< write() accepts at most this many per call

 private:
  void on_byte(uint8_t b);
  void on_read(Unit& u, uint8_t cmd);
  void on_write(Unit& u, uint8_t cmd, const uint8_t* d);
  void reply_data(const std::vector<uint8_t>& data, const Unit& u);
  void ack(const Unit& u);
  std::map<uint8_t, Unit> units_;
  std::vector<uint8_t> packet_;
  double now_ = 0.0;
  double last_byte_time_ = -1.0;  ///< < 0: no byte yet
  bool discarding_ = false;       ///< ignoring bytes until kPacketTimeout of quiet
};

}  // namespace sim
}  // namespace htetro
