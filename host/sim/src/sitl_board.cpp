#include "htetro_sim/sitl_board.hpp"

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>

#include "drivers/calibration.hpp"

namespace htetro::sim {

SitlStorage::SitlStorage() {
  std::memset(bytes, 0xFF, sizeof bytes);
}

bool SitlStorage::read(uint16_t addr, uint8_t* dst, uint16_t n) {
  if (static_cast<uint32_t>(addr) + n > kSize) return false;
  std::memcpy(dst, bytes + addr, n);
  return true;
}

bool SitlStorage::write(uint16_t addr, const uint8_t* src, uint16_t n) {
  if (static_cast<uint32_t>(addr) + n > kSize) return false;
  for (uint16_t i = 0; i < n; ++i) {
    if (bytes[addr + i] != src[i]) {
      bytes[addr + i] = src[i];
      ++writes;
    }
  }
  return true;
}

bool SitlStorage::load(const std::string& path, std::string* error) {
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (f == nullptr) return true;  // a new board: erased EEPROM
  uint8_t image[kSize + 1];
  const size_t n = std::fread(image, 1, sizeof image, f);
  std::fclose(f);
  if (n != kSize) {
    if (error) *error = path + ": not an EEPROM image (" + std::to_string(n) + " bytes, expected 4096)";
    return false;
  }
  std::memcpy(bytes, image, kSize);
  return true;
}

bool SitlStorage::save(const std::string& path, std::string* error) const {
  std::FILE* f = std::fopen(path.c_str(), "wb");
  const bool ok = f != nullptr && std::fwrite(bytes, 1, kSize, f) == kSize;
  const bool closed = f != nullptr && std::fclose(f) == 0;
  if (!(ok && closed)) {
    if (error) *error = "cannot write " + path + ": " + std::strerror(errno);
    return false;
  }
  return true;
}

SitlBoard::SitlBoard(htetro::Shape shape, const htetro::RobotParams<double>& params,
                     const host::SimConfig& config, const host::Pose2& start)
    : devices_(shape, params, config, start), encoder_(devices_.spi_bus(), clock_) {
  ticks_.period = static_cast<uint32_t>(std::lround(1e6 / config.firmware_rate_hz));
  next_tick_us_ = ticks_.period;
  fw::store_calibration(storage_, fw::identity_calibration());
}

fw::hal::Hal SitlBoard::hal(fw::hal::ByteStream* host) {
  return {{&devices_.roboclaw_stream(0), &devices_.roboclaw_stream(1)},
          host != nullptr ? host : &unconnected_,
          &devices_.spi_bus(),
          &devices_.magnet_bank(),
          &devices_.switch_bank(),
          &clock_,
          &ticks_,
          &storage_,
          &system_};
}

void SitlBoard::advance(double dt) {
  const uint64_t us = static_cast<uint64_t>(std::llround(dt * 1e6));
  devices_.step(dt);
  elapsed_us_ += us;
  clock_.now_us += static_cast<uint32_t>(us);
  while (elapsed_us_ >= next_tick_us_) {
    if (ticks_.pending < 255) ++ticks_.pending;
    next_tick_us_ += ticks_.period;
  }
}

}  // namespace htetro::sim
