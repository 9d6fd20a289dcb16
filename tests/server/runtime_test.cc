// WorkerPool admission and the StopSource chain the calls and jobs use (no
// gRPC; the calls themselves are tested end to end in palletd_test).
#include <atomic>
#include <chrono>
#include <future>
#include <thread>

#include "gtest/gtest.h"
#include "planner/stop_token.h"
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

// Work that runs until its token says stop; returns why it stopped.
StopReason RunUntilStopped(StopToken stop) {
  while (stop.Poll() == StopReason::kNone) std::this_thread::sleep_for(1ms);
  return stop.Poll();
}

// A call's stop (UnaryCall) is a StopSource with the call's deadline; a job
// or a time limit chains onto it with StopSource::Linked.
TEST(StopSource, TheDeadlineStopsTheWorkAsDeadline) {
  StopSource call(StopToken::Clock::now() + 30ms);
  EXPECT_EQ(RunUntilStopped(call.token()), StopReason::kDeadline);
}

TEST(StopSource, ARequestStopsTheWorkAsCancelled) {
  StopSource call;
  std::thread canceller([&] {
    std::this_thread::sleep_for(30ms);
    call.RequestStop();
  });
  EXPECT_EQ(RunUntilStopped(call.token()), StopReason::kCancelled);
  canceller.join();
}

TEST(StopSource, ALinkedSourceStopsWithItsParentAtOnce) {
  StopSource server;
  const StopSource job = StopSource::Linked(server.token());
  const StopToken token = job.token();
  EXPECT_FALSE(token.stop_requested());
  server.RequestStop();  // the callback runs here, on this thread
  EXPECT_EQ(token.Poll(), StopReason::kCancelled);
}

TEST(StopSource, ALinkedSourceTakesTheEarlierDeadline) {
  const auto now = StopToken::Clock::now();
  StopSource call(now + 10h);
  EXPECT_EQ(StopSource::Linked(call.token(), now + 30ms).token().deadline(), now + 30ms);
  EXPECT_EQ(StopSource::Linked(call.token(), now + 20h).token().deadline(), now + 10h);
  EXPECT_EQ(StopSource::Linked(StopToken(), std::nullopt).token().deadline(), std::nullopt);
  // The time limit stops the work as a deadline, the parent stays running.
  const StopSource limited = StopSource::Linked(call.token(), now + 30ms);
  EXPECT_EQ(RunUntilStopped(limited.token()), StopReason::kDeadline);
  EXPECT_FALSE(call.token().stop_requested());
}

TEST(StopSource, AStopOfTheChildDoesNotStopTheParent) {
  StopSource parent;
  StopSource child = StopSource::Linked(parent.token());
  child.RequestStop();
  EXPECT_TRUE(child.token().stop_requested());
  EXPECT_FALSE(parent.token().stop_requested());
}

}  // namespace
}  // namespace palletplan
