# One grasp pose: the gripper and its frame, the candidate poses (constrictions
# included), the local quadric refit and the contact of a pose.
file(GLOB grasp_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
add_library(quadgrasp_grasp STATIC ${grasp_sources})
target_link_libraries(quadgrasp_grasp PUBLIC quadgrasp_segmentation quadgrasp_mechanics)
target_precompile_headers(quadgrasp_grasp REUSE_FROM quadgrasp_common)
