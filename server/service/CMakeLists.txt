# Cache + single flight + compute queue behind every route; the shared store (Redis); flags and their
# QUADGRASP_* twins (CLI11, header-only); metrics; the problem+json error model.
file(GLOB service_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
add_library(quadgrasp_service STATIC ${service_sources})
# hiredis: the shared store's Redis client (redis_client.h), found by hand: its .pc file
# adds -D_FILE_OFFSET_BITS=64, which would make every dependent drop the shared
# precompiled header (and on 64-bit Linux changes nothing).
find_path(HIREDIS_INCLUDE_DIR hiredis/hiredis.h REQUIRED)
find_library(HIREDIS_LIBRARY hiredis REQUIRED)
target_link_libraries(quadgrasp_service PUBLIC quadgrasp_api CLI11::CLI11 PRIVATE ${HIREDIS_LIBRARY})
target_include_directories(quadgrasp_service PRIVATE ${HIREDIS_INCLUDE_DIR})
target_compile_definitions(quadgrasp_service PRIVATE QUADGRASP_VERSION="${PROJECT_VERSION}")
target_precompile_headers(quadgrasp_service REUSE_FROM quadgrasp_api)
