# Plain data and plumbing every subsystem uses: Mesh, InputError, Deadline, ThreadPool.
add_library(quadgrasp_common STATIC thread_pool.cc)
target_include_directories(quadgrasp_common PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(quadgrasp_common PUBLIC Eigen3::Eigen Threads::Threads)
