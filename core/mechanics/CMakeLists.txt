# Soft-pad contact: Winkler pressing, its integrals and closed forms, stability scores
# (epsilon through qhull), the grip force a load needs (grip_force.cc).
file(GLOB mechanics_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
add_library(quadgrasp_mechanics STATIC ${mechanics_sources})
target_link_libraries(quadgrasp_mechanics PUBLIC quadgrasp_geometry PRIVATE Qhull::qhull_r)
target_precompile_headers(quadgrasp_mechanics REUSE_FROM quadgrasp_common)
