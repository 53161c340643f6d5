// The fixed-point tick compiled for the ATmega2560 (fixed_vectors_avr.cpp,
// avr-gcc -Os) computes bit for bit what the host build of the same code
// computes on the same vectors (fixed_vectors.hpp: one hash over every
// output of 2,000 ticks), and the cycles of each step on the AVR, per
// transient mode: the worst case the firmware's core can take.
#include <gtest/gtest.h>
#include <simavr/sim_avr.h>
#include <simavr/sim_elf.h>
#include <simavr/sim_io.h>

#include <algorithm>
#include <cstdarg>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <vector>

#include "elf_firmware.hpp"
#include "fixed_vectors.hpp"

namespace {

struct VectorRun {
  uint64_t begin = 0;
  std::vector<uint64_t> cycles[5];
  std::vector<uint64_t> last;
  uint64_t residual_begin = 0;
  std::vector<uint64_t> residual;  ///< cycles of each residual_angle (0x81 -> 0x82)
  uint32_t hash = 0;
  int hash_bytes = 0;
  bool done = false;
};

void gpior0(avr_t* avr, avr_io_addr_t addr, uint8_t v, void* param) {
  avr->data[addr] = v;
  VectorRun* r = static_cast<VectorRun*>(param);
  if (v == 0x11) r->begin = avr->cycle;
  if (v == 0x12) r->last.push_back(avr->cycle - r->begin);
  if (v >= 0x70 && v <= 0x74 && !r->last.empty()) r->cycles[v - 0x70].push_back(r->last.back());
  if (v == 0x81) r->residual_begin = avr->cycle;
  if (v == 0x82) r->residual.push_back(avr->cycle - r->residual_begin);
  if (v == 0xEE) r->done = true;
}

void gpior1(avr_t* avr, avr_io_addr_t addr, uint8_t v, void* param) {
  avr->data[addr] = v;
  VectorRun* r = static_cast<VectorRun*>(param);
  r->hash |= static_cast<uint32_t>(v) << (8 * r->hash_bytes++);
}

void quiet(avr_t*, const int level, const char* format, va_list ap) {
  if (level <= LOG_ERROR) std::vfprintf(stderr, format, ap);
}

TEST(FixedCoreOnAvr, BitIdenticalToTheHostBuildAndPerModeCycles) {
  avr_global_logger_set(quiet);
  elf_firmware_t fw;
  std::memset(&fw, 0, sizeof fw);
  ASSERT_EQ(elf_read_firmware(HTETRO_FIXED_VECTORS_ELF, &fw), 0)
      << "cannot read " << HTETRO_FIXED_VECTORS_ELF;
  avr_t* avr = avr_make_mcu_by_name("atmega2560");
  ASSERT_NE(avr, nullptr);
  avr_init(avr);
  avr->frequency = 16000000;
  avr_load_firmware(avr, &fw);
  htetro::avrsim::free_firmware(&fw, avr);  // the core holds its own copy of the images
  VectorRun run;
  avr_register_io_write(avr, 0x3E, gpior0, &run);  // GPIOR0
  avr_register_io_write(avr, 0x4A, gpior1, &run);  // GPIOR1
  int state = cpu_Running;
  // HTETRO_FIXED_PROFILE=file: cycles per program address (word address,
  // cycles) for a profile against avr-nm; otherwise the plain run.
  const char* profile = std::getenv("HTETRO_FIXED_PROFILE");
  std::vector<uint64_t> by_pc(profile ? 0x20000 : 0, 0);
  while (!run.done && state != cpu_Done && state != cpu_Crashed && avr->cycle < 4000000000ULL) {
    const uint32_t pc = avr->pc;
    const uint64_t c0 = avr->cycle;
    state = avr_run(avr);
    if (profile && pc / 2 < by_pc.size()) by_pc[pc / 2] += avr->cycle - c0;
  }
  if (profile) {
    FILE* f = std::fopen(profile, "w");
    for (size_t a = 0; f && a < by_pc.size(); ++a) {
      if (by_pc[a]) std::fprintf(f, "%zx %llu\n", a * 2, static_cast<unsigned long long>(by_pc[a]));
    }
    if (f) std::fclose(f);
  }
  ASSERT_TRUE(run.done) << "the AVR program did not finish (state " << state << ", cycle " << avr->cycle
                        << ")";
  for (int k = 0; k < 100 && run.hash_bytes < 4; ++k) avr_run(avr);
  ASSERT_EQ(run.hash_bytes, 4);

  const uint32_t host = htetro::fixed_vectors::run(
      HTETRO_FIXED_VECTOR_CASES, [] {}, [](uint8_t) {}, [](bool) {});
  EXPECT_EQ(run.hash, host) << "the AVR build's outputs differ from the host build's";

  const char* names[5] = {"idle", "parallel", "lambda_tan", "lambda_cot", "proportional"};
  size_t total = 0;
  for (int m = 0; m < 5; ++m) {
    std::vector<uint64_t> v = run.cycles[m];
    total += v.size();
    if (v.empty()) {
      std::printf("AVR fixed tick %-12s: no ticks\n", names[m]);
      continue;
    }
    std::sort(v.begin(), v.end());
    std::printf("AVR fixed tick %-12s: %5zu ticks, cycles min %llu median %llu max %llu\n", names[m],
                v.size(), static_cast<unsigned long long>(v.front()),
                static_cast<unsigned long long>(v[v.size() / 2]), static_cast<unsigned long long>(v.back()));
  }
  EXPECT_EQ(total, static_cast<size_t>(HTETRO_FIXED_VECTOR_CASES) * htetro::fixed_vectors::kTicksPerCase);
  // The fixed-point non-concurrency measurement, once a step (its bits are in the hash).
  std::vector<uint64_t> res = run.residual;
  ASSERT_EQ(res.size(), total);
  std::sort(res.begin(), res.end());
  std::printf("AVR fixed non-concurrency   : %5zu calls, cycles min %llu median %llu max %llu\n", res.size(),
              static_cast<unsigned long long>(res.front()),
              static_cast<unsigned long long>(res[res.size() / 2]),
              static_cast<unsigned long long>(res.back()));
  avr_terminate(avr);
}

}  // namespace
