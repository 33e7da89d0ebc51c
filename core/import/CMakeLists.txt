# Bytes -> canonical Mesh and mesh id, in process: structural pre-checks, the client of
# the isolated import worker (server/import_worker, the only target linking assimp),
# welding, orientation and hashing. assimp_number_fix reproduces assimp's number
# parser from its header, to undo its rounding; that header's overflow warnings call
# assimp's logger, so the library is linked (privately, as quadgrasp_core was before
# the split) though no bytes reach assimp's importers here.
file(GLOB import_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc
     ${CMAKE_CURRENT_SOURCE_DIR}/prechecks/*.cc)
add_library(quadgrasp_import STATIC ${import_sources})
target_link_libraries(quadgrasp_import PUBLIC quadgrasp_common PRIVATE assimp::assimp)
target_include_directories(quadgrasp_import PRIVATE
  $<TARGET_PROPERTY:assimp::assimp,INTERFACE_INCLUDE_DIRECTORIES>)
