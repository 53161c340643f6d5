#include "fake_hal.hpp"

namespace htetro {
namespace fw {
namespace fake {

uint8_t ByteStream::write(const uint8_t* data, uint8_t n) {
  const uint8_t k = n < tx_capacity ? n : tx_capacity;
  for (uint8_t i = 0; i < k; ++i) {
    tx.push_back(data[i]);
  }
  return k;
}

int16_t ByteStream::read() {
  if (rx.empty()) return -1;
  const uint8_t b = rx.front();
  rx.pop_front();
  return b;
}

void Spi::begin(uint8_t cs, hal::SpiMode mode) {
  selected = static_cast<int8_t>(cs);
  log.push_back({Event::Begin, cs, static_cast<uint8_t>(mode)});
}

uint8_t Spi::transfer(uint8_t out) {
  const uint8_t cs = selected < 0 ? 0xFF : static_cast<uint8_t>(selected);
  log.push_back({Event::Transfer, cs, out});
  if (cs >= 4 || replies[cs].empty()) return idle_reply;
  const uint8_t r = replies[cs].front();
  replies[cs].pop_front();
  return r;
}

void Spi::end(uint8_t cs) {
  log.push_back({Event::End, cs, 0});
  selected = -1;
}

void Spi::script(uint8_t cs, const std::vector<uint8_t>& r) {
  replies[cs].insert(replies[cs].end(), r.begin(), r.end());
}

std::vector<uint8_t> Spi::sent(uint8_t cs) const {
  std::vector<uint8_t> out;
  for (const Event& e : log) {
    if (e.kind == Event::Transfer && e.cs == cs) out.push_back(e.out);
  }
  return out;
}

Storage::Storage() {
  for (uint16_t i = 0; i < sizeof(bytes); ++i) bytes[i] = 0xFF;
}

bool Storage::read(uint16_t addr, uint8_t* dst, uint16_t n) {
  if (fail || static_cast<uint32_t>(addr) + n > sizeof(bytes)) return false;
  for (uint16_t i = 0; i < n; ++i) dst[i] = bytes[addr + i];
  return true;
}

bool Storage::write(uint16_t addr, const uint8_t* src, uint16_t n) {
  if (fail || static_cast<uint32_t>(addr) + n > sizeof(bytes)) return false;
  for (uint16_t i = 0; i < n; ++i) bytes[addr + i] = src[i];
  return true;
}

}  // namespace fake
}  // namespace fw
}  // namespace htetro
