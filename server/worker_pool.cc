#include "server/worker_pool.h"

#include <algorithm>
#include <exception>

#include "absl/status/status.h"
#include "absl/strings/str_cat.h"

namespace palletplan {

WorkerPool::WorkerPool(int threads, int capacity) : capacity_(std::max(1, capacity)) {
  threads = std::max(1, threads);
  threads_.reserve(threads);
  for (int i = 0; i < threads; ++i) threads_.emplace_back([this] { WorkerLoop(); });
}

WorkerPool::~WorkerPool() {
  {
    std::lock_guard<std::mutex> lock(mu_);
    closed_ = true;
    stopping_ = true;
  }
  work_.notify_all();
  for (std::thread& t : threads_) t.join();
}

absl::StatusOr<std::future<void>> WorkerPool::Submit(std::function<void()> task,
                                                     std::chrono::milliseconds wait) {
  std::unique_lock<std::mutex> lock(mu_);
  const bool room = room_.wait_for(lock, wait, [this]() ABSL_EXCLUSIVE_LOCKS_REQUIRED(mu_) {
    return closed_ || admitted_ < capacity_;
  });
  if (closed_) return absl::UnavailableError("server is shutting down");
  if (!room) {
    return absl::ResourceExhaustedError(
        absl::StrCat("all ", capacity_, " plan slots busy for ", wait.count(), " ms"));
  }
  ++admitted_;
  Task& queued = queue_.emplace_back();
  queued.fn = std::move(task);
  std::future<void> done = queued.done.get_future();
  lock.unlock();
  work_.notify_one();
  return done;
}

void WorkerPool::Close() {
  {
    std::lock_guard<std::mutex> lock(mu_);
    closed_ = true;
  }
  room_.notify_all();
}

void WorkerPool::WaitIdle() {
  std::unique_lock<std::mutex> lock(mu_);
  room_.wait(lock, [this]() ABSL_EXCLUSIVE_LOCKS_REQUIRED(mu_) { return admitted_ == 0; });
}

int WorkerPool::admitted() const {
  std::lock_guard<std::mutex> lock(mu_);
  return admitted_;
}

void WorkerPool::WorkerLoop() {
  for (;;) {
    Task task;
    {
      std::unique_lock<std::mutex> lock(mu_);
      work_.wait(lock, [this]() ABSL_EXCLUSIVE_LOCKS_REQUIRED(mu_) {
        return stopping_ || !queue_.empty();
      });
      if (queue_.empty()) return;  // stopping, nothing left
      task = std::move(queue_.front());
      queue_.pop_front();
    }
    std::exception_ptr error;
    try {
      task.fn();
    } catch (...) {
      error = std::current_exception();
    }
    {
      std::lock_guard<std::mutex> lock(mu_);
      --admitted_;
    }
    room_.notify_all();  // a submitter waiting for room, or WaitIdle
    if (error) {
      task.done.set_exception(error);
    } else {
      task.done.set_value();
    }
  }
}

}  // namespace palletplan
