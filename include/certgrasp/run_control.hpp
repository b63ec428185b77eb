#pragma once
/// @file
/// Stopping a long computation and watching it: a cancellation token and a progress callback,
/// bundled in RunControl, the optional last argument of the hull engines, the qualities, the
/// independent contact regions and the synthesis.
///
/// Polling. The library polls the token in its loops: per point inserted into the exact hull,
/// per point qhull adds to its hull (through qhull's 'TF1' progress reports; the only way into
/// a qhull run), per row of the exact affine rank, per proposed simplex of the boundary
/// certificate (docs/design.md section 3), per point tested in region growing (section 4) and
/// per evaluation of the synthesis. After request_stop() the computation throws Cancelled at its
/// next poll, so the stop latency is the longest step between two polls (one qhull point
/// insertion at worst; docs/robustness.md gives measured values). The library writes nothing, so
/// a cancelled call leaves nothing half-written; its partial results are discarded.
///
/// Determinism. Polling only reads: a run that is not cancelled returns exactly what it returns
/// without a RunControl.
///
/// Threads. A token is shared by its copies; request_stop() may be called from any thread and
/// from a signal handler (a lock-free atomic store). The progress callback is called on the
/// computing threads, one call at a time (the independent contact regions serialise the calls
/// of their worker threads); an exception it throws propagates out of the computation.

#include <atomic>
#include <cstddef>
#include <functional>
#include <memory>
#include <optional>
#include <string_view>

namespace certgrasp {

/// A stop request shared by all copies of the token (a shared atomic flag).
class CancellationToken {
public:
  CancellationToken() : flag_(std::make_shared<std::atomic<bool>>(false)) {}
  /// Asks every computation polling this token to stop. Async-signal-safe (lock-free store).
  void request_stop() const noexcept { flag_->store(true, std::memory_order_relaxed); }
  bool stop_requested() const noexcept { return flag_->load(std::memory_order_relaxed); }

private:
  static_assert(std::atomic<bool>::is_always_lock_free, "request_stop must be async-signal-safe");
  std::shared_ptr<std::atomic<bool>> flag_;
};

/// Progress of one stage of a computation: its name ("certificate", "exact hull",
/// "nominal region 2", ...), the work done and the total (0 when not known in advance). Within a
/// stage `done` never decreases and stays below a known total; the last call of a stage, and only
/// it, has done == total == the final count (the announced total unless the stage ended early, as
/// a search cut by its time budget). A stage may run more than once in one computation (one
/// "certificate" per hull of an ICR); each run ends with its own last call.
using ProgressCallback = std::function<void(std::string_view stage, std::size_t done, std::size_t total)>;

/// How a caller controls a long computation; the default (no token, no callback) changes nothing.
struct RunControl {
  std::optional<CancellationToken> token;  ///< polled in the loops; none: never cancelled
  ProgressCallback progress;               ///< called in the loops; empty: no reports
  /// Least time in seconds between two reports of one stage (the last report of a stage is
  /// always made); 0 reports every step.
  double progress_interval = 0.25;

  /// Throws Cancelled when the token's stop was requested.
  void check() const;
};

}  // namespace certgrasp
