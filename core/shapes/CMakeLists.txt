# Test-only: analytic mesh generators and STL/OBJ/PLY/OFF writers, for the tests, the
# benchmarks and the tool that writes the shipped example meshes. Not in quadgrasp_core.
file(GLOB shapes_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
add_library(quadgrasp_shapes STATIC ${shapes_sources})
target_link_libraries(quadgrasp_shapes PUBLIC quadgrasp_common)
target_precompile_headers(quadgrasp_shapes REUSE_FROM quadgrasp_common)
