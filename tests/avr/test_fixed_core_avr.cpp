// The fixed-point tick compiled for the ATmega2560 (fixed_vectors_avr.cpp,
// avr-gcc -Os) computes bit for bit what the host build of the same code
// computes on the same vectors (fixed_vectors.hpp: one hash over every
// output of 2,000 ticks), and the cycles of each step on the AVR, per
// transient mode: the worst case the firmware's core can take.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <vector>

#include "fixed_vectors.hpp"
#include "vector_elf_run.hpp"

namespace {

struct VectorRun {
  uint64_t begin = 0;
  std::vector<uint64_t> cycles[5];
  std::vector<uint64_t> last;
  uint64_t residual_begin = 0;
  std::vector<uint64_t> residual;  ///< cycles of each residual_angle (0x81 -> 0x82)
};

TEST(FixedCoreOnAvr, BitIdenticalToTheHostBuildAndPerModeCycles) {
  VectorRun run;
  const htetro::avrsim::VectorElfResult r =
      htetro::avrsim::run_vector_elf(HTETRO_FIXED_VECTORS_ELF, [&run](uint8_t v, uint64_t cycle) {
        if (v == 0x11) run.begin = cycle;
        if (v == 0x12) run.last.push_back(cycle - run.begin);
        if (v >= 0x70 && v <= 0x74 && !run.last.empty()) run.cycles[v - 0x70].push_back(run.last.back());
        if (v == 0x81) run.residual_begin = cycle;
        if (v == 0x82) run.residual.push_back(cycle - run.residual_begin);
      });
  ASSERT_TRUE(r.loaded) << r.error;
  ASSERT_TRUE(r.done) << "the AVR program did not finish (state " << r.state << ", cycle " << r.cycle << ")";
  ASSERT_EQ(r.hash_bytes, 4);

  const uint32_t host = htetro::fixed_vectors::run(
      HTETRO_FIXED_VECTOR_CASES, [] {}, [](uint8_t) {}, [](bool) {});
  EXPECT_EQ(r.hash, host) << "the AVR build's outputs differ from the host build's";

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
}

}  // namespace
