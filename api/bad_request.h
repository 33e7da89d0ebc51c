// The one way the request parsers refuse a field: an InputError of kind
// invalid_argument (HTTP 400, the command line's exit 2) with a message that names it.
#pragma once

#include <string>

#include "core/common/errors.h"

namespace quadgrasp::api {

[[noreturn]] inline void bad(const std::string& message) {
  throw InputError(InputErrorKind::invalid_argument, message);
}

}  // namespace quadgrasp::api
