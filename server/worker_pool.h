// A fixed pool of worker threads with bounded admission: at most `capacity`
// tasks are admitted at once (running or waiting for a thread). A task that
// finds no room waits up to a given time for one, then is refused. This is
// the bound on concurrent plans; gRPC's own threads only wait on it.
//
// Thread safety: every method may be called from any thread.
#pragma once

#include <chrono>
#include <condition_variable>
#include <deque>
#include <functional>
#include <future>
#include <mutex>
#include <thread>
#include <vector>

#include "absl/base/thread_annotations.h"
#include "absl/status/statusor.h"

namespace palletplan {

class WorkerPool {
 public:
  // REQUIRES: threads >= 1, capacity >= 1.
  WorkerPool(int threads, int capacity);
  // Runs the tasks already admitted, then joins the threads.
  ~WorkerPool();
  WorkerPool(const WorkerPool&) = delete;
  WorkerPool& operator=(const WorkerPool&) = delete;

  // Admits `task` when fewer than `capacity` tasks are admitted, waiting up
  // to `wait` for room. The future becomes ready when the task has run and
  // its slot is free again (admitted() no longer counts it); it holds what
  // the task threw.
  // Errors: RESOURCE_EXHAUSTED when no room came within `wait`;
  // UNAVAILABLE after Close().
  absl::StatusOr<std::future<void>> Submit(std::function<void()> task,
                                           std::chrono::milliseconds wait);

  // Refuses new tasks from now on (admitted ones still run).
  void Close();
  // Returns when no task is admitted (every admitted task has run).
  void WaitIdle();

  int admitted() const;  // running + waiting for a thread
  int capacity() const { return capacity_; }

 private:
  void WorkerLoop();

  const int capacity_;
  mutable std::mutex mu_;
  std::condition_variable room_;  // an admitted task finished
  std::condition_variable work_;  // a task was queued, or closing
  struct Task {
    std::function<void()> fn;
    std::promise<void> done;
  };
  std::deque<Task> queue_ ABSL_GUARDED_BY(mu_);
  int admitted_ ABSL_GUARDED_BY(mu_) = 0;
  bool closed_ ABSL_GUARDED_BY(mu_) = false;
  bool stopping_ ABSL_GUARDED_BY(mu_) = false;
  std::vector<std::thread> threads_;
};

}  // namespace palletplan
