# Google Benchmark programs; run them by hand, the figures go to the README.
file(GLOB bench_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_bench.cc)
foreach(src ${bench_sources})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE quadgrasp_api quadgrasp_test_support benchmark::benchmark)
endforeach()
target_link_libraries(store_bench PRIVATE quadgrasp_service)  # the store's value formats
