// WorkerPool admission and RunStoppable with a fake call (no gRPC).
#include <atomic>
#include <chrono>
#include <future>
#include <thread>

#include "gtest/gtest.h"
#include "server/call_runner.h"
#include "server/worker_pool.h"

namespace palletplan {
namespace {

using namespace std::chrono_literals;

TEST(WorkerPool, AdmitsUpToCapacityThenRefusesWithResourceExhausted) {
  WorkerPool pool(/*threads=*/1, /*capacity=*/2);
  std::promise<void> release;
  std::shared_future<void> gate = release.get_future().share();
  auto first = pool.Submit([gate] { gate.wait(); }, 0ms);
  auto second = pool.Submit([gate] { gate.wait(); }, 0ms);  // waits for the thread
  ASSERT_TRUE(first.ok());
  ASSERT_TRUE(second.ok());
  EXPECT_EQ(pool.admitted(), 2);
  auto third = pool.Submit([] {}, 10ms);
  ASSERT_FALSE(third.ok());
  EXPECT_EQ(third.status().code(), absl::StatusCode::kResourceExhausted);
  release.set_value();
  first->get();
  second->get();
  EXPECT_EQ(pool.admitted(), 0);  // the slot is free once the future is ready
  auto fourth = pool.Submit([] {}, 0ms);
  ASSERT_TRUE(fourth.ok());
  fourth->get();
}

TEST(WorkerPool, AWaitingSubmitGetsTheSlotThatFrees) {
  WorkerPool pool(1, 1);
  std::promise<void> release;
  std::shared_future<void> gate = release.get_future().share();
  auto busy = pool.Submit([gate] { gate.wait(); }, 0ms);
  ASSERT_TRUE(busy.ok());
  auto waiter = std::async(std::launch::async, [&] { return pool.Submit([] {}, 10s); });
  std::this_thread::sleep_for(20ms);
  release.set_value();
  auto admitted = waiter.get();
  ASSERT_TRUE(admitted.ok()) << admitted.status();
  admitted->get();
}

TEST(WorkerPool, ClosedPoolIsUnavailableAndAdmittedTasksStillRun) {
  WorkerPool pool(2, 2);
  std::atomic<bool> ran{false};
  auto task = pool.Submit([&] { ran = true; }, 0ms);
  pool.Close();
  auto refused = pool.Submit([] {}, 0ms);
  ASSERT_FALSE(refused.ok());
  EXPECT_EQ(refused.status().code(), absl::StatusCode::kUnavailable);
  ASSERT_TRUE(task.ok());
  task->get();
  EXPECT_TRUE(ran);
}

class FakeCall : public CallContext {
 public:
  bool IsCancelled() const override {
    return cancelled_ || (deadline_ && Clock::now() >= *deadline_);
  }
  std::optional<Clock::time_point> deadline() const override { return deadline_; }
  std::atomic<bool> cancelled_{false};
  std::optional<Clock::time_point> deadline_;
};

// Work that runs until its token says stop; returns why it stopped.
StopReason RunUntilStopped(StopToken stop) {
  while (stop.Poll() == StopReason::kNone) std::this_thread::sleep_for(1ms);
  return stop.Poll();
}

TEST(RunStoppable, CallDeadlineStopsTheWorkAndIsDeadlineExceeded) {
  WorkerPool pool(1, 1);
  FakeCall call;
  call.deadline_ = CallContext::Clock::now() + 30ms;
  StopReason why = StopReason::kNone;
  const absl::Status s =
      RunStoppable(pool, call, {}, [&](StopToken stop) { why = RunUntilStopped(stop); });
  EXPECT_EQ(s.code(), absl::StatusCode::kDeadlineExceeded);
  EXPECT_EQ(why, StopReason::kDeadline);
}

TEST(RunStoppable, CancelStopsTheWorkAndIsCancelled) {
  WorkerPool pool(1, 1);
  FakeCall call;
  std::thread canceller([&] {
    std::this_thread::sleep_for(30ms);
    call.cancelled_ = true;
  });
  StopReason why = StopReason::kNone;
  const absl::Status s =
      RunStoppable(pool, call, {}, [&](StopToken stop) { why = RunUntilStopped(stop); });
  canceller.join();
  EXPECT_EQ(s.code(), absl::StatusCode::kCancelled);
  EXPECT_EQ(why, StopReason::kCancelled);
}

TEST(RunStoppable, TimeLimitStopsTheWorkWithoutAnError) {
  WorkerPool pool(1, 1);
  FakeCall call;
  RunLimits limits;
  limits.time_limit = 30ms;
  StopReason why = StopReason::kNone;
  const absl::Status s =
      RunStoppable(pool, call, limits, [&](StopToken stop) { why = RunUntilStopped(stop); });
  EXPECT_TRUE(s.ok()) << s;
  EXPECT_EQ(why, StopReason::kDeadline);
}

TEST(RunStoppable, WorkThatFinishesIsOkAndItsResultIsVisible) {
  WorkerPool pool(1, 1);
  FakeCall call;
  int result = 0;
  const absl::Status s = RunStoppable(pool, call, {}, [&](StopToken) { result = 42; });
  EXPECT_TRUE(s.ok());
  EXPECT_EQ(result, 42);
}

TEST(RunStoppable, FullPoolIsResourceExhausted) {
  WorkerPool pool(1, 1);
  std::promise<void> release;
  std::shared_future<void> gate = release.get_future().share();
  auto busy = pool.Submit([gate] { gate.wait(); }, 0ms);
  ASSERT_TRUE(busy.ok());
  FakeCall call;
  RunLimits limits;
  limits.queue_wait = 5ms;
  bool ran = false;
  const absl::Status s = RunStoppable(pool, call, limits, [&](StopToken) { ran = true; });
  EXPECT_EQ(s.code(), absl::StatusCode::kResourceExhausted);
  EXPECT_FALSE(ran);
  release.set_value();
  busy->get();
}

}  // namespace
}  // namespace palletplan
