# Hierarchical face clustering into bounded quadric patches, cut into levels.
file(GLOB segmentation_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
add_library(quadgrasp_segmentation STATIC ${segmentation_sources})
target_link_libraries(quadgrasp_segmentation PUBLIC quadgrasp_geometry)
target_precompile_headers(quadgrasp_segmentation REUSE_FROM quadgrasp_common)
