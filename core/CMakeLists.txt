# quadgrasp_core: geometry and mechanics. No HTTP, no JSON.
file(GLOB core_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
add_library(quadgrasp_core STATIC ${core_sources})
target_include_directories(quadgrasp_core PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(quadgrasp_core PUBLIC Eigen3::Eigen Threads::Threads
                      PRIVATE assimp::assimp OpenSSL::Crypto Qhull::qhull_r fcl)
target_compile_definitions(quadgrasp_core PRIVATE
  QUADGRASP_VERSION="${PROJECT_VERSION}")
