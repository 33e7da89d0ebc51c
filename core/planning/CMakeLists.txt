# Gripper and scene, candidates, the contact of a pose, the collision filter (FCL), the
# planner that runs them on a pool.
file(GLOB planning_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
add_library(quadgrasp_planning STATIC ${planning_sources})
target_link_libraries(quadgrasp_planning PUBLIC quadgrasp_segmentation quadgrasp_mechanics PRIVATE fcl)
target_precompile_headers(quadgrasp_planning REUSE_FROM quadgrasp_common)
