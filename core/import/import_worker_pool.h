// A few quadgrasp-import workers started ahead of the imports that will use them.
//
// Starting a worker (posix_spawn, exec, the dynamic loading of assimp and its libraries)
// costs ~20 ms, most of a small mesh's import. The pool keeps `size` workers exec'd,
// loaded, limited and blocked reading their request header (import_worker_protocol.h),
// so that an import only sends its bytes. Isolation is what a worker of its own gets:
// each pooled worker serves one request and exits, it is never reused; the same limits,
// environment and descriptors (import_worker_process.h). take() wakes the pool's thread,
// which starts a replacement beside the import.
//
// A worker's memory and CPU limits are fixed on its command line when it starts, so the
// pool serves only imports with its WorkerLimits; take() with other limits gets nothing
// and the import starts its own worker. A worker that died while it sat idle (killed,
// the OOM killer) is found by take(), reaped and replaced, never handed out (one killed
// in the microseconds between that check and the hand-over fails its import as a
// worker killed while parsing would). A worker that cannot be started or never becomes
// ready is not retried until the next take(), so a broken installation costs one
// attempt per import, not a busy loop.
//
// The import's wall-clock limit counts from take(), not from the worker's start. Its CPU
// limit (RLIMIT_CPU) counts from exec, as for a worker of its own: the ~20 ms of loading
// count against a limit of whole seconds.
//
// Thread-safe. The destructor kills and reaps the idle workers and joins the thread.
// Destroy the pool only after the imports that took workers from it returned: the
// pool's thread started them, and a worker dies with its parent thread.
#pragma once

#include <atomic>
#include <condition_variable>
#include <cstddef>
#include <deque>
#include <memory>
#include <mutex>
#include <thread>

#include "core/import/import_worker_process.h"
#include "core/import/mesh_import.h"

namespace quadgrasp {

class ImportWorkerPool {
 public:
  // Starts filling at once, on its own thread. size 0 keeps no worker and no thread.
  ImportWorkerPool(size_t size, import_worker::WorkerLimits limits);
  // Workers for imports made with `options` (its worker path and limits).
  ImportWorkerPool(size_t size, const ImportOptions& options);
  ImportWorkerPool(const ImportWorkerPool&) = delete;  // owns processes and a thread
  ImportWorkerPool& operator=(const ImportWorkerPool&) = delete;
  ~ImportWorkerPool();

  // A ready worker started with `limits`, its ReadyNotice read, or null when none is
  // idle or the limits differ. Unless they differ, wakes the pool's thread: it starts a
  // replacement (or tries again after a failed start) in the background.
  std::unique_ptr<import_worker::WorkerProcess> take(const import_worker::WorkerLimits& limits);

  size_t size() const { return size_; }
  const import_worker::WorkerLimits& limits() const { return limits_; }
  size_t idle() const;
  // Since construction: workers found dead while idle, and starts that failed.
  size_t found_dead() const { return found_dead_.load(); }
  size_t failed_starts() const { return failed_starts_.load(); }
  // Waits until `size` workers are idle (start-up, tests). False on timeout.
  bool wait_until_full(double seconds) const;

 private:
  void fill();

  const size_t size_;
  const import_worker::WorkerLimits limits_;
  mutable std::mutex mutex_;
  std::condition_variable wake_;             // for the thread: a take(), or the end
  mutable std::condition_variable changed_;  // for wait_until_full()
  std::deque<std::unique_ptr<import_worker::WorkerProcess>> idle_;
  bool paused_ = false;  // the last start failed: wait for a take()
  std::atomic<bool> stop_{false};
  std::atomic<size_t> found_dead_{0}, failed_starts_{0};
  std::thread thread_;  // last: it uses everything above
};

}  // namespace quadgrasp
