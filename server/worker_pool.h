// A fixed pool of worker threads behind a bounded, fair queue. This is the
// bound on concurrent plans (and, in a second pool, on the job RPCs' store
// work); gRPC's own threads never wait on it.
//
// Admission never blocks: Submit either queues the task or refuses it at
// once (RESOURCE_EXHAUSTED when `capacity` tasks are admitted, running or
// queued, or when the client has `per_client` tasks queued; UNAVAILABLE
// after Close). A queued task waits for a worker until its `give_up` time
// (then `reject` gets RESOURCE_EXHAUSTED) or its `deadline` (then
// DEADLINE_EXCEEDED), answered by the pool's timer thread at that time.
//
// Fairness: each client has its own FIFO; a free worker takes the next
// client in round-robin order, so a client with many queued calls waits for
// its turn and another client's single call is not starved behind them.
//
// Exactly one of a task's `run` (on a worker) and `reject` (on the timer
// thread, or in Close) is called, once.
//
// Thread safety: every method may be called from any thread.
#pragma once

#include <chrono>
#include <condition_variable>
#include <deque>
#include <functional>
#include <map>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "absl/base/thread_annotations.h"
#include "absl/status/status.h"

namespace palletplan {

class WorkerPool {
 public:
  using Clock = std::chrono::steady_clock;

  struct Task {
    std::function<void()> run;
    std::function<void(absl::Status)> reject;
    // Waiting ends at the earlier of these; nullopt = never.
    std::optional<Clock::time_point> give_up;   // -> RESOURCE_EXHAUSTED
    std::optional<Clock::time_point> deadline;  // -> DEADLINE_EXCEEDED
  };

  // REQUIRES: threads >= 1, capacity >= 1, per_client >= 1. `what` names the
  // work in messages ("plan", "store").
  WorkerPool(int threads, int capacity, int per_client, std::string what = "plan");
  // Close(), then runs the tasks already running, and joins the threads.
  ~WorkerPool();
  WorkerPool(const WorkerPool&) = delete;
  WorkerPool& operator=(const WorkerPool&) = delete;

  // Queues `task` for `client`. Errors (the task is then dropped, neither of
  // its functions called): RESOURCE_EXHAUSTED (the pool or the client's share
  // is full), UNAVAILABLE after Close().
  absl::Status Submit(const std::string& client, Task task);

  // Refuses new tasks from now on and rejects every queued task with
  // UNAVAILABLE (on the calling thread); running tasks go on.
  void Close();
  // Returns when no task is admitted (running or queued), or at `until`;
  // true when idle.
  bool WaitIdle(std::optional<Clock::time_point> until = std::nullopt);

  int admitted() const;  // running + queued
  int running() const;
  int capacity() const { return capacity_; }
  int per_client() const { return per_client_; }

 private:
  struct Queued {
    Task task;
    uint64_t id = 0;
    Clock::time_point queued_at;
  };
  void WorkerLoop();
  void TimerLoop();
  // The next task in round-robin order, or nullopt.
  std::optional<Queued> PopNext() ABSL_EXCLUSIVE_LOCKS_REQUIRED(mu_);

  const int capacity_;
  const int per_client_;
  const std::string what_;
  mutable std::mutex mu_;
  std::condition_variable work_;   // a task was queued, or closing
  std::condition_variable timer_;  // a task was queued, or closing
  std::condition_variable idle_;   // a task finished or was rejected
  std::map<std::string, std::deque<Queued>> queues_ ABSL_GUARDED_BY(mu_);
  std::string last_client_ ABSL_GUARDED_BY(mu_);  // round robin: served last
  int queued_ ABSL_GUARDED_BY(mu_) = 0;
  int running_ ABSL_GUARDED_BY(mu_) = 0;
  uint64_t next_id_ ABSL_GUARDED_BY(mu_) = 0;
  bool closed_ ABSL_GUARDED_BY(mu_) = false;
  bool stopping_ ABSL_GUARDED_BY(mu_) = false;
  std::vector<std::thread> threads_;
  std::thread timer_thread_;
};

}  // namespace palletplan
