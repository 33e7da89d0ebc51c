# The service and its front ends, one folder and one target each; a folder includes
# only the folders before it (scripts/check-layering.sh):
#   service        the work behind every route: cache, single flight, compute queue,
#                  configuration, metrics, the error model (problem+json)
#   http           cpp-httplib server: routes, connection limits, API key, logs
#   cli            the quadgrasp executable: segment, plan, score, serve
#   import_worker  quadgrasp-import, the isolated process that runs assimp on
#                  untrusted bytes (the only target that links assimp)
foreach(dir service http cli import_worker)
  add_subdirectory(${dir})
endforeach()

# The HTTP server as one library for the tests that link its parts.
add_library(quadgrasp_server INTERFACE)
target_link_libraries(quadgrasp_server INTERFACE quadgrasp_http)
