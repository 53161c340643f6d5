// What elf_read_firmware (simavr) allocates, freed: shared by the harness
// and the tests that load an ELF themselves.
#pragma once

#include <simavr/sim_avr.h>
#include <simavr/sim_elf.h>

#include <cstdlib>

namespace htetro::avrsim {

/// Frees what elf_read_firmware allocated (flash, EEPROM, fuse and lock
/// images, symbols). avr_load_firmware copies the images into the core; it
/// keeps the symbols only for its trace table (libsimavr built with
/// CONFIG_SIMAVR_TRACE: avr->trace_data set), and then they stay.
inline void free_firmware(elf_firmware_t* fw, const avr_t* avr) {
  std::free(fw->flash);
  std::free(fw->eeprom);
  std::free(fw->fuse);
  std::free(fw->lockbits);
  fw->flash = fw->eeprom = fw->fuse = fw->lockbits = nullptr;
#if ELF_SYMBOLS
  if (avr == nullptr || avr->trace_data == nullptr) {
    for (uint32_t i = 0; i < fw->symbolcount; ++i) std::free(fw->symbol[i]);
    std::free(fw->symbol);
    fw->symbol = nullptr;
    fw->symbolcount = 0;
  }
#else
  (void)avr;
#endif
}

}  // namespace htetro::avrsim
