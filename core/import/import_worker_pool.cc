// ImportWorkerPool: see import_worker_pool.h.
#include "core/import/import_worker_pool.h"

#include <stdexcept>
#include <utility>
#include <vector>

#include "core/import/import_worker_client.h"

namespace quadgrasp {

using import_worker::Clock;
using import_worker::WorkerProcess;

namespace {

// A worker is ready in ~20 ms; one that takes this long is broken, not slow.
constexpr std::chrono::seconds kReadyTimeout{10};

}  // namespace

ImportWorkerPool::ImportWorkerPool(size_t size, import_worker::WorkerLimits limits)
    : size_(size), limits_(std::move(limits)) {
  if (size_ > 0) thread_ = std::thread([this] { fill(); });
}

ImportWorkerPool::ImportWorkerPool(size_t size, const ImportOptions& options)
    : ImportWorkerPool(
          size, import_worker_limits(options.limits, find_import_worker(options.worker_path))) {}

ImportWorkerPool::~ImportWorkerPool() {
  {
    std::lock_guard lock(mutex_);
    stop_ = true;
  }
  wake_.notify_all();
  if (thread_.joinable()) thread_.join();
  idle_.clear();  // each kills and reaps its worker
}

void ImportWorkerPool::fill() {
  std::unique_lock lock(mutex_);
  for (;;) {
    wake_.wait(lock, [&] { return stop_ || (!paused_ && idle_.size() < size_); });
    if (stop_) return;
    lock.unlock();
    std::unique_ptr<WorkerProcess> worker;
    try {
      worker = std::make_unique<WorkerProcess>(limits_);
      if (!worker->await_ready(Clock::now() + kReadyTimeout, &stop_)) worker.reset();
    } catch (const std::exception&) {
      worker.reset();
    }
    lock.lock();
    if (!worker) {
      if (!stop_) ++failed_starts_;
      paused_ = true;
      continue;
    }
    idle_.push_back(std::move(worker));
    changed_.notify_all();
  }
}

std::unique_ptr<WorkerProcess> ImportWorkerPool::take(const import_worker::WorkerLimits& limits) {
  if (size_ == 0 || limits != limits_) return nullptr;
  std::unique_ptr<WorkerProcess> taken;
  std::vector<std::unique_ptr<WorkerProcess>> dead;  // reaped outside the lock
  {
    std::lock_guard lock(mutex_);
    while (!idle_.empty() && !taken) {
      std::unique_ptr<WorkerProcess> w = std::move(idle_.front());
      idle_.pop_front();
      if (w->idle_and_alive()) {
        taken = std::move(w);
      } else {
        dead.push_back(std::move(w));
        ++found_dead_;
      }
    }
    paused_ = false;
  }
  wake_.notify_all();
  return taken;
}

size_t ImportWorkerPool::idle() const {
  std::lock_guard lock(mutex_);
  return idle_.size();
}

bool ImportWorkerPool::wait_until_full(double seconds) const {
  std::unique_lock lock(mutex_);
  return changed_.wait_for(lock, std::chrono::duration<double>(seconds),
                           [&] { return idle_.size() >= size_; });
}

}  // namespace quadgrasp
