#include "server/worker_pool.h"

#include <algorithm>

#include "absl/strings/str_cat.h"

namespace palletplan {

WorkerPool::WorkerPool(int threads, int capacity, int per_client, std::string what)
    : capacity_(std::max(1, capacity)),
      per_client_(std::max(1, per_client)),
      what_(std::move(what)) {
  threads = std::max(1, threads);
  threads_.reserve(threads);
  for (int i = 0; i < threads; ++i) threads_.emplace_back([this] { WorkerLoop(); });
  timer_thread_ = std::thread([this] { TimerLoop(); });
}

WorkerPool::~WorkerPool() {
  Close();
  {
    std::lock_guard<std::mutex> lock(mu_);
    stopping_ = true;
  }
  work_.notify_all();
  timer_.notify_all();
  for (std::thread& t : threads_) t.join();
  timer_thread_.join();
}

absl::Status WorkerPool::Submit(const std::string& client, Task task) {
  {
    std::lock_guard<std::mutex> lock(mu_);
    if (closed_) return absl::UnavailableError("palletd is shutting down");
    if (queued_ + running_ >= capacity_) {
      return absl::ResourceExhaustedError(absl::StrCat(
          "palletd is full: ", running_, " ", what_, "s running and ", queued_,
          " queued (at most ", capacity_, " at once); retry later"));
    }
    std::deque<Queued>& q = queues_[client];
    if (static_cast<int>(q.size()) >= per_client_) {
      return absl::ResourceExhaustedError(absl::StrCat(
          "this client has ", q.size(), " ", what_, " calls queued already (at most ",
          per_client_, "); retry when one has ended"));
    }
    q.push_back(Queued{std::move(task), ++next_id_, Clock::now()});
    ++queued_;
  }
  work_.notify_one();
  timer_.notify_one();
  return absl::OkStatus();
}

std::optional<WorkerPool::Queued> WorkerPool::PopNext() {
  if (queues_.empty()) return std::nullopt;
  // The first client after the one served last, wrapping around.
  auto it = queues_.upper_bound(last_client_);
  if (it == queues_.end()) it = queues_.begin();
  last_client_ = it->first;
  Queued next = std::move(it->second.front());
  it->second.pop_front();
  if (it->second.empty()) queues_.erase(it);
  --queued_;
  return next;
}

void WorkerPool::Close() {
  std::vector<Queued> refused;
  {
    std::lock_guard<std::mutex> lock(mu_);
    closed_ = true;
    while (std::optional<Queued> q = PopNext()) refused.push_back(std::move(*q));
  }
  for (Queued& q : refused) {
    q.task.reject(absl::UnavailableError("palletd is shutting down: the call was still queued"));
  }
  idle_.notify_all();
  timer_.notify_all();
}

bool WorkerPool::WaitIdle(std::optional<Clock::time_point> until) {
  std::unique_lock<std::mutex> lock(mu_);
  auto idle = [this]() ABSL_EXCLUSIVE_LOCKS_REQUIRED(mu_) { return queued_ + running_ == 0; };
  if (!until) {
    idle_.wait(lock, idle);
    return true;
  }
  return idle_.wait_until(lock, *until, idle);
}

int WorkerPool::admitted() const {
  std::lock_guard<std::mutex> lock(mu_);
  return queued_ + running_;
}

int WorkerPool::running() const {
  std::lock_guard<std::mutex> lock(mu_);
  return running_;
}

void WorkerPool::WorkerLoop() {
  for (;;) {
    Queued task;
    {
      std::unique_lock<std::mutex> lock(mu_);
      work_.wait(lock, [this]() ABSL_EXCLUSIVE_LOCKS_REQUIRED(mu_) {
        return stopping_ || queued_ > 0;
      });
      std::optional<Queued> next = PopNext();
      if (!next) return;  // stopping, nothing queued
      task = std::move(*next);
      ++running_;
    }
    task.task.run();
    {
      std::lock_guard<std::mutex> lock(mu_);
      --running_;
    }
    idle_.notify_all();
  }
}

void WorkerPool::TimerLoop() {
  std::unique_lock<std::mutex> lock(mu_);
  while (!stopping_) {
    // Expire what is due; find the next time something is.
    const Clock::time_point now = Clock::now();
    std::optional<Clock::time_point> next;
    std::vector<std::pair<Queued, absl::Status>> expired;
    for (auto it = queues_.begin(); it != queues_.end();) {
      std::deque<Queued>& q = it->second;
      for (auto t = q.begin(); t != q.end();) {
        const Task& task = t->task;
        std::optional<absl::Status> why;
        if (task.deadline && *task.deadline <= now) {
          why = absl::DeadlineExceededError(absl::StrCat(
              "deadline exceeded while queued for a worker (", running_, " ", what_,
              "s running, ", queued_, " queued)"));
        } else if (task.give_up && *task.give_up <= now) {
          const auto waited =
              std::chrono::duration_cast<std::chrono::milliseconds>(now - t->queued_at);
          why = absl::ResourceExhaustedError(absl::StrCat(
              "no worker free for ", waited.count(), " ms (", running_, " ", what_,
              "s running, ", queued_, " queued); retry later"));
        }
        if (why) {
          expired.emplace_back(std::move(*t), std::move(*why));
          t = q.erase(t);
          --queued_;
          continue;
        }
        for (const auto& when : {task.deadline, task.give_up}) {
          if (when && (!next || *when < *next)) next = *when;
        }
        ++t;
      }
      it = q.empty() ? queues_.erase(it) : std::next(it);
    }
    if (!expired.empty()) {
      lock.unlock();
      for (auto& [q, why] : expired) q.task.reject(why);
      idle_.notify_all();
      lock.lock();
      continue;
    }
    if (next) {
      timer_.wait_until(lock, *next);
    } else {
      timer_.wait(lock);
    }
  }
}

}  // namespace palletplan
