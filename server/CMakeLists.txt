# The quadgrasp executable (command line and, later, the HTTP server) and the
# isolated import worker it starts for every mesh file.
add_executable(quadgrasp-import import_worker_main.cc)
target_link_libraries(quadgrasp-import PRIVATE quadgrasp_core assimp::assimp)

file(GLOB cli_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli_*.cc)
add_executable(quadgrasp main.cc ${cli_sources})
target_link_libraries(quadgrasp PRIVATE quadgrasp_api CLI11::CLI11)
target_compile_definitions(quadgrasp PRIVATE QUADGRASP_VERSION="${PROJECT_VERSION}")
add_dependencies(quadgrasp quadgrasp-import)
