# Quadric moments and Taubin fits, canonical forms, the triangle BVH, ray surfaces, the
# smallest rectangle around a plane outline.
file(GLOB geometry_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
add_library(quadgrasp_geometry STATIC ${geometry_sources})
target_link_libraries(quadgrasp_geometry PUBLIC quadgrasp_common)
target_precompile_headers(quadgrasp_geometry REUSE_FROM quadgrasp_common)
