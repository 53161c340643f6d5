// The ICR path's fixed-point tick compiled for the ATmega2560
// (icr_vectors_avr.cpp, avr-gcc -Os) computes bit for bit what the host
// build of the same code computes on the same vectors (icr_vectors.hpp: one
// hash over every output), and the cycles of each tick on the AVR per shape
// and rule (the lambda core's first tick of a transient and the ICR path's
// ticks, with and without the slew). HTETRO_AVR_CYCLES_CSV=file writes the
// per-shape, per-rule figures as CSV (docs/results/transients/avr_cycles.csv).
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
#include "icr_vectors.hpp"

namespace {

struct VectorRun {
  uint64_t begin = 0;
  uint64_t last = 0;
  std::vector<uint64_t> cycles[2][htetro::kShapeCount];  ///< [rule][shape]
  std::vector<uint64_t> icr_by_slew[2];                  ///< ICR path without / with the slew
  uint32_t hash = 0;
  int hash_bytes = 0;
  bool done = false;
};

void gpior0(avr_t* avr, avr_io_addr_t addr, uint8_t v, void* param) {
  avr->data[addr] = v;
  VectorRun* r = static_cast<VectorRun*>(param);
  if (v == 0x21) r->begin = avr->cycle;
  if (v == 0x22) r->last = avr->cycle - r->begin;
  if (v >= 0x80 && v < 0x80 + 32) {
    const int rule = (v - 0x80) / 16, shape = ((v - 0x80) % 16) / 2, slewed = (v - 0x80) % 2;
    if (shape < htetro::kShapeCount) r->cycles[rule][shape].push_back(r->last);
    if (rule == 1) r->icr_by_slew[slewed].push_back(r->last);
  }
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

struct Stats {
  uint64_t min = 0, median = 0, max = 0;
  size_t n = 0;
};
Stats stats(std::vector<uint64_t> v) {
  Stats s;
  if (v.empty()) return s;
  std::sort(v.begin(), v.end());
  s.min = v.front();
  s.median = v[v.size() / 2];
  s.max = v.back();
  s.n = v.size();
  return s;
}

TEST(FixedIcrPathOnAvr, BitIdenticalToTheHostBuildAndCyclesPerShape) {
  avr_global_logger_set(quiet);
  elf_firmware_t fw;
  std::memset(&fw, 0, sizeof fw);
  ASSERT_EQ(elf_read_firmware(HTETRO_ICR_VECTORS_ELF, &fw), 0) << "cannot read " << HTETRO_ICR_VECTORS_ELF;
  avr_t* avr = avr_make_mcu_by_name("atmega2560");
  ASSERT_NE(avr, nullptr);
  avr_init(avr);
  avr->frequency = 16000000;
  avr_load_firmware(avr, &fw);
  htetro::avrsim::free_firmware(&fw, avr);
  VectorRun run;
  avr_register_io_write(avr, 0x3E, gpior0, &run);  // GPIOR0
  avr_register_io_write(avr, 0x4A, gpior1, &run);  // GPIOR1
  int state = cpu_Running;
  // HTETRO_FIXED_PROFILE=file: cycles per program address ("core byte_address
  // cycles", what tools/avr_profile.py reads with --region core).
  const char* profile = std::getenv("HTETRO_FIXED_PROFILE");
  std::vector<uint64_t> by_pc(profile ? 0x40000 : 0, 0);
  while (!run.done && state != cpu_Done && state != cpu_Crashed && avr->cycle < 4000000000ULL) {
    const uint32_t pc = avr->pc;
    const uint64_t c0 = avr->cycle;
    state = avr_run(avr);
    if (profile && pc < by_pc.size()) by_pc[pc] += avr->cycle - c0;
  }
  if (profile) {
    FILE* f = std::fopen(profile, "w");
    for (size_t a = 0; f && a < by_pc.size(); ++a) {
      if (by_pc[a]) std::fprintf(f, "core %zx %llu\n", a, static_cast<unsigned long long>(by_pc[a]));
    }
    if (f) std::fclose(f);
  }
  ASSERT_TRUE(run.done) << "the AVR program did not finish (state " << state << ", cycle " << avr->cycle
                        << ")";
  for (int k = 0; k < 100 && run.hash_bytes < 4; ++k) avr_run(avr);
  ASSERT_EQ(run.hash_bytes, 4);
  const uint32_t host = htetro::icr_vectors::run(
      HTETRO_ICR_VECTOR_CASES, [] {}, [](uint8_t, uint8_t, bool) {});
  EXPECT_EQ(run.hash, host) << "the AVR build's outputs differ from the host build's";

  const char* rules[2] = {"lambda", "icr-path"};
  size_t icr_ticks = 0;
  const char* csv = std::getenv("HTETRO_AVR_CYCLES_CSV");
  FILE* out = csv ? std::fopen(csv, "w") : nullptr;
  if (csv) {
    ASSERT_NE(out, nullptr) << "cannot write " << csv;
  }
  if (out) std::fprintf(out, "shape,rule,ticks,cycles_min,cycles_median,cycles_max\n");
  for (int rule = 0; rule < 2; ++rule) {
    for (int s = 0; s < htetro::kShapeCount; ++s) {
      const Stats st = stats(run.cycles[rule][s]);
      const char letter = htetro::shape_letter(static_cast<htetro::Shape>(s));
      std::printf("AVR %-8s shape %c: %4zu ticks, cycles min %llu median %llu max %llu\n", rules[rule],
                  letter, st.n, static_cast<unsigned long long>(st.min),
                  static_cast<unsigned long long>(st.median), static_cast<unsigned long long>(st.max));
      if (out) {
        std::fprintf(out, "%c,%s,%zu,%llu,%llu,%llu\n", letter, rules[rule], st.n,
                     static_cast<unsigned long long>(st.min), static_cast<unsigned long long>(st.median),
                     static_cast<unsigned long long>(st.max));
      }
      if (rule == 1) icr_ticks += st.n;
      EXPECT_GT(st.n, 0u) << rules[rule] << " shape " << letter;
    }
  }
  if (out) std::fclose(out);
  for (int slewed = 0; slewed < 2; ++slewed) {
    const Stats st = stats(run.icr_by_slew[slewed]);
    std::printf("AVR icr-path %s the slew: %4zu ticks, cycles min %llu median %llu max %llu\n",
                slewed ? "with   " : "without", st.n, static_cast<unsigned long long>(st.min),
                static_cast<unsigned long long>(st.median), static_cast<unsigned long long>(st.max));
  }
  EXPECT_EQ(icr_ticks, static_cast<size_t>(HTETRO_ICR_VECTOR_CASES) * htetro::icr_vectors::kTicksPerCase);
  avr_terminate(avr);
}

}  // namespace
