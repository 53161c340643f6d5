#include "app/param_store.hpp"

#include <string.h>

#include "drivers/crc16.hpp"

namespace htetro {
namespace fw {

namespace {

void put_entry(uint8_t* b, uint8_t id, float v) {
  uint32_t u;
  memcpy(&u, &v, 4);
  b[0] = id;
  for (uint8_t k = 0; k < 4; ++k) b[1 + k] = static_cast<uint8_t>(u >> (8 * k));
}

uint16_t entry_address(uint8_t i) {
  return static_cast<uint16_t>(kParamEepromAddress + kParamHeaderSize +
                               static_cast<uint16_t>(i) * kParamEntrySize);
}

}  // namespace

ParamBlockStatus check_param_block(hal::Storage& s, uint8_t* count) {
  uint8_t h[kParamHeaderSize];
  if (!s.read(kParamEepromAddress, h, kParamHeaderSize)) return ParamBlockStatus::StorageError;
  const bool erased = h[0] == 0xFF && h[1] == 0xFF && h[2] == 0xFF && h[3] == 0xFF;
  const bool zero = h[0] == 0 && h[1] == 0 && h[2] == 0 && h[3] == 0;
  if (erased || zero) return ParamBlockStatus::Blank;
  if (static_cast<uint16_t>(h[0] | (h[1] << 8)) != kParamMagic) return ParamBlockStatus::BadMagic;
  if (h[2] != kParamBlockVersion || h[3] > kParamBlockMaxEntries) return ParamBlockStatus::BadVersion;
  uint16_t crc = crc16_update(kCrcCcittFalseInit, h, kParamHeaderSize);
  for (uint8_t i = 0; i < h[3]; ++i) {
    uint8_t e[kParamEntrySize];
    if (!s.read(entry_address(i), e, kParamEntrySize)) return ParamBlockStatus::StorageError;
    crc = crc16_update(crc, e, kParamEntrySize);
  }
  uint8_t c[2];
  if (!s.read(entry_address(h[3]), c, 2)) return ParamBlockStatus::StorageError;
  if (static_cast<uint16_t>(c[0] | (c[1] << 8)) != crc) return ParamBlockStatus::BadChecksum;
  *count = h[3];
  return ParamBlockStatus::Ok;
}

bool read_param_entry(hal::Storage& s, uint8_t i, uint8_t* id, float* value) {
  uint8_t e[kParamEntrySize];
  if (!s.read(entry_address(i), e, kParamEntrySize)) return false;
  uint32_t u = 0;
  for (uint8_t k = 0; k < 4; ++k) u |= static_cast<uint32_t>(e[1 + k]) << (8 * k);
  *id = e[0];
  memcpy(value, &u, 4);
  return true;
}

ParamBlockStatus store_param_block(hal::Storage& s, ParamEntrySource next, const void* context) {
  uint8_t n = 0;
  uint8_t id = 0;
  float v = 0.0f;
  // Entries first, the header last: a reset in between leaves a block whose
  // CRC fails (detected) rather than a valid header over stale entries.
  for (; n < kParamBlockMaxEntries && next(context, n, &id, &v); ++n) {
    uint8_t e[kParamEntrySize];
    put_entry(e, id, v);
    if (!s.write(entry_address(n), e, kParamEntrySize)) return ParamBlockStatus::StorageError;
  }
  uint8_t h[kParamHeaderSize] = {static_cast<uint8_t>(kParamMagic & 0xFF),
                                 static_cast<uint8_t>(kParamMagic >> 8), kParamBlockVersion, n};
  uint16_t crc = crc16_update(kCrcCcittFalseInit, h, kParamHeaderSize);
  for (uint8_t i = 0; i < n; ++i) {
    uint8_t e[kParamEntrySize];
    if (!s.read(entry_address(i), e, kParamEntrySize)) return ParamBlockStatus::StorageError;
    crc = crc16_update(crc, e, kParamEntrySize);
  }
  const uint8_t c[2] = {static_cast<uint8_t>(crc & 0xFF), static_cast<uint8_t>(crc >> 8)};
  if (!s.write(entry_address(n), c, 2) || !s.write(kParamEepromAddress, h, kParamHeaderSize)) {
    return ParamBlockStatus::StorageError;
  }
  uint8_t back = 0;
  const ParamBlockStatus st = check_param_block(s, &back);
  if (st != ParamBlockStatus::Ok) return st;
  return back == n ? ParamBlockStatus::Ok : ParamBlockStatus::BadEntry;
}

}  // namespace fw
}  // namespace htetro
