# httplib is the compiled Debian library: no CMake config, only cpp-httplib.pc, whose
# -DCPPHTTPLIB_*_SUPPORT defines must reach every file that includes httplib.h (they
# change its classes' layout), hence PUBLIC through the imported target.
file(READ ${PROJECT_SOURCE_DIR}/api/openapi.json QUADGRASP_OPENAPI_JSON)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/api/openapi.json)
configure_file(openapi_document.cc.in ${CMAKE_CURRENT_BINARY_DIR}/openapi_document.cc @ONLY)
# The viewer (viewer_assets.h): its page and script, and Debian's three.js r111
# (libjs-three, scripts/install-deps.sh), compiled in.
set(QUADGRASP_THREE_DIR /usr/share/javascript/three CACHE PATH
    "three.js r111 for the viewer (Debian libjs-three): three.min.js, examples/js/controls/")
set(viewer_files ${CMAKE_CURRENT_SOURCE_DIR}/viewer/index.html
    ${CMAKE_CURRENT_SOURCE_DIR}/viewer/viewer.js ${CMAKE_CURRENT_SOURCE_DIR}/viewer/login.html
    ${CMAKE_CURRENT_SOURCE_DIR}/viewer/login.js)
file(READ ${CMAKE_CURRENT_SOURCE_DIR}/viewer/index.html QUADGRASP_VIEWER_HTML)
file(READ ${CMAKE_CURRENT_SOURCE_DIR}/viewer/viewer.js QUADGRASP_VIEWER_JS)
file(READ ${CMAKE_CURRENT_SOURCE_DIR}/viewer/login.html QUADGRASP_LOGIN_HTML)
file(READ ${CMAKE_CURRENT_SOURCE_DIR}/viewer/login.js QUADGRASP_LOGIN_JS)
set(three_js ${QUADGRASP_THREE_DIR}/three.min.js)
set(orbit_js ${QUADGRASP_THREE_DIR}/examples/js/controls/OrbitControls.js)
if(EXISTS ${three_js} AND EXISTS ${orbit_js})
  file(READ ${three_js} QUADGRASP_THREE_JS)
  file(READ ${orbit_js} QUADGRASP_ORBIT_JS)
  # The page is written against r111 (bookworm's 111+dfsg1-3): say so if another is found.
  string(FIND "${QUADGRASP_THREE_JS}" "REVISION=\"111\"" revision_at)
  if(revision_at EQUAL -1)
    message(WARNING "${three_js} is not three.js r111: the viewer is written against r111")
  endif()
  list(APPEND viewer_files ${three_js} ${orbit_js})
else()
  message(WARNING "three.js not found in ${QUADGRASP_THREE_DIR} (Debian libjs-three): "
                  "GET /viewer will answer 503")
  set(QUADGRASP_THREE_JS "")
  set(QUADGRASP_ORBIT_JS "")
endif()
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${viewer_files})
configure_file(viewer_assets.cc.in ${CMAKE_CURRENT_BINARY_DIR}/viewer_assets.cc @ONLY)
file(GLOB http_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
add_library(quadgrasp_http STATIC ${http_sources} ${CMAKE_CURRENT_BINARY_DIR}/openapi_document.cc
            ${CMAKE_CURRENT_BINARY_DIR}/viewer_assets.cc)
target_link_libraries(quadgrasp_http PUBLIC quadgrasp_service PkgConfig::HTTPLIB PRIVATE OpenSSL::Crypto)
target_compile_definitions(quadgrasp_http PRIVATE QUADGRASP_VERSION="${PROJECT_VERSION}")
target_precompile_headers(quadgrasp_http REUSE_FROM quadgrasp_api)
