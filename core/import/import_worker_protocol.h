// The pipe protocol between import_mesh() and the quadgrasp-import worker.
//
// Command line: quadgrasp-import --format=FMT --input-bytes=N --max-faces=N
//   --memory-bytes=N --cpu-seconds=N   (FMT as parse_mesh_format() reads it)
// Standard input: exactly input-bytes bytes of the mesh file, then EOF.
// Standard output: one reply, in the host's byte order (both ends are the same build
// on the same machine):
//   ReplyHeader
//   ok:    triangles x 9 doubles (x y z of the three corners, in the file's unit,
//          node transforms applied), triangles <= max-faces
//   error: message_bytes bytes of one readable line, message_bytes <= kMaxMessageBytes
//   ReplyTrailer
// The trailer proves the worker finished writing; a reply without it (the worker
// died) is not used. Exit status 0 after an ok reply, kErrorExitStatus after an error
// reply.
#pragma once

#include <cstddef>
#include <cstdint>

namespace quadgrasp::import_worker {

inline constexpr uint32_t kMagic = 0x52494751;         // "QGIR"
inline constexpr uint32_t kTrailerMagic = 0x444e4551;  // "QEND"
inline constexpr uint32_t kVersion = 1;
inline constexpr uint64_t kMaxMessageBytes = 4096;
inline constexpr int kErrorExitStatus = 2;

enum class Status : uint32_t {
  ok = 0,
  malformed = 1,      // the bytes are not a mesh assimp can read (message says why)
  too_large = 2,      // more triangles than max-faces, or more input than input-bytes
  out_of_memory = 3,  // an allocation failed under the memory-bytes address-space limit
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

static_assert(sizeof(ReplyHeader) == 32 && sizeof(ReplyTrailer) == 16);
inline constexpr size_t kBytesPerTriangle = 9 * sizeof(double);

}  // namespace quadgrasp::import_worker
