#include "app/motor_bus.hpp"

namespace htetro {
namespace fw {

using roboclaw::Request;
using roboclaw::TxStatus;

Request* MotorBus::claim(uint8_t module, Kind kind) {
  const uint8_t line = cfg_.line[module] ? 1 : 0;
  return lines_[line]->claim(this, static_cast<uint8_t>((kind << 2) | (module & 3)),
                             is_offline(module) ? 1 : 0);
}

// An offline unit still gets its writes (zero speeds, failsafe), one try
// each; its reads are skipped until reset_offline().
bool MotorBus::request_read(uint8_t module, uint8_t cmd, uint8_t reply_len, Kind kind) {
  if (is_offline(module)) return true;
  Request* r = claim(module, kind);
  if (!r) return false;
  roboclaw::fill_read(r, cfg_.address[module], cmd, reply_len);
  return true;
}

bool MotorBus::send_write(uint8_t module, uint8_t cmd, const uint8_t* data, uint8_t n, Kind kind) {
  Request* r = claim(module, kind);
  if (!r) return false;
  roboclaw::fill_write(r, cfg_.address[module], cmd, data, n);
  return true;
}

bool MotorBus::send_speeds(uint8_t module, int32_t left, int32_t right) {
  int32_t m1 = inverted(module, 0) ? -left : left;
  int32_t m2 = inverted(module, 1) ? -right : right;
  if (is_offline(module)) m1 = m2 = 0;  // an offline unit is only ever told to stop
  Request* r = claim(module, kSpeeds);
  if (!r) return false;
  roboclaw::fill_drive_speeds(r, cfg_.address[module], m1, m2);
  return true;
}
bool MotorBus::send_serial_timeout(uint8_t module) {
  return send_write(module, roboclaw::kSetSerialTimeout, &cfg_.serial_timeout_tenths, 1, kTimeout);
}
bool MotorBus::request_encoders(uint8_t module) {
  return request_read(module, roboclaw::kReadEncoders, 8, kEncoders);
}
bool MotorBus::request_status(uint8_t module) {
  return request_read(module, roboclaw::kReadStatus, roboclaw::status_reply_len(cfg_.status_bytes), kStatus);
}
bool MotorBus::request_battery(uint8_t module) {
  return request_read(module, roboclaw::kReadBattery, 2, kBattery);
}

void MotorBus::poll() {
  // Most passes between ticks find both lines done: no clock read then.
  if (lines_[0]->quiescent() && lines_[1]->quiescent()) return;
  // One clock read for both lines' idle checks (the two lines run on the
  // board's one clock; a line that has work reads the clock again itself).
  const uint32_t now_us = lines_[0]->now_us();
  lines_[0]->poll_at(now_us);
  lines_[1]->poll_at(now_us);
}

bool MotorBus::idle() const {
  return lines_[0]->idle() && lines_[1]->idle();
}

uint8_t MotorBus::take_failed_modules() {
  const uint8_t f = failed_;
  failed_ = 0;
  return f;
}

uint16_t MotorBus::retries() const {
  return static_cast<uint16_t>(lines_[0]->retries() + lines_[1]->retries());
}
uint16_t MotorBus::refused() const {
  return static_cast<uint16_t>(lines_[0]->refused() + lines_[1]->refused());
}
uint16_t MotorBus::failures() const {
  return static_cast<uint16_t>(lines_[0]->failures() + lines_[1]->failures());
}

void MotorBus::on_reply(uint8_t tag, TxStatus st, const uint8_t* data, uint8_t n) {
  const uint8_t module = tag & 3;
  const uint8_t kind = static_cast<uint8_t>(tag >> 2);
  const uint8_t bit = static_cast<uint8_t>(1u << module);
  if (st != TxStatus::Ok) {
    failed_ |= bit;
    offline_ |= bit;
    last_failure_[module] = st;
    lines_[cfg_.line[module] ? 1 : 0]->cancel_address(cfg_.address[module]);
    return;
  }
  switch (kind) {
    case kEncoders:
      if (n == 8) {
        enc_[module][0] = roboclaw::be_s32(data);
        enc_[module][1] = roboclaw::be_s32(data + 4);
      }
      break;
    case kStatus:
      status_[module] = n == 4 ? roboclaw::be_u32(data) : (n == 2 ? roboclaw::be_u16(data) : 0);
      if (status_[module] != 0) {
        driver_error_ |= bit;
      } else {
        driver_error_ &= static_cast<uint8_t>(~bit);
      }
      break;
    case kBattery:
      if (n == 2) battery_[module] = roboclaw::be_u16(data);
      break;
    default:
      break;
  }
}

}  // namespace fw
}  // namespace htetro
