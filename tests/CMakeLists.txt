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
if(NOT QUADGRASP_BUILD_CLIENTS)
  list(FILTER test_sources EXCLUDE REGEX "/cpp_client_test\\.cc$")
endif()
foreach(src ${test_sources})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE quadgrasp_api quadgrasp_test_support GTest::gtest_main)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
endforeach()

# The clients against a real `quadgrasp serve` on a free loopback port (each test starts
# and stops its own server; skipped while the binary has no serve command), and docker/
# checked without a container engine.
set(client_modes smoke smoke_api_key python)
if(QUADGRASP_BUILD_CLIENTS)
  list(APPEND client_modes cpp)
endif()
foreach(mode ${client_modes})
  add_test(NAME clients_${mode}
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/clients_test.sh ${CMAKE_RUNTIME_OUTPUT_DIRECTORY}
                   ${PROJECT_SOURCE_DIR} ${mode})
  set_tests_properties(clients_${mode} PROPERTIES TIMEOUT 300 SKIP_RETURN_CODE 77)
endforeach()
add_test(NAME docker_files
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/docker_test.sh ${PROJECT_SOURCE_DIR} ${CMAKE_RUNTIME_OUTPUT_DIRECTORY})
set_tests_properties(docker_files PROPERTIES TIMEOUT 120)
if(QUADGRASP_BUILD_CLIENTS)
  add_test(NAME example_meshes_up_to_date
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/example_meshes_test.sh ${CMAKE_RUNTIME_OUTPUT_DIRECTORY}
                   ${PROJECT_SOURCE_DIR})
  set_tests_properties(example_meshes_up_to_date PROPERTIES TIMEOUT 300)
  # The C++ client library against a real server (tests/cpp_client_test.cc).
  target_sources(cpp_client_test PRIVATE support/server_process.cc)
  target_link_libraries(cpp_client_test PRIVATE quadgrasp_client PkgConfig::HTTPLIB)
  add_dependencies(cpp_client_test quadgrasp quadgrasp-import)
endif()

# The HTTP server's tests start the real `quadgrasp serve` (tests/support/server_process.h)
# and talk to it with cpp-httplib's client; mesh_cache_test links the server's parts.
file(GLOB server_test_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/server_*_test.cc)
foreach(src ${server_test_sources} ${CMAKE_CURRENT_SOURCE_DIR}/mesh_cache_test.cc)
  get_filename_component(name ${src} NAME_WE)
  if(TARGET ${name})
    target_sources(${name} PRIVATE support/server_process.cc)
    target_link_libraries(${name} PRIVATE quadgrasp_server)
    add_dependencies(${name} quadgrasp quadgrasp-import)
  endif()
endforeach()

# Unit tests of the server's parts that need no running server: they link
# quadgrasp_server alone.
foreach(name single_flight_test compute_queue_test)
  if(TARGET ${name})
    target_link_libraries(${name} PRIVATE quadgrasp_server)
  endif()
endforeach()
