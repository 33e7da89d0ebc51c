// Running one quadgrasp-import worker process on one buffer (import_mesh()'s step 3).
//
// The worker is taken from a pool of workers started ahead (import_worker_pool.h), or
// else started with posix_spawn for this call; either way it serves this one buffer
// and exits. It is fed the request on its standard input while its reply is read from
// its standard output (one poll loop, so neither side blocks on a full pipe), killed
// with SIGKILL at the wall-clock limit (counted from the hand-over for a pooled worker,
// from the spawn otherwise) and always reaped. How it ended becomes one readable
// InputError: its own error reply, a crash signal, an exhausted memory or CPU limit,
// or the timeout.
//
// Thread-safe: each call has its own descriptors and child. The caller's process must
// not have SIGCHLD set to SIG_IGN (the child could then not be waited for). Every
// descriptor is opened O_CLOEXEC and the child closes all descriptors above 2, so a
// worker inherits none of the server's sockets; writes use MSG_NOSIGNAL, so a worker
// that exits early costs no SIGPIPE. The worker gets an empty environment (but for
// LD_LIBRARY_PATH): nothing secret in the server's environment reaches the parser. A
// worker started here dies if the calling thread exits before the call returns
// (import_worker_process.h); a call does not return before its worker is reaped.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "core/import/import_worker_process.h"
#include "core/import/mesh_import.h"

namespace quadgrasp {

// options.worker_path, else $QUADGRASP_IMPORT_WORKER, else the quadgrasp-import beside
// the running executable (/proc/self/exe).
std::string find_import_worker(const std::string& configured_path);

// What a worker for imports under `limits` is started with: the CPU limit is the
// wall-clock limit rounded up to whole seconds (RLIMIT_CPU's unit), at least 1.
import_worker::WorkerLimits import_worker_limits(const ImportLimits& limits,
                                                 const std::string& worker_path);

// The triangles of `bytes` as the worker read them: 3 corners per triangle, in the
// file's unit, node transforms applied. Throws InputError for anything the input
// caused; std::runtime_error if the worker cannot be started or exits without
// answering (a broken installation, not the client's fault). Fills the worker_* fields
// of *stats (if given) even when it throws. `pool` may be null: a worker of its own.
std::vector<Eigen::Vector3d> run_import_worker(std::string_view bytes, MeshFormat format,
                                               const ImportLimits& limits,
                                               const std::string& worker_path,
                                               ImportWorkerPool* pool, ImportStats* stats);

}  // namespace quadgrasp
