# Bytes -> canonical Mesh and mesh id, in process: structural pre-checks, the client of
# the isolated import worker (server/import_worker, the only target linking assimp),
# welding, orientation and hashing. assimp_number_fix reproduces assimp's number
# parser from its header alone (its one logging call compiled out), to undo its
# rounding: no link to assimp here (tests: only_the_import_worker_links_assimp).
file(GLOB import_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc
     ${CMAKE_CURRENT_SOURCE_DIR}/prechecks/*.cc)
add_library(quadgrasp_import STATIC ${import_sources})
target_link_libraries(quadgrasp_import PUBLIC quadgrasp_common)
target_include_directories(quadgrasp_import PRIVATE
  $<TARGET_PROPERTY:assimp::assimp,INTERFACE_INCLUDE_DIRECTORIES>)
target_precompile_headers(quadgrasp_import REUSE_FROM quadgrasp_common)
