#pragma once
// Independent rows on several threads (internal): the regions of an ICR, the grasps of a batch.

#include <algorithm>
#include <atomic>
#include <cstddef>
#include <exception>
#include <thread>
#include <vector>

namespace certgrasp::internal {

/// Workers for `rows` rows when `threads` are asked for (0: all cores): at least 1, at most rows.
inline std::size_t worker_count(std::size_t rows, int threads) {
  const std::size_t asked =
      threads > 0 ? static_cast<std::size_t>(threads) : std::max(1u, std::thread::hardware_concurrency());
  return std::max<std::size_t>(1, std::min(rows, asked));
}

/// Calls row(i) for every i < n on `workers` threads (the caller's among them), rows taken in
/// order. After an exception no new row starts; when all workers have stopped, the exception of
/// the lowest row is rethrown.
template <class Row>
void parallel_rows(std::size_t n, std::size_t workers, Row&& row) {
  std::vector<std::exception_ptr> errors(n);
  std::atomic<std::size_t> next{0};
  std::atomic<bool> failed{false};
  auto work = [&] {
    for (std::size_t i = next++; i < n && !failed; i = next++) {
      try {
        row(i);
      } catch (...) {
        errors[i] = std::current_exception();
        failed = true;
      }
    }
  };
  std::vector<std::thread> pool;
  for (std::size_t t = 1; t < workers; ++t) pool.emplace_back(work);
  work();
  for (auto& t : pool) t.join();
  for (const auto& e : errors)
    if (e) std::rethrow_exception(e);
}

}  // namespace certgrasp::internal
