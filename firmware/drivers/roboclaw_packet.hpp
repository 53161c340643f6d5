// RoboClaw packet serial: building requests and checking replies
// (docs/hardware.md, "RoboClaw packet serial"). Pure functions, no I/O.
//
// Write: [address, command, data..., crc_hi, crc_lo], answered by one 0xFF.
// Read:  [address, command]; reply [data..., crc_hi, crc_lo], the CRC
//        (XMODEM) covering address, command and the reply data.
// All multi-byte values are big-endian.
#pragma once

#include <stdint.h>

namespace htetro {
namespace fw {
namespace roboclaw {

enum Command : uint8_t {
  kSetSerialTimeout = 14,
  kReadEncoderM1 = 16,
  kReadEncoderM2 = 17,
  kReadSpeedM1 = 18,
  kReadSpeedM2 = 19,
  kResetEncoders = 20,
  kReadVersion = 21,
  kReadBattery = 24,
  kSetVelocityPidM1 = 28,
  kSetVelocityPidM2 = 29,
  kDriveSpeedM1 = 35,
  kDriveSpeedM2 = 36,
  kDriveSpeeds = 37,
  kDriveAccelSpeedM1 = 38,
  kDriveAccelSpeedM2 = 39,
  kDriveAccelSpeeds = 40,
  kReadEncoders = 78,
  kReadSpeeds = 79,
  kReadStatus = 90,
};

constexpr uint8_t kAck = 0xFF;
constexpr uint8_t kMaxRequest = 20;    ///< cmd 28/29: 2 + 16 + 2
constexpr uint8_t kMaxReplyData = 48;  ///< cmd 21 text
constexpr uint8_t kMaxReply = kMaxReplyData + 2;

enum class ReplyKind : uint8_t {
  Ack = 0,    ///< a write: one 0xFF
  Fixed = 1,  ///< a read: reply_len data bytes then CRC
  Text = 2,   ///< cmd 21: text ending LF NUL (at most 48 bytes) then CRC
};

struct Request {
  uint8_t bytes[kMaxRequest];
  uint8_t length;  ///< bytes to send
  ReplyKind kind;
  uint8_t reply_len;  ///< Fixed: data bytes expected (CRC excluded)
};

// --- requests ------------------------------------------------------------
/// A write with data[0..n) and its CRC.
Request make_write(uint8_t address, uint8_t command, const uint8_t* data, uint8_t n);
/// A read of reply_len data bytes (ReplyKind::Fixed).
Request make_read(uint8_t address, uint8_t command, uint8_t reply_len);

// In-place builders (the tick's path: the request is written straight into
// a queue slot, Engine::claim(), no temporary and no copy). Each leaves *r
// exactly as the by-value builder of the same name returns it.
/// make_write into *r.
void fill_write(Request* r, uint8_t address, uint8_t command, const uint8_t* data, uint8_t n);
/// make_read into *r.
void fill_read(Request* r, uint8_t address, uint8_t command, uint8_t reply_len);
/// drive_speeds (cmd 37) into *r.
void fill_drive_speeds(Request* r, uint8_t address, int32_t m1_qpps, int32_t m2_qpps);

Request set_serial_timeout(uint8_t address, uint8_t tenths_of_second);                          // 14
Request drive_speed_m1(uint8_t address, int32_t qpps);                                          // 35
Request drive_speed_m2(uint8_t address, int32_t qpps);                                          // 36
Request drive_speeds(uint8_t address, int32_t m1_qpps, int32_t m2_qpps);                        // 37
Request drive_accel_speed_m1(uint8_t address, uint32_t accel, int32_t qpps);                    // 38
Request drive_accel_speed_m2(uint8_t address, uint32_t accel, int32_t qpps);                    // 39
Request drive_accel_speeds(uint8_t address, uint32_t accel, int32_t m1_qpps, int32_t m2_qpps);  // 40
Request reset_encoders(uint8_t address);                                                        // 20
/// cmd 28/29: gains are x65536 fixed point; note the D, P, I, QPPS order.
Request set_velocity_pid(uint8_t address, uint8_t motor, uint32_t d, uint32_t p, uint32_t i, uint32_t qpps);
Request read_encoder(uint8_t address, uint8_t motor);  // 16/17: s32 + status
Request read_speed(uint8_t address, uint8_t motor);    // 18/19: s32 + status
Request read_encoders(uint8_t address);                // 78: s32, s32
Request read_speeds(uint8_t address);                  // 79: s32, s32
Request read_battery(uint8_t address);                 // 24: u16 [0.1 V]
Request read_version(uint8_t address);                 // 21: text
/// cmd 90: status_bytes is 2 (older firmware) or 4 (newer).
Request read_status(uint8_t address, uint8_t status_bytes);
/// cmd 90's reply data bytes for a status_bytes setting: 2, else 4.
inline uint8_t status_reply_len(uint8_t status_bytes) {
  return status_bytes == 2 ? 2 : 4;
}

// --- replies -------------------------------------------------------------
/// True when the last two bytes of reply[0..n) are the XMODEM CRC of the
/// request's address and command followed by reply[0..n-2).
bool reply_crc_ok(const Request& req, const uint8_t* reply, uint8_t n);

int32_t be_s32(const uint8_t* p);
uint32_t be_u32(const uint8_t* p);
uint16_t be_u16(const uint8_t* p);
inline void put_be32(uint8_t* p, uint32_t v) {
  p[0] = static_cast<uint8_t>(v >> 24);
  p[1] = static_cast<uint8_t>(v >> 16);
  p[2] = static_cast<uint8_t>(v >> 8);
  p[3] = static_cast<uint8_t>(v);
}

struct EncoderReading {
  int32_t count;
  uint8_t status;  ///< bit0 underflow, bit1 direction, bit2 overflow
};

}  // namespace roboclaw
}  // namespace fw
}  // namespace htetro
