# The clients of the service and the tools that make the shipped examples:
#   quadgrasp_client           C++ client library over httplib::Client (clients/cpp)
#   quadgrasp-client-example   plans a mesh file through a running server
#   quadgrasp-make-examples    writes clients/meshes/*.stl from core's generators
#   quadgrasp-render-svg       the README's picture: segmentation + best grasp as SVG
# The curl smoke test and the Python client need no build.
# PkgConfig::HTTPLIB comes from the top-level CMakeLists.txt (httplib has only a .pc
# file; the imported target carries its -DCPPHTTPLIB_*_SUPPORT defines, on which the
# compiled library's class layouts depend).

add_library(quadgrasp_client STATIC cpp/quadgrasp_client.cc)
target_include_directories(quadgrasp_client PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(quadgrasp_client PUBLIC nlohmann_json::nlohmann_json
                      PRIVATE PkgConfig::HTTPLIB Threads::Threads)

add_executable(quadgrasp-client-example cpp/example.cc)
target_link_libraries(quadgrasp-client-example PRIVATE quadgrasp_client)

add_executable(quadgrasp-make-examples make_examples.cc)
target_link_libraries(quadgrasp-make-examples PRIVATE quadgrasp_core quadgrasp_shapes)

add_executable(quadgrasp-render-svg render_svg.cc render_scene.cc svg_picture.cc)
target_link_libraries(quadgrasp-render-svg PRIVATE quadgrasp_core)
add_dependencies(quadgrasp-render-svg quadgrasp-import)

# Regenerates the shipped examples in the source tree (not part of `all`):
#   cmake --build build --target example-meshes
add_custom_target(example-meshes
  COMMAND quadgrasp-make-examples ${CMAKE_CURRENT_SOURCE_DIR}/meshes
  COMMAND quadgrasp-render-svg ${CMAKE_CURRENT_SOURCE_DIR}/meshes/pet_bottle.stl
          ${CMAKE_CURRENT_SOURCE_DIR}/meshes/pet_bottle_grasp.svg --table
  DEPENDS quadgrasp-make-examples quadgrasp-render-svg
  COMMENT "Writing clients/meshes/*.stl and pet_bottle_grasp.svg"
  VERBATIM)
