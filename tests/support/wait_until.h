// Polls a condition that other threads are about to make true: no sleep, no clock, so
// a test that waits this way cannot pass or fail by timing.
#pragma once

#include <thread>

namespace quadgrasp::testing {

template <class F>
void wait_until(F&& condition) {
  while (!condition()) std::this_thread::yield();
}

}  // namespace quadgrasp::testing
