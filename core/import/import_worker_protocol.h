// The pipe protocol between import_mesh() and the quadgrasp-import worker.
//
// One request per process: a worker reads one request, replies and exits. It may be
// started long before its request exists (ImportWorkerPool), so its command line holds
// only the limits it sets on itself before it reads a byte:
//   quadgrasp-import --memory-bytes=N --cpu-seconds=N
// Everything about the request comes on standard input. In the host's byte order (both
// ends are the same build on the same machine):
//   worker -> stdout: ReadyNotice, once it is exec'd, linked (assimp loaded) and limited
//   stdin  -> worker: RequestHeader, then exactly input_bytes bytes of the mesh file, EOF
//   worker -> stdout: one reply:
//     ReplyHeader
//     ok:    triangles x 9 doubles (x y z of the three corners, in the file's unit,
//            node transforms applied), triangles <= max_faces
//     error: message_bytes bytes of one readable line, message_bytes <= kMaxMessageBytes
//     ReplyTrailer
// The client may send the request before the ReadyNotice arrives (a worker of its own)
// or after (a pooled worker, whose notice the pool read). The trailer proves the worker
// finished writing; a reply without it (the worker died) is not used. Exit status 0
// after an ok reply, kErrorExitStatus after an error reply, kUsageExitStatus and no
// reply for a bad command line or request header (a mismatched build, not the input),
// 0 and no reply when standard input ends before a request header starts (a pooled
// worker let go).
#pragma once

#include <cstddef>
#include <cstdint>

namespace quadgrasp::import_worker {

inline constexpr uint32_t kMagic = 0x52494751;         // "QGIR"
inline constexpr uint32_t kTrailerMagic = 0x444e4551;  // "QEND"
inline constexpr uint32_t kReadyMagic = 0x59445251;    // "QRDY"
inline constexpr uint32_t kRequestMagic = 0x51524751;  // "QGRQ"
// 2: the request moved from the command line to RequestHeader, and ReadyNotice.
inline constexpr uint32_t kVersion = 2;
inline constexpr uint64_t kMaxMessageBytes = 4096;
inline constexpr int kErrorExitStatus = 2;
inline constexpr int kUsageExitStatus = 64;  // EX_USAGE

enum class Status : uint32_t {
  ok = 0,
  malformed = 1,      // the bytes are not a mesh assimp can read (message says why)
  too_large = 2,      // more triangles than max_faces, or more input than input_bytes
  out_of_memory = 3,  // an allocation failed under the memory-bytes address-space limit
};

struct ReadyNotice {
  uint32_t magic = kReadyMagic;
  uint32_t version = kVersion;
};

struct RequestHeader {
  uint32_t magic = kRequestMagic;
  uint32_t version = kVersion;
  uint32_t format = 0;  // a MeshFormat's value (mesh_import.h)
  uint32_t reserved = 0;
  uint64_t input_bytes = 0;  // exactly this many bytes follow
  uint64_t max_faces = 0;    // more triangles than this: too_large
};

struct ReplyHeader {
  uint32_t magic = kMagic;
  uint32_t version = kVersion;
  Status status = Status::ok;
  uint32_t reserved = 0;
  uint64_t triangles = 0;      // ok: how many triangles follow
  uint64_t message_bytes = 0;  // error: how long the message is
};

struct ReplyTrailer {
  uint32_t magic = kTrailerMagic;
  uint32_t reserved = 0;
  uint64_t peak_rss_bytes = 0;  // the worker's VmHWM after exec (0 if unknown)
};

static_assert(sizeof(ReadyNotice) == 8 && sizeof(RequestHeader) == 32);
static_assert(sizeof(ReplyHeader) == 32 && sizeof(ReplyTrailer) == 16);
inline constexpr size_t kBytesPerTriangle = 9 * sizeof(double);

}  // namespace quadgrasp::import_worker
