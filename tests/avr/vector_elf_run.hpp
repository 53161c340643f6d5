// Runs a bare vector ELF (fixed_vectors_avr.cpp, icr_vectors_avr.cpp) on a
// simavr ATmega2560 at 16 MHz: the program marks its steps on GPIOR0, writes
// 0xEE there when it is done, and then sends a 4-byte hash of every output it
// computed through GPIOR1 (least significant byte first), which the tests
// compare with the host build of the same code.
//
// HTETRO_FIXED_PROFILE=file writes the cycles spent at each program address as
// "core byte_address cycles" lines (hex address), what tools/avr_profile.py
// reads with --region core.
#pragma once

#include <simavr/sim_avr.h>
#include <simavr/sim_elf.h>
#include <simavr/sim_io.h>

#include <cstdarg>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "elf_firmware.hpp"

namespace htetro {
namespace avrsim {

/// What the run saw besides the step markers.
struct VectorElfResult {
  bool loaded = false;  ///< the ELF was read and the MCU made
  bool done = false;    ///< the program wrote 0xEE to GPIOR0
  int state = 0;        ///< simavr's last cpu state
  uint64_t cycle = 0;   ///< cycles run
  uint32_t hash = 0;    ///< the GPIOR1 bytes, least significant first
  int hash_bytes = 0;   ///< how many arrived (4 when complete)
  std::string error;    ///< why it was not loaded
};

/// on_marker(value, cycle) is called for every GPIOR0 write but the end marker.
template <typename OnMarker>
VectorElfResult run_vector_elf(const char* elf_path, OnMarker on_marker) {
  struct Probe {
    OnMarker* on_marker;
    VectorElfResult* result;
  };
  VectorElfResult r;
  avr_global_logger_set([](avr_t*, const int level, const char* format, va_list ap) {
    if (level <= LOG_ERROR) std::vfprintf(stderr, format, ap);
  });
  elf_firmware_t fw;
  std::memset(&fw, 0, sizeof fw);
  if (elf_read_firmware(elf_path, &fw) != 0) return r.error = std::string("cannot read ") + elf_path, r;
  avr_t* avr = avr_make_mcu_by_name("atmega2560");
  if (!avr) return r.error = "simavr has no atmega2560", r;
  avr_init(avr);
  avr->frequency = 16000000;
  avr_load_firmware(avr, &fw);
  free_firmware(&fw, avr);  // the core holds its own copy of the images
  r.loaded = true;
  Probe probe{&on_marker, &r};
  avr_register_io_write(
      avr, 0x3E,  // GPIOR0
      [](avr_t* a, avr_io_addr_t addr, uint8_t v, void* param) {
        a->data[addr] = v;
        Probe* p = static_cast<Probe*>(param);
        if (v == 0xEE) {
          p->result->done = true;
        } else {
          (*p->on_marker)(v, a->cycle);
        }
      },
      &probe);
  avr_register_io_write(
      avr, 0x4A,  // GPIOR1
      [](avr_t* a, avr_io_addr_t addr, uint8_t v, void* param) {
        a->data[addr] = v;
        VectorElfResult* res = static_cast<Probe*>(param)->result;
        if (res->hash_bytes < 4) res->hash |= static_cast<uint32_t>(v) << (8 * res->hash_bytes++);
      },
      &probe);
  const char* profile = std::getenv("HTETRO_FIXED_PROFILE");
  std::vector<uint64_t> by_pc(profile ? 0x40000 : 0, 0);
  int state = cpu_Running;
  while (!r.done && state != cpu_Done && state != cpu_Crashed && avr->cycle < 4000000000ULL) {
    const uint32_t pc = avr->pc;
    const uint64_t c0 = avr->cycle;
    state = avr_run(avr);
    if (profile && pc < by_pc.size()) by_pc[pc] += avr->cycle - c0;
  }
  for (int k = 0; r.done && k < 100 && r.hash_bytes < 4; ++k) avr_run(avr);
  if (profile) {
    FILE* f = std::fopen(profile, "w");
    for (size_t a = 0; f && a < by_pc.size(); ++a) {
      if (by_pc[a]) std::fprintf(f, "core %zx %llu\n", a, static_cast<unsigned long long>(by_pc[a]));
    }
    if (f) std::fclose(f);
  }
  r.state = state;
  r.cycle = avr->cycle;
  avr_terminate(avr);
  return r;
}

}  // namespace avrsim
}  // namespace htetro
