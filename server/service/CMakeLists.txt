# Cache + single flight + compute queue behind every route; flags and their
# QUADGRASP_* twins (CLI11, header-only); metrics; the problem+json error model.
file(GLOB service_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
add_library(quadgrasp_service STATIC ${service_sources})
target_link_libraries(quadgrasp_service PUBLIC quadgrasp_api CLI11::CLI11)
target_compile_definitions(quadgrasp_service PRIVATE QUADGRASP_VERSION="${PROJECT_VERSION}")
target_precompile_headers(quadgrasp_service REUSE_FROM quadgrasp_api)
