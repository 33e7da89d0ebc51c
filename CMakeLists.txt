cmake_minimum_required(VERSION 3.22)
project(quadgrasp VERSION 0.1.0 LANGUAGES CXX)

option(QUADGRASP_BUILD_TESTS "Build the unit and integration tests" ON)
option(QUADGRASP_BUILD_BENCHMARKS "Build the Google Benchmark programs" ON)
option(QUADGRASP_BUILD_CLIENTS "Build the C++ client, its example and the example-mesh tools" ON)
# tests/fuzz/run.sh: clang, libFuzzer, and the whole build under ASan + UBSan.
option(QUADGRASP_FUZZ "Build the fuzz targets as libFuzzer binaries (clang)" OFF)
# scripts/sanitize.sh: "address,undefined" or "thread" for the whole build and its tests.
set(QUADGRASP_SANITIZE "" CACHE STRING "Sanitizers for the whole build (-fsanitize=...)")

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
# -O2 and never a host-specific -march: native flags change the layout of
# fcl::CollisionObjectd against Debian's shared libfcl (DESIGN §1.6).
set(CMAKE_CXX_FLAGS_RELEASE "-O2 -DNDEBUG")
set(CMAKE_CXX_FLAGS_RELWITHDEBINFO "-O2 -g -DNDEBUG")
add_compile_options(-Wall -Wextra)
if(QUADGRASP_FUZZ)
  # Every library instrumented for coverage and checked; the targets add -fsanitize=fuzzer.
  # -O1 and assertions kept: a fuzzer wants every check the code has.
  set(CMAKE_CXX_FLAGS_RELEASE "-O1")
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined
                      -fno-omit-frame-pointer -g)
  add_link_options(-fsanitize=address,undefined)
elseif(QUADGRASP_SANITIZE)
  add_compile_options(-fsanitize=${QUADGRASP_SANITIZE} -fno-sanitize-recover=all
                      -fno-omit-frame-pointer -g)
  add_link_options(-fsanitize=${QUADGRASP_SANITIZE})
endif()

# Every executable lands in build/bin so the importer can find its worker beside it.
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(assimp 5.2 REQUIRED)
find_package(OpenSSL REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(Threads REQUIRED)
find_package(Qhull REQUIRED)
find_package(fcl REQUIRED)
# cpp-httplib ships only a pkg-config file (DESIGN §4); IMPORTED_TARGET keeps its
# -DCPPHTTPLIB_*_SUPPORT defines with the library.
find_package(PkgConfig REQUIRED)
pkg_check_modules(HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)

add_subdirectory(core)
add_subdirectory(api)
add_subdirectory(server)
if(QUADGRASP_BUILD_CLIENTS)
  add_subdirectory(clients)
endif()

if(QUADGRASP_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()
if(QUADGRASP_BUILD_TESTS OR QUADGRASP_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
if(QUADGRASP_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  add_subdirectory(tests/bench)
endif()
