// The client's reading of an import worker's reply (core/import/import_worker_reply.h) on
// arbitrary bytes, as a hostile or broken worker could write them: complete or broken,
// never a crash, and never more triangles than the limit.
//   bytes: [flags: bit 0 = the ready notice was read already] then the worker's output
#include <sys/mman.h>
#include <unistd.h>

#include <cstdint>
#include <cstdlib>

#include "core/import/import_worker_reply.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace quadgrasp::import_worker;
  if (size < 1) return 0;
  constexpr size_t kMaxTriangles = 64;
  const int fd = ::memfd_create("reply", MFD_CLOEXEC);  // read() sees a file as a pipe's bytes
  if (fd < 0) std::abort();
  if (size > 1 && ::write(fd, data + 1, size - 1) != ssize_t(size - 1)) std::abort();
  ::lseek(fd, 0, SEEK_SET);
  ReplyReader reply(kMaxTriangles, data[0] & 1);
  while (reply.read_some(fd)) {
  }
  ::close(fd);
  if (reply.complete()) {
    if (reply.header().status == Status::ok &&
        (reply.corners().size() != 3 * reply.header().triangles ||
         reply.header().triangles > kMaxTriangles))
      std::abort();
    if (reply.header().status != Status::ok && reply.message().size() > kMaxMessageBytes)
      std::abort();
  }
  return 0;
}
