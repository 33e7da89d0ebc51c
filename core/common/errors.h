// Error types shared by every layer.
//
// InputError is the client's fault: a malformed, hostile or oversized input. The
// command line exits 2 on it and the server answers 4xx; its message is one readable
// line meant for the person who sent the input. Everything else that escapes is a
// bug in quadgrasp (exit 1, HTTP 500).
#pragma once

#include <stdexcept>
#include <string>

namespace quadgrasp {

enum class InputErrorKind {
  malformed,           // the bytes are not a valid mesh of the named format, or the mesh
                       // cannot give what is asked of it (not closed: no volume) (422)
  unsupported_format,  // a format quadgrasp does not read (415)
  too_large,           // over a configured limit on faces, vertices or bytes (413)
  invalid_argument,    // an option is out of range or of the wrong type (400)
};

class InputError : public std::runtime_error {
 public:
  InputError(InputErrorKind kind, const std::string& message)
      : std::runtime_error(message), kind_(kind) {}
  InputErrorKind kind() const { return kind_; }

 private:
  InputErrorKind kind_;
};

}  // namespace quadgrasp
