# One test executable per folder, named after it (tests/core/planning/*_test.cc ->
# core_planning_test, tests/api -> api_test), in folders that mirror the source tree
# (tests/core/planning/planner_test.cc tests core/planning/planner.h); tests/bench holds
# the benchmarks. gtest_discover_tests still makes every TEST its own ctest entry. To
# build and run one folder, or one test:
#   cmake --build build --target core_planning_test && ctest --test-dir build -R '^Planner\.'
#   build/bin/core_planning_test --gtest_filter='Planner.*'
# A binary per folder rather than per file, and one precompiled header for all of them
# (gtest, Eigen, nlohmann/json: half of a test file's compile time is parsing them),
# keep CI's build from growing with every test file.
include(GoogleTest)
set(QUADGRASP_SHARED_DIR "${PROJECT_SOURCE_DIR}/../shared" CACHE PATH
    "The shared folder beside the checkout (meshes with known answers); tests that need it skip when it is absent")

add_library(quadgrasp_test_support STATIC support/test_meshes.cc support/referee.cc
            support/segmented_mesh.cc)
target_link_libraries(quadgrasp_test_support PUBLIC quadgrasp_core quadgrasp_shapes GTest::gtest)
target_compile_definitions(quadgrasp_test_support PUBLIC
  QUADGRASP_SHARED_DIR="${QUADGRASP_SHARED_DIR}"
  QUADGRASP_BIN_DIR="${CMAKE_RUNTIME_OUTPUT_DIRECTORY}"
  QUADGRASP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# The headers every test file parses, compiled once; the test binaries reuse it.
target_precompile_headers(quadgrasp_test_support PRIVATE
  <gtest/gtest.h> <Eigen/Geometry> <nlohmann/json.hpp> <string> <vector>)
target_link_libraries(quadgrasp_test_support PRIVATE nlohmann_json::nlohmann_json)

file(GLOB_RECURSE test_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cc)
list(FILTER test_sources EXCLUDE REGEX "/tests/bench/")
if(NOT QUADGRASP_BUILD_CLIENTS)
  list(FILTER test_sources EXCLUDE REGEX "/tests/clients/")
endif()
set(test_dirs "")
foreach(src ${test_sources})
  get_filename_component(dir ${src} DIRECTORY)
  list(APPEND test_dirs ${dir})
endforeach()
list(REMOVE_DUPLICATES test_dirs)
foreach(dir ${test_dirs})
  file(RELATIVE_PATH rel ${CMAKE_CURRENT_SOURCE_DIR} ${dir})
  string(REPLACE "/" "_" name "${rel}_test")
  file(GLOB dir_sources CONFIGURE_DEPENDS ${dir}/*_test.cc)
  add_executable(${name} ${dir_sources})
  target_link_libraries(${name} PRIVATE quadgrasp_api quadgrasp_test_support GTest::gtest_main)
  target_precompile_headers(${name} REUSE_FROM quadgrasp_test_support)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
  # Tests of the server's parts link them; those that start the real `quadgrasp serve`
  # (tests/support/server_process.h) also need the binaries built first.
  if(rel MATCHES "^server/")
    target_link_libraries(${name} PRIVATE quadgrasp_server)
    if(rel MATCHES "^server/(http|service)$")
      target_sources(${name} PRIVATE support/server_process.cc)
      add_dependencies(${name} quadgrasp quadgrasp-import)
    endif()
  endif()
endforeach()

# The clients against a real `quadgrasp serve` on a free loopback port (each test starts
# and stops its own server; skipped while the binary has no serve command), and docker/
# checked without a container engine.
set(client_modes smoke smoke_api_key python)
if(QUADGRASP_BUILD_CLIENTS)
  list(APPEND client_modes cpp)
endif()
# Debian's python3 (scripts/install-deps.sh installs it) before whatever PATH has first:
# a pyenv shim costs 0.35 s per start, and each client test starts Python ~60 times.
find_program(QUADGRASP_TEST_PYTHON NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
find_program(QUADGRASP_TEST_PYTHON NAMES python3)
set(client_test_environment "")
if(QUADGRASP_TEST_PYTHON)
  set(client_test_environment QUADGRASP_PYTHON=${QUADGRASP_TEST_PYTHON})
endif()
foreach(mode ${client_modes})
  add_test(NAME clients_${mode}
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/clients/clients_test.sh ${CMAKE_RUNTIME_OUTPUT_DIRECTORY}
                   ${PROJECT_SOURCE_DIR} ${mode})
  set_tests_properties(clients_${mode} PROPERTIES TIMEOUT 300 SKIP_RETURN_CODE 77
                       ENVIRONMENT "${client_test_environment}")
endforeach()
# The web viewer in Debian's headless Chromium against a real server (issue 13; skipped,
# exit 77, where Chromium or python3-websocket is missing). Debian's python3: the
# websocket module is Debian's.
find_program(QUADGRASP_DEBIAN_PYTHON NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(QUADGRASP_DEBIAN_PYTHON)
  add_test(NAME viewer_in_chromium
           COMMAND ${QUADGRASP_DEBIAN_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/viewer/viewer_test.py
                   ${CMAKE_RUNTIME_OUTPUT_DIRECTORY} ${PROJECT_SOURCE_DIR})
  set_tests_properties(viewer_in_chromium PROPERTIES TIMEOUT 300 SKIP_RETURN_CODE 77 COST 30)
  # Two replicas behind a real nginx (docker/nginx.conf) sharing a real Redis (issue 14;
  # skipped, exit 77, where redis-server or nginx is missing).
  add_test(NAME replicas_behind_nginx
           COMMAND ${QUADGRASP_DEBIAN_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/replicas/replicas_test.py
                   ${CMAKE_RUNTIME_OUTPUT_DIRECTORY} ${PROJECT_SOURCE_DIR})
  set_tests_properties(replicas_behind_nginx PROPERTIES TIMEOUT 300 SKIP_RETURN_CODE 77 COST 10)
endif()
# The OpenAPI document through Redocly's linter (npx; skipped, 77, without it or offline).
add_test(NAME openapi_lint COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/api/openapi_lint.sh ${PROJECT_SOURCE_DIR})
set_tests_properties(openapi_lint PROPERTIES TIMEOUT 360 SKIP_RETURN_CODE 77)
add_test(NAME docker_files
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/docker/docker_test.sh ${PROJECT_SOURCE_DIR} ${CMAKE_RUNTIME_OUTPUT_DIRECTORY})
set_tests_properties(docker_files PROPERTIES TIMEOUT 120 SKIP_RETURN_CODE 77)
if(QUADGRASP_BUILD_CLIENTS)
  add_test(NAME example_meshes_up_to_date
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/clients/example_meshes_test.sh ${CMAKE_RUNTIME_OUTPUT_DIRECTORY}
                   ${PROJECT_SOURCE_DIR})
  set_tests_properties(example_meshes_up_to_date PROPERTIES TIMEOUT 300)
  # The C++ client library against a real server (tests/clients/cpp_client_test.cc).
  target_sources(clients_test PRIVATE support/server_process.cc)
  target_link_libraries(clients_test PRIVATE quadgrasp_client PkgConfig::HTTPLIB)
  add_dependencies(clients_test quadgrasp quadgrasp-import)
endif()

# The layering rule of core/ and server/ (a folder includes only the folders before it)
# and the formatting of every C++ file.
add_test(NAME layering COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/check-layering.sh ${PROJECT_SOURCE_DIR})
add_test(NAME formatting COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/check-format.sh ${PROJECT_SOURCE_DIR})
set_tests_properties(formatting PROPERTIES SKIP_RETURN_CODE 77)
# ctest has no timings in a fresh build directory and would start these last; the
# longest (20-40 s each) go first so that -j2 does not end on them alone.
set_tests_properties(docker_files layering formatting PROPERTIES COST 20)
foreach(mode ${client_modes})
  set_tests_properties(clients_${mode} PROPERTIES COST 40)
endforeach()
# Untrusted bytes reach assimp only in the import worker: it is the one binary that
# links libassimp.
add_test(NAME only_the_import_worker_links_assimp
         COMMAND bash -c "readelf -d \"$1/quadgrasp-import\" | grep -q 'libassimp' && ! readelf -d \"$1/quadgrasp\" | grep -q 'libassimp'" _ ${CMAKE_RUNTIME_OUTPUT_DIRECTORY})
