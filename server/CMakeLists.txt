# The quadgrasp executable (command line and HTTP server) and the isolated import
# worker it starts for every mesh file.
add_executable(quadgrasp-import import_worker_main.cc)
target_link_libraries(quadgrasp-import PRIVATE quadgrasp_core assimp::assimp)

# The HTTP server, as a library so the tests can link its parts. httplib is the
# compiled Debian library: no CMake config, only cpp-httplib.pc, whose
# -DCPPHTTPLIB_*_SUPPORT defines must reach every file that includes httplib.h
# (they change its classes' layout), hence PUBLIC through the imported target.
file(READ ${PROJECT_SOURCE_DIR}/api/openapi.json QUADGRASP_OPENAPI_JSON)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/api/openapi.json)
configure_file(openapi_document.cc.in ${CMAKE_CURRENT_BINARY_DIR}/openapi_document.cc @ONLY)
add_library(quadgrasp_server STATIC
  api_key.cc
  compute_queue.cc
  config.cc
  http_connection.cc
  http_server.cc
  json_log.cc
  mesh_cache.cc
  metrics.cc
  problem.cc
  service.cc
  shutdown_signal.cc
  ${CMAKE_CURRENT_BINARY_DIR}/openapi_document.cc)
target_link_libraries(quadgrasp_server PUBLIC quadgrasp_api PkgConfig::HTTPLIB CLI11::CLI11 OpenSSL::Crypto)
target_compile_definitions(quadgrasp_server PRIVATE QUADGRASP_VERSION="${PROJECT_VERSION}")

file(GLOB cli_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli_*.cc)
add_executable(quadgrasp main.cc ${cli_sources})
target_link_libraries(quadgrasp PRIVATE quadgrasp_api quadgrasp_server CLI11::CLI11)
target_compile_definitions(quadgrasp PRIVATE QUADGRASP_VERSION="${PROJECT_VERSION}")
add_dependencies(quadgrasp quadgrasp-import)
