// The viewer's files (issue 13), compiled into the binary so that GET /viewer works on
// any machine that runs the service, with nothing to install and no external network:
// server/http/viewer/{index.html, viewer.js} and Debian's three.js r111 (libjs-three:
// three.min.js, examples/js/controls/OrbitControls.js), read by CMake at build time.
// Built without libjs-three, the binary has the viewer's own files but not three.js,
// and GET /viewer says so (503).
#pragma once

#include <string_view>

namespace quadgrasp::server {

struct ViewerAsset {
  std::string_view content_type;
  std::string_view body;
};

// "" is the page (index.html); "login" the key page (login.html, with login.js); else
// viewer.js, three.min.js, OrbitControls.js; null for any other name.
const ViewerAsset* viewer_asset(std::string_view name);

// Whether three.js was found when the binary was built.
bool viewer_has_three();

}  // namespace quadgrasp::server
