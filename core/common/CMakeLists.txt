# Plain data and plumbing every subsystem uses: Mesh, InputError, Deadline, ThreadPool,
# SHA-256.
add_library(quadgrasp_common STATIC thread_pool.cc sha256.cc)
target_include_directories(quadgrasp_common PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(quadgrasp_common PUBLIC Eigen3::Eigen Threads::Threads PRIVATE OpenSSL::Crypto)
# Eigen is most of what a core file parses: compiled once here, reused by every core
# library (the same flags).
target_precompile_headers(quadgrasp_common PRIVATE <Eigen/Geometry> <vector>)
