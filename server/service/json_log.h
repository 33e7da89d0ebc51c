// The server's log: one JSON object per line on standard error (DESIGN §2: one line per
// request with request id, route, status, ms, mesh id, cache hit; plus start and stop
// events). Each line goes out in one write(2), so lines from concurrent threads never
// interleave. Thread-safe.
#pragma once

#include "api/json_geometry.h"

namespace quadgrasp::server {

// Adds "ts" (UTC, ISO 8601 with milliseconds) in front of the fields and writes the line.
void log_json(const api::Json& fields);

}  // namespace quadgrasp::server
