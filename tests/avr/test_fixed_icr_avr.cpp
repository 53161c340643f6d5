// The ICR path's fixed-point tick compiled for the ATmega2560
// (icr_vectors_avr.cpp, avr-gcc -Os) computes bit for bit what the host
// build of the same code computes on the same vectors (icr_vectors.hpp: one
// hash over every output), and the cycles of each tick on the AVR per shape
// and rule (the lambda core's first tick of a transient and the ICR path's
// ticks, with and without the slew). HTETRO_AVR_CYCLES_CSV=file writes the
// per-shape, per-rule figures as CSV (docs/results/transients/avr_cycles.csv).
// It also prints where an ICR tick's cycles go, phase by phase (the
// HTETRO_ICR_PHASE markers of fixed_icr_path.hpp, GPIOR0 0x30 + k).
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <vector>

#include "icr_vectors.hpp"
#include "vector_elf_run.hpp"

namespace {

struct VectorRun {
  uint64_t begin = 0;
  uint64_t last = 0;
  std::vector<uint64_t> cycles[2][htetro::kShapeCount];  ///< [rule][shape]
  std::vector<uint64_t> icr_by_slew[2];                  ///< ICR path without / with the slew
  // The ICR tick's phases (HTETRO_ICR_PHASE markers 0x30 + k in
  // fixed_icr_path.hpp): cycles since the marker before, summed; kRest the
  // last marker to the tick's end (targets and state).
  static constexpr int kRest = 15;
  uint64_t mark = 0, rest = 0, phase[16] = {}, phase_n[16] = {};
  static constexpr int kProbe = 0x0A;            ///< the marker before a bisection probe (0x3A)
  bool probed = false;                           ///< this tick ran the slew's bisection
  std::vector<uint64_t> slewed_by_bisection[2];  ///< with the slew: without / with the bisection
};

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
  VectorRun run;
  const htetro::avrsim::VectorElfResult r =
      htetro::avrsim::run_vector_elf(HTETRO_ICR_VECTORS_ELF, [&run](uint8_t v, uint64_t cycle) {
        if (v == 0x21) {
          run.begin = run.mark = cycle;
          run.probed = false;
        }
        if (v == 0x30 + VectorRun::kProbe) run.probed = true;
        if (v >= 0x30 && v < 0x30 + VectorRun::kRest) {
          run.phase[v - 0x30] += cycle - run.mark;
          run.phase_n[v - 0x30] += 1;
          run.mark = cycle;
        }
        if (v == 0x22) {
          run.last = cycle - run.begin;
          run.rest = cycle - run.mark;
        }
        if (v >= 0x80 && v < 0x80 + 32) {
          const int rule = (v - 0x80) / 16, shape = ((v - 0x80) % 16) / 2, slewed = (v - 0x80) % 2;
          if (shape < htetro::kShapeCount) run.cycles[rule][shape].push_back(run.last);
          if (rule == 1) {
            run.icr_by_slew[slewed].push_back(run.last);
            if (slewed) run.slewed_by_bisection[run.probed ? 1 : 0].push_back(run.last);
            run.phase[VectorRun::kRest] += run.rest;
            run.phase_n[VectorRun::kRest] += 1;
          }
        }
      });
  ASSERT_TRUE(r.loaded) << r.error;
  ASSERT_TRUE(r.done) << "the AVR program did not finish (state " << r.state << ", cycle " << r.cycle << ")";
  ASSERT_EQ(r.hash_bytes, 4);
  const uint32_t host = htetro::icr_vectors::run(
      HTETRO_ICR_VECTOR_CASES, [] {}, [](uint8_t, uint8_t, bool) {});
  EXPECT_EQ(r.hash, host) << "the AVR build's outputs differ from the host build's";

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
  for (int probed = 0; probed < 2; ++probed) {
    const Stats st = stats(run.slewed_by_bisection[probed]);
    std::printf(
        "AVR icr-path with the slew, %s the bisection: %4zu ticks, cycles min %llu median %llu max %llu\n",
        probed ? "with   " : "without", st.n, static_cast<unsigned long long>(st.min),
        static_cast<unsigned long long>(st.median), static_cast<unsigned long long>(st.max));
  }
  // Where an ICR tick's cycles go (the markers' order in FixedIcrPath::step).
  const char* phases[16] = {"set-up and the command's unit vector",
                            "fit of the measured lines",
                            "end lines and the flip",
                            "step limits and settling",
                            "path step",
                            "emit",
                            "wheel rates",
                            "slew fit, bisection and wait (the rest)",
                            nullptr,
                            nullptr,
                            "bisection: to the probe",
                            "bisection: emit",
                            "bisection: fit_speed_to_slew",
                            nullptr,
                            nullptr,
                            "targets and state"};
  for (int k = 0; k < 16; ++k) {
    if (run.phase_n[k] == 0 || phases[k] == nullptr) continue;
    std::printf("AVR icr-path phase %-40s %5llu times, mean %6llu cycles, %6llu per tick\n", phases[k],
                static_cast<unsigned long long>(run.phase_n[k]),
                static_cast<unsigned long long>(run.phase[k] / run.phase_n[k]),
                static_cast<unsigned long long>(run.phase[k] / (icr_ticks ? icr_ticks : 1)));
  }
  EXPECT_EQ(icr_ticks, static_cast<size_t>(HTETRO_ICR_VECTOR_CASES) * htetro::icr_vectors::kTicksPerCase);
}

}  // namespace
