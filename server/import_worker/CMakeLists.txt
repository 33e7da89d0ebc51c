# quadgrasp-import: reads one mesh file with assimp in a process with memory and CPU
# limits (core/import/import_worker_client.h starts it). The only target that links
# assimp: untrusted bytes never reach assimp inside the server process.
# libseccomp: the worker's system call filter (sandbox.h).
find_library(SECCOMP_LIBRARY seccomp REQUIRED)
add_executable(quadgrasp-import import_worker_main.cc assimp_reader.cc gltf_bounds.cc
                                huge_page_heap.cc sandbox.cc)
target_link_libraries(quadgrasp-import PRIVATE quadgrasp_import assimp::assimp
                      nlohmann_json::nlohmann_json ${SECCOMP_LIBRARY})
# Under UBSan (scripts/sanitize.sh) the worker goes without the vptr check: it cannot match
# the type information of polymorphic classes made in another library against the
# worker's own (assimp's IOSystem, and libstdc++'s exceptions in the worker's error
# path: every call through them reads "invalid vptr"). The other checks stay.
if(QUADGRASP_SANITIZE MATCHES "undefined")
  target_compile_options(quadgrasp-import PRIVATE -fno-sanitize=vptr)
endif()
