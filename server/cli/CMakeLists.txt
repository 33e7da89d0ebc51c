# The quadgrasp executable: segment, plan, score (the same JSON as the HTTP answers)
# and serve. It starts the import worker beside it for every mesh file.
file(GLOB cli_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
add_executable(quadgrasp ${cli_sources})
target_link_libraries(quadgrasp PRIVATE quadgrasp_http CLI11::CLI11)
target_compile_definitions(quadgrasp PRIVATE QUADGRASP_VERSION="${PROJECT_VERSION}")
add_dependencies(quadgrasp quadgrasp-import)
# CLI11 (header-only, ~10 s per file that parses it) and nlohmann/json, parsed once.
target_precompile_headers(quadgrasp PRIVATE <CLI/CLI.hpp> <nlohmann/json.hpp> <Eigen/Geometry>)
