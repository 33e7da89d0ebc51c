# Many grasp poses: the scene, the collision filter (FCL), the figures of a returned
# grasp (grip force, robustness), the ranking, and the planner that runs them on a pool.
file(GLOB planning_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
add_library(quadgrasp_planning STATIC ${planning_sources})
target_link_libraries(quadgrasp_planning PUBLIC quadgrasp_grasp PRIVATE fcl)
target_precompile_headers(quadgrasp_planning REUSE_FROM quadgrasp_common)
