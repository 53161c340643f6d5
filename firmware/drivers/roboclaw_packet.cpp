#include "drivers/roboclaw_packet.hpp"

#include "drivers/crc16.hpp"

namespace htetro {
namespace fw {
namespace roboclaw {

uint32_t be_u32(const uint8_t* p) {
  return (static_cast<uint32_t>(p[0]) << 24) | (static_cast<uint32_t>(p[1]) << 16) |
         (static_cast<uint32_t>(p[2]) << 8) | static_cast<uint32_t>(p[3]);
}

int32_t be_s32(const uint8_t* p) {
  return static_cast<int32_t>(be_u32(p));
}

uint16_t be_u16(const uint8_t* p) {
  return static_cast<uint16_t>((p[0] << 8) | p[1]);
}

namespace {
/// Appends the CRC of r->bytes[0..n) and makes *r a write of n + 2 bytes.
void seal_write(Request* r, uint8_t n) {
  const uint16_t crc = crc16_xmodem(r->bytes, n);
  r->bytes[n] = static_cast<uint8_t>(crc >> 8);
  r->bytes[n + 1] = static_cast<uint8_t>(crc);
  r->length = static_cast<uint8_t>(n + 2);
  r->kind = ReplyKind::Ack;
  r->reply_len = 0;
}
}  // namespace

void fill_write(Request* r, uint8_t address, uint8_t command, const uint8_t* data, uint8_t n) {
  r->bytes[0] = address;
  r->bytes[1] = command;
  if (n > kMaxRequest - 4) n = kMaxRequest - 4;
  for (uint8_t i = 0; i < n; ++i) r->bytes[2 + i] = data[i];
  seal_write(r, static_cast<uint8_t>(2 + n));
}

void fill_read(Request* r, uint8_t address, uint8_t command, uint8_t reply_len) {
  r->bytes[0] = address;
  r->bytes[1] = command;
  r->length = 2;
  r->kind = ReplyKind::Fixed;
  r->reply_len = reply_len;
}

void fill_drive_speeds(Request* r, uint8_t address, int32_t m1_qpps, int32_t m2_qpps) {
  r->bytes[0] = address;
  r->bytes[1] = kDriveSpeeds;
  put_be32(r->bytes + 2, static_cast<uint32_t>(m1_qpps));
  put_be32(r->bytes + 6, static_cast<uint32_t>(m2_qpps));
  seal_write(r, 10);
}

Request make_write(uint8_t address, uint8_t command, const uint8_t* data, uint8_t n) {
  Request r;
  fill_write(&r, address, command, data, n);
  return r;
}

Request make_read(uint8_t address, uint8_t command, uint8_t reply_len) {
  Request r;
  fill_read(&r, address, command, reply_len);
  return r;
}

Request set_serial_timeout(uint8_t address, uint8_t tenths_of_second) {
  return make_write(address, kSetSerialTimeout, &tenths_of_second, 1);
}

static Request drive_one(uint8_t address, uint8_t command, int32_t qpps) {
  uint8_t d[4];
  put_be32(d, static_cast<uint32_t>(qpps));
  return make_write(address, command, d, 4);
}

Request drive_speed_m1(uint8_t address, int32_t qpps) {
  return drive_one(address, kDriveSpeedM1, qpps);
}
Request drive_speed_m2(uint8_t address, int32_t qpps) {
  return drive_one(address, kDriveSpeedM2, qpps);
}

Request drive_speeds(uint8_t address, int32_t m1_qpps, int32_t m2_qpps) {
  Request r;
  fill_drive_speeds(&r, address, m1_qpps, m2_qpps);
  return r;
}

static Request drive_accel_one(uint8_t address, uint8_t command, uint32_t accel, int32_t qpps) {
  uint8_t d[8];
  put_be32(d, accel);
  put_be32(d + 4, static_cast<uint32_t>(qpps));
  return make_write(address, command, d, 8);
}

Request drive_accel_speed_m1(uint8_t address, uint32_t accel, int32_t qpps) {
  return drive_accel_one(address, kDriveAccelSpeedM1, accel, qpps);
}
Request drive_accel_speed_m2(uint8_t address, uint32_t accel, int32_t qpps) {
  return drive_accel_one(address, kDriveAccelSpeedM2, accel, qpps);
}

Request drive_accel_speeds(uint8_t address, uint32_t accel, int32_t m1_qpps, int32_t m2_qpps) {
  uint8_t d[12];
  put_be32(d, accel);
  put_be32(d + 4, static_cast<uint32_t>(m1_qpps));
  put_be32(d + 8, static_cast<uint32_t>(m2_qpps));
  return make_write(address, kDriveAccelSpeeds, d, 12);
}

Request reset_encoders(uint8_t address) {
  return make_write(address, kResetEncoders, nullptr, 0);
}

Request set_velocity_pid(uint8_t address, uint8_t motor, uint32_t d, uint32_t p, uint32_t i, uint32_t qpps) {
  uint8_t b[16];
  put_be32(b, d);
  put_be32(b + 4, p);
  put_be32(b + 8, i);
  put_be32(b + 12, qpps);
  return make_write(address, motor == 2 ? kSetVelocityPidM2 : kSetVelocityPidM1, b, 16);
}

Request read_encoder(uint8_t address, uint8_t motor) {
  return make_read(address, motor == 2 ? kReadEncoderM2 : kReadEncoderM1, 5);
}
Request read_speed(uint8_t address, uint8_t motor) {
  return make_read(address, motor == 2 ? kReadSpeedM2 : kReadSpeedM1, 5);
}
Request read_encoders(uint8_t address) {
  return make_read(address, kReadEncoders, 8);
}
Request read_speeds(uint8_t address) {
  return make_read(address, kReadSpeeds, 8);
}
Request read_battery(uint8_t address) {
  return make_read(address, kReadBattery, 2);
}

Request read_version(uint8_t address) {
  Request r = make_read(address, kReadVersion, 0);
  r.kind = ReplyKind::Text;
  return r;
}

Request read_status(uint8_t address, uint8_t status_bytes) {
  return make_read(address, kReadStatus, status_reply_len(status_bytes));
}

bool reply_crc_ok(const Request& req, const uint8_t* reply, uint8_t n) {
  if (n < 2) return false;
  uint16_t crc = crc16_update(kCrcXmodemInit, req.bytes, 2);
  crc = crc16_update(crc, reply, static_cast<uint16_t>(n - 2));
  return reply[n - 2] == static_cast<uint8_t>(crc >> 8) && reply[n - 1] == static_cast<uint8_t>(crc);
}

}  // namespace roboclaw
}  // namespace fw
}  // namespace htetro
