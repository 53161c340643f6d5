#include "htetro_sim/roboclaw_model.hpp"

#include <cmath>
#include <cstddef>
#include <stdexcept>

#include "drivers/crc16.hpp"
#include "drivers/roboclaw_packet.hpp"

namespace htetro {
namespace sim {

using fw::crc16_update;
using fw::crc16_xmodem;
using fw::kCrcXmodemInit;
namespace roboclaw = fw::roboclaw;

namespace {

/// Data bytes of a write command (CRC excluded); -1: not a write this model knows.
int write_data_len(uint8_t cmd) {
  switch (cmd) {
    case 14:
      return 1;
    case 20:
      return 0;
    case 35:
    case 36:
      return 4;
    case 37:
    case 38:
    case 39:
      return 8;
    case 40:
      return 12;
    case 28:
    case 29:
      return 16;
    default:
      return -1;
  }
}

bool is_read(uint8_t cmd) {
  return cmd == 16 || cmd == 17 || cmd == 18 || cmd == 19 || cmd == 21 || cmd == 24 || cmd == 78 ||
         cmd == 79 || cmd == 90;
}

bool is_address(uint8_t b) {
  return b >= RoboClawLine::kFirstAddress && b <= RoboClawLine::kLastAddress;
}

void put32(std::vector<uint8_t>& v, uint32_t x) {
  v.push_back(static_cast<uint8_t>(x >> 24));
  v.push_back(static_cast<uint8_t>(x >> 16));
  v.push_back(static_cast<uint8_t>(x >> 8));
  v.push_back(static_cast<uint8_t>(x));
}

/// Moves setpoint toward target by at most accel * dt (accel 0: at once).
double ramp(double setpoint, int32_t target, uint32_t accel, double dt) {
  if (accel == 0) return target;
  const double step = static_cast<double>(accel) * dt;
  const double err = target - setpoint;
  if (std::fabs(err) <= step) return target;
  return setpoint + (err > 0 ? step : -step);
}

}  // namespace

void RoboClawLine::Unit::count(uint8_t motor, int64_t delta) {
  int32_t& enc = motor == 2 ? enc_m2 : enc_m1;
  uint8_t& st = motor == 2 ? enc_status_m2 : enc_status_m1;
  const int64_t raw = static_cast<int64_t>(static_cast<uint32_t>(enc)) + delta;  // the register as unsigned
  if (raw < 0) st |= kEncUnderflow;
  if (raw > static_cast<int64_t>(UINT32_MAX)) st |= kEncOverflow;
  enc = static_cast<int32_t>(static_cast<uint32_t>(static_cast<uint64_t>(raw)));
  if (delta > 0) st = static_cast<uint8_t>(st & ~kEncBackward);
  if (delta < 0) st |= kEncBackward;
}

RoboClawLine::Unit& RoboClawLine::add_unit(uint8_t address) {
  if (!is_address(address)) throw std::invalid_argument("RoboClaw address outside 0x80..0x87");
  Unit& u = units_[address];
  return u;
}

void RoboClawLine::set_time(double t) {
  if (t <= now_) return;
  const double dt = t - now_;
  now_ = t;
  for (auto& entry : units_) {
    Unit& u = entry.second;
    if (u.serial_timeout > 0 && now_ - u.last_packet_time > 0.1 * u.serial_timeout) {
      if (u.speed_m1 != 0 || u.speed_m2 != 0 || u.setpoint_m1 != 0.0 || u.setpoint_m2 != 0.0)
        ++u.serial_timeouts;
      u.speed_m1 = u.speed_m2 = 0;
      u.accel_m1 = u.accel_m2 = 0;
      u.setpoint_m1 = u.setpoint_m2 = 0.0;
      continue;
    }
    u.setpoint_m1 = ramp(u.setpoint_m1, u.speed_m1, u.accel_m1, dt);
    u.setpoint_m2 = ramp(u.setpoint_m2, u.speed_m2, u.accel_m2, dt);
  }
}

void RoboClawLine::ack(const Unit& u) {
  switch (u.failure) {
    case Failure::None:
      rx.push_back(0xFF);
      break;
    case Failure::Garbage:
      rx.push_back(0x5A);
      break;
    default:
      break;  // silent / short / bad CRC: a write just gets nothing
  }
}

void RoboClawLine::reply_data(const std::vector<uint8_t>& data, const Unit& u) {
  std::vector<uint8_t> r = data;
  uint16_t crc = crc16_update(kCrcXmodemInit, packet_.data(), 2);
  crc = crc16_update(crc, r.data(), static_cast<uint16_t>(r.size()));
  r.push_back(static_cast<uint8_t>(crc >> 8));
  r.push_back(static_cast<uint8_t>(crc));
  switch (u.failure) {
    case Failure::None:
      break;
    case Failure::Silent:
      return;
    case Failure::BadCrc:
      r.back() ^= 0x01;
      break;
    case Failure::Short:
      r.resize(r.size() / 2);
      break;
    case Failure::Garbage:
      for (uint8_t& b : r) b = static_cast<uint8_t>(b ^ 0xA5);
      break;
  }
  rx.insert(rx.end(), r.begin(), r.end());
}

uint8_t RoboClawLine::write(const uint8_t* data, uint8_t n) {
  const uint8_t k = n < tx_capacity ? n : tx_capacity;
  for (uint8_t i = 0; i < k; ++i) {
    tx.push_back(data[i]);
    on_byte(data[i]);
  }
  return k;
}

int16_t RoboClawLine::read() {
  if (rx.empty()) return -1;
  const uint8_t b = rx.front();
  rx.pop_front();
  return b;
}

void RoboClawLine::on_read(Unit& u, uint8_t cmd) {
  std::vector<uint8_t> d;
  switch (cmd) {
    case 16:
    case 17: {
      uint8_t& st = cmd == 16 ? u.enc_status_m1 : u.enc_status_m2;
      put32(d, static_cast<uint32_t>(cmd == 16 ? u.enc_m1 : u.enc_m2));
      d.push_back(st);
      st = static_cast<uint8_t>(st & kEncBackward);  // under/overflow clear after reading
      break;
    }
    case 18:
    case 19: {
      const int32_t s = cmd == 18 ? u.measured_m1 : u.measured_m2;
      put32(d, static_cast<uint32_t>(s));
      d.push_back(static_cast<uint8_t>(s < 0 ? 1 : 0));  // direction: 0 forward, 1 backward
      break;
    }
    case 21:
      for (const char* s = "USB Roboclaw 2x7a v4.1.34\n"; *s; ++s) d.push_back(static_cast<uint8_t>(*s));
      d.push_back(0);
      break;
    case 24:
      d.push_back(static_cast<uint8_t>(u.battery_dv >> 8));
      d.push_back(static_cast<uint8_t>(u.battery_dv));
      break;
    case 78:
      put32(d, static_cast<uint32_t>(u.enc_m1));
      put32(d, static_cast<uint32_t>(u.enc_m2));
      break;
    case 79:
      put32(d, static_cast<uint32_t>(u.measured_m1));
      put32(d, static_cast<uint32_t>(u.measured_m2));
      break;
    case 90:
      put32(d, u.status);
      break;
    default:
      break;
  }
  reply_data(d, u);
}

void RoboClawLine::on_write(Unit& u, uint8_t cmd, const uint8_t* d) {
  switch (cmd) {
    case 14:
      u.serial_timeout = d[0];
      break;
    case 20:
      u.enc_m1 = u.enc_m2 = 0;
      u.enc_status_m1 = static_cast<uint8_t>(u.enc_status_m1 & kEncBackward);
      u.enc_status_m2 = static_cast<uint8_t>(u.enc_status_m2 & kEncBackward);
      break;
    case 35:
      u.speed_m1 = roboclaw::be_s32(d);
      u.accel_m1 = 0;
      u.setpoint_m1 = u.speed_m1;
      break;
    case 36:
      u.speed_m2 = roboclaw::be_s32(d);
      u.accel_m2 = 0;
      u.setpoint_m2 = u.speed_m2;
      break;
    case 37:
      u.speed_m1 = roboclaw::be_s32(d);
      u.speed_m2 = roboclaw::be_s32(d + 4);
      u.accel_m1 = u.accel_m2 = 0;
      u.setpoint_m1 = u.speed_m1;
      u.setpoint_m2 = u.speed_m2;
      ++u.drive_commands;
      break;
    case 38:
      u.accel_m1 = roboclaw::be_u32(d);
      u.speed_m1 = roboclaw::be_s32(d + 4);
      break;
    case 39:
      u.accel_m2 = roboclaw::be_u32(d);
      u.speed_m2 = roboclaw::be_s32(d + 4);
      break;
    case 40:
      u.accel_m1 = u.accel_m2 = roboclaw::be_u32(d);
      u.speed_m1 = roboclaw::be_s32(d + 4);
      u.speed_m2 = roboclaw::be_s32(d + 8);
      break;
    default:
      break;  // 28/29 (velocity PID): accepted, not modelled
  }
  ack(u);
}

void RoboClawLine::on_byte(uint8_t b) {
  const bool gap = last_byte_time_ >= 0.0 && now_ - last_byte_time_ > kPacketTimeout + 1e-9;
  last_byte_time_ = now_;
  if (discarding_) {
    if (!gap) return;  // still inside the unframeable packet's traffic
    discarding_ = false;
  }
  if (gap && !packet_.empty()) {
    ++dropped_partial;
    packet_.clear();
  }
  packet_.push_back(b);
  if (!is_address(packet_[0])) {  // cannot be the start of a packet
    ++bad_packets;
    packet_.clear();
    discarding_ = true;
    return;
  }
  if (packet_.size() < 2) return;
  const uint8_t cmd = packet_[1];
  auto it = units_.find(packet_[0]);
  Unit* u = it == units_.end() ? nullptr : &it->second;
  if (is_read(cmd)) {
    if (u != nullptr) {
      ++u->packets;
      u->last_packet_time = now_;
      on_read(*u, cmd);
    }
    packet_.clear();
    return;
  }
  const int n = write_data_len(cmd);
  if (n < 0) {  // unknown command: its length is unknown, so is the next packet's start
    ++bad_packets;
    packet_.clear();
    discarding_ = true;
    return;
  }
  if (packet_.size() < static_cast<std::size_t>(n + 4)) return;
  const uint16_t crc = crc16_xmodem(packet_.data(), static_cast<uint16_t>(n + 2));
  const std::size_t data_end = static_cast<std::size_t>(n) + 2;  // n >= 0: checked above
  const bool ok = packet_[data_end] == static_cast<uint8_t>(crc >> 8) &&
                  packet_[data_end + 1] == static_cast<uint8_t>(crc);
  if (!ok) {
    ++bad_packets;
  } else if (u != nullptr) {
    ++u->packets;
    u->last_packet_time = now_;
    on_write(*u, cmd, packet_.data() + 2);
  }
  packet_.clear();
}

}  // namespace sim
}  // namespace htetro
