#pragma once
// One stage of a computation under a RunControl (certgrasp/run_control.hpp): polls the token at
// every step and reports the progress at most every progress_interval seconds, and always at
// the end. Without a token and a callback a step costs two tests of empty members. With a
// callback and an interval the clock is read only every kStepsPerClockRead steps: steps can be
// a few hundred nanoseconds apart, and a clock read at each one slowed the hull certificate by
// about 40 % (measured with an empty callback).

#include <chrono>
#include <cstddef>
#include <string>

#include "certgrasp/run_control.hpp"

namespace certgrasp::internal {

class RunStage {
public:
  /// `total` 0: not known in advance.
  RunStage(const RunControl& control, std::string name, std::size_t total)
      : control_(control), name_(std::move(name)), total_(total) {}

  /// Throws Cancelled when a stop was requested; reports `done` when the interval has passed.
  void step(std::size_t done) {
    control_.check();
    if (!control_.progress) return;
    if (control_.progress_interval > 0 && reported_ && ++since_clock_read_ < kStepsPerClockRead) return;
    since_clock_read_ = 0;
    const auto now = Clock::now();
    if (reported_ && std::chrono::duration<double>(now - last_).count() < control_.progress_interval) return;
    reported_ = true;
    last_ = now;
    control_.progress(name_, done, total_);
  }

  /// Reports the end of the stage: done == total == the final count.
  void finish(std::size_t done) {
    if (control_.progress) control_.progress(name_, done, done);
  }

private:
  using Clock = std::chrono::steady_clock;
  static constexpr unsigned kStepsPerClockRead = 64;
  const RunControl& control_;
  std::string name_;
  std::size_t total_;
  bool reported_ = false;
  unsigned since_clock_read_ = 0;
  Clock::time_point last_{};
};

}  // namespace certgrasp::internal
