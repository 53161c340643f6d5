// Runs job(k) for k = 0 .. count-1 on `threads` worker threads, each taking
// the next index until none is left; returns when all are done. job must be
// safe to call concurrently for different k (the studies' simulations are).
#pragma once

#include <atomic>
#include <cstddef>
#include <thread>
#include <vector>

namespace htetro::host {

template <typename Job>
void run_parallel(size_t count, unsigned threads, const Job& job) {
  std::atomic<size_t> next{0};
  std::vector<std::thread> pool;
  for (unsigned w = 0; w < (threads > 0 ? threads : 1); ++w) {
    pool.emplace_back([&] {
      for (size_t k = next++; k < count; k = next++) job(k);
    });
  }
  for (std::thread& t : pool) t.join();
}

}  // namespace htetro::host
