# quadgrasp_api: JSON <-> core types, validation, the OpenAPI document.
file(GLOB api_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
add_library(quadgrasp_api STATIC ${api_sources})
target_link_libraries(quadgrasp_api PUBLIC quadgrasp_core nlohmann_json::nlohmann_json)
# nlohmann/json and Eigen are half of what an api file compiles: parsed once, reused by
# server/service and server/http.
target_precompile_headers(quadgrasp_api PRIVATE <nlohmann/json.hpp> <Eigen/Geometry> <string> <vector>)
target_compile_definitions(quadgrasp_api PRIVATE QUADGRASP_VERSION="${PROJECT_VERSION}")
