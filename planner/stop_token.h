// Cooperative stop for long computations (planner, replay): a std::stop_token
// plus an optional deadline. The computation polls the token (one atomic load
// and, with a deadline, one clock read); the owner requests a stop through
// the std::stop_source, and a source made with Linked() is stopped by its
// parent's stop through a std::stop_callback (no thread, no polling loop).
//
// Thread safety: every method may be called from any thread.
#pragma once

#include <chrono>
#include <functional>
#include <memory>
#include <optional>
#include <stop_token>

namespace palletplan {

enum class StopReason { kNone, kCancelled, kDeadline };

class StopSource;

// A cheap, copyable view of a StopSource. A default-constructed token never
// stops. The computation should poll it at least every few milliseconds so
// that a stop takes effect within 100 ms.
class StopToken {
 public:
  using Clock = std::chrono::steady_clock;
  StopToken() = default;

  // The reason to stop now, or kNone to go on. A requested stop wins over a
  // deadline that has also passed.
  StopReason Poll() const {
    if (token_.stop_requested()) return StopReason::kCancelled;
    if (deadline_ && Clock::now() >= *deadline_) return StopReason::kDeadline;
    return StopReason::kNone;
  }
  bool stop_requested() const { return Poll() != StopReason::kNone; }

  // The requested-stop part, e.g. for a std::stop_callback of one's own.
  const std::stop_token& std_token() const { return token_; }
  std::optional<Clock::time_point> deadline() const { return deadline_; }

 private:
  friend class StopSource;
  StopToken(std::stop_token token, std::optional<Clock::time_point> deadline)
      : token_(std::move(token)), deadline_(deadline) {}
  std::stop_token token_;
  std::optional<Clock::time_point> deadline_;
};

// Owner side: hands out tokens, requests the stop. Copies share one stop.
class StopSource {
 public:
  using Clock = StopToken::Clock;
  StopSource() : state_(std::make_shared<State>()) {}
  explicit StopSource(Clock::time_point deadline) : StopSource() { state_->deadline = deadline; }

  // A source that also stops when `parent` is stopped (a std::stop_callback
  // forwards the request) and whose deadline is the earlier of `deadline`
  // and the parent's. The link lasts as long as the source (or a copy).
  static StopSource Linked(const StopToken& parent,
                           std::optional<Clock::time_point> deadline = std::nullopt) {
    StopSource s;
    s.state_->deadline = parent.deadline();
    if (deadline && (!s.state_->deadline || *deadline < *s.state_->deadline)) {
      s.state_->deadline = deadline;
    }
    std::stop_source child = s.state_->source;
    s.state_->link.emplace(parent.std_token(), [child]() mutable { child.request_stop(); });
    return s;
  }

  StopToken token() const { return StopToken(state_->source.get_token(), state_->deadline); }
  void RequestStop() { state_->source.request_stop(); }
  bool stop_requested() const { return state_->source.stop_requested(); }

 private:
  struct State {
    std::stop_source source;
    std::optional<Clock::time_point> deadline;
    std::optional<std::stop_callback<std::function<void()>>> link;
  };
  std::shared_ptr<State> state_;
};

inline const char* StopReasonName(StopReason r) {
  static constexpr const char* kNames[] = {"NONE", "CANCELLED", "DEADLINE_EXCEEDED"};
  return kNames[static_cast<int>(r)];
}

}  // namespace palletplan
