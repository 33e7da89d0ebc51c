# One test executable per *_test.cc so a test can be built and run alone.
include(GoogleTest)
set(QUADGRASP_SHARED_DIR "${PROJECT_SOURCE_DIR}/../shared" CACHE PATH
    "The shared folder beside the checkout (meshes with known answers); tests that need it skip when it is absent")

add_library(quadgrasp_test_support STATIC support/test_meshes.cc support/referee.cc)
target_link_libraries(quadgrasp_test_support PUBLIC quadgrasp_core GTest::gtest)
target_compile_definitions(quadgrasp_test_support PUBLIC
  QUADGRASP_SHARED_DIR="${QUADGRASP_SHARED_DIR}"
  QUADGRASP_BIN_DIR="${CMAKE_RUNTIME_OUTPUT_DIRECTORY}"
  QUADGRASP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

file(GLOB test_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cc)
foreach(src ${test_sources})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE quadgrasp_api quadgrasp_test_support GTest::gtest_main)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
endforeach()
