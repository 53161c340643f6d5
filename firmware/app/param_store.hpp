// The parameter block in EEPROM: the values of every writable link parameter
// (htetro/param_list.hpp), checksummed and versioned, next to the steering
// calibration (drivers/calibration.hpp). Layout in docs/firmware.md.
//
// Block at kParamEepromAddress, little-endian:
//   u16 magic 0x5048 ('HP'), u8 version kParamBlockVersion, u8 count n,
//   n x (u8 parameter id, f32 value), u16 CRC-16/CCITT-FALSE over all
//   preceding bytes of the block.
// At most kParamBlockMaxEntries entries (the space reserved for the block).
//
// The block is streamed entry by entry (no RAM image): the checks read it
// twice (CRC, then the entries), the store writes it once; Storage::write
// rewrites only changed bytes (AVR: 3.4 ms each, so a set of one float costs
// about 6 bytes = 20 ms at rest).
#pragma once

#include <stdint.h>

#include "hal/storage.hpp"

namespace htetro {
namespace fw {

constexpr uint16_t kParamEepromAddress = 0x0100;
constexpr uint16_t kParamMagic = 0x5048;
constexpr uint8_t kParamBlockVersion = 1;
constexpr uint8_t kParamBlockMaxEntries = 64;
constexpr uint8_t kParamEntrySize = 5;
constexpr uint16_t kParamHeaderSize = 4;
/// Bytes reserved for the block: 0x0100..0x0245.
constexpr uint16_t kParamBlockReserved = kParamHeaderSize + kParamBlockMaxEntries * kParamEntrySize + 2;

enum class ParamBlockStatus : uint8_t {
  Ok = 0,
  Blank = 1,  ///< never stored: the header is erased (0xFF) or zero; not an error
  BadMagic = 2,
  BadVersion = 3,  ///< another layout version (or an entry count past the reserve)
  BadChecksum = 4,
  BadEntry = 5,  ///< an entry's id is not writable or its value is refused (the caller says)
  StorageError = 6,
};

/// Checks the block's header and CRC; *count = its number of entries on Ok.
ParamBlockStatus check_param_block(hal::Storage& s, uint8_t* count);
/// Reads entry i (< count of a checked block).
bool read_param_entry(hal::Storage& s, uint8_t i, uint8_t* id, float* value);

/// Writes a block, entry by entry: next(context, i, &id, &value) gives entry
/// i and returns false after the last. Then reads the block back and checks it.
typedef bool (*ParamEntrySource)(const void* context, uint8_t i, uint8_t* id, float* value);
ParamBlockStatus store_param_block(hal::Storage& s, ParamEntrySource next, const void* context);

}  // namespace fw
}  // namespace htetro
