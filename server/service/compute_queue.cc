#include "server/service/compute_queue.h"

#include <string>

#include "server/service/problem.h"

namespace quadgrasp::server {

ComputeQueue::ComputeQueue(int workers, size_t queue_capacity)
    : pool_(workers), capacity_(queue_capacity) {}

void ComputeQueue::admit() {
  const size_t limit = size_t(pool_.size()) + capacity_;
  if (admitted_.fetch_add(1) >= limit) {
    admitted_.fetch_sub(1);
    throw Overloaded("all " + std::to_string(pool_.size()) + " compute workers are busy and " +
                     std::to_string(capacity_) + " jobs are waiting: retry later");
  }
  waiting_.fetch_add(1);
}

void ComputeQueue::started() {
  waiting_.fetch_sub(1);
  running_.fetch_add(1);
}

void ComputeQueue::finished() {
  running_.fetch_sub(1);
  admitted_.fetch_sub(1);
}

}  // namespace quadgrasp::server
