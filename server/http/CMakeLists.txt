# httplib is the compiled Debian library: no CMake config, only cpp-httplib.pc, whose
# -DCPPHTTPLIB_*_SUPPORT defines must reach every file that includes httplib.h (they
# change its classes' layout), hence PUBLIC through the imported target.
file(READ ${PROJECT_SOURCE_DIR}/api/openapi.json QUADGRASP_OPENAPI_JSON)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/api/openapi.json)
configure_file(openapi_document.cc.in ${CMAKE_CURRENT_BINARY_DIR}/openapi_document.cc @ONLY)
file(GLOB http_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
add_library(quadgrasp_http STATIC ${http_sources} ${CMAKE_CURRENT_BINARY_DIR}/openapi_document.cc)
target_link_libraries(quadgrasp_http PUBLIC quadgrasp_service PkgConfig::HTTPLIB PRIVATE OpenSSL::Crypto)
target_compile_definitions(quadgrasp_http PRIVATE QUADGRASP_VERSION="${PROJECT_VERSION}")
target_precompile_headers(quadgrasp_http REUSE_FROM quadgrasp_api)
