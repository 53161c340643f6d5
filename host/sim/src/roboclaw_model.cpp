#include "htetro_sim/roboclaw_model.hpp"

#include <cstddef>

#include "drivers/crc16.hpp"
#include "drivers/roboclaw_packet.hpp"

namespace htetro {
namespace sim {

using fw::crc16_update;
using fw::crc16_xmodem;
using fw::kCrcXmodemInit;
namespace roboclaw = fw::roboclaw;

namespace {

int write_data_len(uint8_t cmd) {
  switch (cmd) {
    case 14: return 1;
    case 20: return 0;
    case 35: case 36: return 4;
    case 37: case 38: case 39: return 8;
    case 40: return 12;
    case 28: case 29: return 16;
    default: return -1;
  }
}

bool is_read(uint8_t cmd) {
  return cmd == 16 || cmd == 17 || cmd == 18 || cmd == 19 || cmd == 21 || cmd == 24 || cmd == 78 || cmd == 79 ||
         cmd == 90;
}

void put32(std::vector<uint8_t>& v, uint32_t x) {
  v.push_back(static_cast<uint8_t>(x >> 24));
  v.push_back(static_cast<uint8_t>(x >> 16));
  v.push_back(static_cast<uint8_t>(x >> 8));
  v.push_back(static_cast<uint8_t>(x));
}

}  // namespace

void RoboClawLine::ack(Unit& u) {
  switch (u.failure) {
    case Failure::None: rx.push_back(0xFF); break;
    case Failure::Garbage: rx.push_back(0x5A); break;
    default: break;  // silent / short / bad CRC: a write just gets nothing
  }
}

void RoboClawLine::reply_data(const std::vector<uint8_t>& data, Unit& u) {
  std::vector<uint8_t> r = data;
  uint16_t crc = crc16_update(kCrcXmodemInit, packet_.data(), 2);
  crc = crc16_update(crc, r.data(), static_cast<uint16_t>(r.size()));
  r.push_back(static_cast<uint8_t>(crc >> 8));
  r.push_back(static_cast<uint8_t>(crc));
  switch (u.failure) {
    case Failure::None: break;
    case Failure::Silent: return;
    case Failure::BadCrc: r.back() ^= 0x01; break;
    case Failure::Short: r.resize(r.size() / 2); break;
    case Failure::Garbage: for (uint8_t& b : r) b = static_cast<uint8_t>(b ^ 0xA5); break;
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

void RoboClawLine::on_byte(uint8_t b) {
  packet_.push_back(b);
  if (packet_.size() < 2) return;
  const uint8_t addr = packet_[0];
  const uint8_t cmd = packet_[1];
  Unit& u = units_[addr];
  if (is_read(cmd)) {
    std::vector<uint8_t> d;
    switch (cmd) {
      case 16: put32(d, static_cast<uint32_t>(u.enc_m1)); d.push_back(0); break;
      case 17: put32(d, static_cast<uint32_t>(u.enc_m2)); d.push_back(0); break;
      case 18: put32(d, static_cast<uint32_t>(u.speed_m1)); d.push_back(0); break;
      case 19: put32(d, static_cast<uint32_t>(u.speed_m2)); d.push_back(0); break;
      case 21: for (const char* s = "USB Roboclaw 2x7a v4.1.34\n"; *s; ++s) d.push_back(static_cast<uint8_t>(*s));
               d.push_back(0); break;
      case 24: d.push_back(static_cast<uint8_t>(u.battery_dv >> 8)); d.push_back(static_cast<uint8_t>(u.battery_dv)); break;
      case 78: put32(d, static_cast<uint32_t>(u.enc_m1)); put32(d, static_cast<uint32_t>(u.enc_m2)); break;
      case 79: put32(d, static_cast<uint32_t>(u.speed_m1)); put32(d, static_cast<uint32_t>(u.speed_m2)); break;
      case 90: put32(d, u.status); break;
      default: break;
    }
    reply_data(d, u);
    packet_.clear();
    return;
  }
  const int n = write_data_len(cmd);
  if (n < 0) {  // unknown command: drop and resynchronise
    ++bad_packets;
    packet_.clear();
    return;
  }
  if (packet_.size() < static_cast<std::size_t>(n + 4)) return;
  const uint16_t crc = crc16_xmodem(packet_.data(), static_cast<uint16_t>(n + 2));
  const bool ok = packet_[n + 2] == static_cast<uint8_t>(crc >> 8) && packet_[n + 3] == static_cast<uint8_t>(crc);
  if (!ok) {
    ++bad_packets;
    packet_.clear();
    return;
  }
  const uint8_t* d = packet_.data() + 2;
  switch (cmd) {
    case 14: u.serial_timeout = d[0]; break;
    case 35: u.speed_m1 = roboclaw::be_s32(d); break;
    case 36: u.speed_m2 = roboclaw::be_s32(d); break;
    case 37:
      u.speed_m1 = roboclaw::be_s32(d);
      u.speed_m2 = roboclaw::be_s32(d + 4);
      ++u.drive_commands;
      break;
    case 20: u.enc_m1 = u.enc_m2 = 0; break;
    default: break;
  }
  if (u.failure != Failure::Silent) ack(u);
  packet_.clear();
}

}  // namespace sim
}  // namespace htetro
