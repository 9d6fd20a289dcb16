// Cooperative stop for long computations (planner, replay): a deadline and/or
// a cancel flag that the computation polls. Thread-safe.
#pragma once

#include <atomic>
#include <chrono>
#include <memory>

namespace palletplan {

enum class StopReason { kNone, kCancelled, kDeadline };

class StopSource;

// A cheap, copyable view of a StopSource. A default-constructed token never
// stops. Polling is lock-free; the computation should poll it at least every
// few milliseconds so that a stop takes effect within 100 ms.
class StopToken {
 public:
  using Clock = std::chrono::steady_clock;
  StopToken() = default;

  // The reason to stop now, or kNone to go on.
  StopReason Poll() const {
    if (!state_) return StopReason::kNone;
    if (state_->cancelled.load(std::memory_order_relaxed)) return StopReason::kCancelled;
    if (state_->has_deadline && Clock::now() >= state_->deadline) return StopReason::kDeadline;
    return StopReason::kNone;
  }
  bool stop_requested() const { return Poll() != StopReason::kNone; }

 private:
  friend class StopSource;
  struct State {
    std::atomic<bool> cancelled{false};
    bool has_deadline = false;  // fixed at construction of the source
    Clock::time_point deadline{};
  };
  explicit StopToken(std::shared_ptr<const State> s) : state_(std::move(s)) {}
  std::shared_ptr<const State> state_;
};

// Owner side: hands out tokens, requests cancellation.
class StopSource {
 public:
  StopSource() : state_(std::make_shared<StopToken::State>()) {}
  explicit StopSource(StopToken::Clock::time_point deadline) : StopSource() {
    state_->has_deadline = true;
    state_->deadline = deadline;
  }
  StopToken token() const { return StopToken(state_); }
  void RequestStop() { state_->cancelled.store(true, std::memory_order_relaxed); }

 private:
  std::shared_ptr<StopToken::State> state_;
};

inline const char* StopReasonName(StopReason r) {
  switch (r) {
    case StopReason::kNone: return "NONE";
    case StopReason::kCancelled: return "CANCELLED";
    case StopReason::kDeadline: return "DEADLINE_EXCEEDED";
  }
  return "NONE";
}

}  // namespace palletplan
