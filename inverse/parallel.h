// The batch subcommands' threads (capfit fit --jobs, capfit sweep --jobs): items 0..n-1 handed
// out in increasing order to `jobs` threads (the caller's among them), each item to exactly one
// thread, as threads become free. The body synchronises what it shares; the caller puts results
// back in item order, so output does not depend on which thread finished first.
#ifndef CAPFIT_INVERSE_PARALLEL_H_
#define CAPFIT_INVERSE_PARALLEL_H_

#include <algorithm>
#include <atomic>
#include <cstddef>
#include <functional>
#include <thread>
#include <vector>

// Runs body(i) for every i in [0, n) on min(jobs, n) threads; returns when all are done.
inline void ParallelFor(std::size_t n, int jobs, const std::function<void(std::size_t)>& body) {
  std::atomic<std::size_t> next{0};
  const auto worker = [&]() {
    for (std::size_t i = next++; i < n; i = next++) body(i);
  };
  const std::size_t count = std::min(static_cast<std::size_t>(std::max(jobs, 1)), n);
  std::vector<std::thread> threads;
  for (std::size_t t = 1; t < count; ++t) threads.emplace_back(worker);
  worker();
  for (std::thread& t : threads) t.join();
}

#endif  // CAPFIT_INVERSE_PARALLEL_H_
