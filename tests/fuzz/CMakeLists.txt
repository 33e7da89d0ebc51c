# Fuzz targets (issue 15): one LLVMFuzzerTestOneInput per parser that sees request bytes.
#  - With QUADGRASP_FUZZ=ON (clang; tests/fuzz/run.sh configures build-fuzz so): each is a
#    libFuzzer binary, the whole build under AddressSanitizer and UndefinedBehaviorSanitizer.
#  - Otherwise (any compiler, the ordinary build): each links replay_main.cc, and ctest's
#    fuzz_replay_<target> runs it on every seed (corpus/<target>) and every input a fuzzer
#    ever found (regressions/<target>).
# The binaries go to build/fuzz, away from build/bin.
set(fuzz_formats stl obj ply off glb)
set(fuzz_plain canonical_mesh worker_reply json_request base64 query headers stored_mesh
    stored_segmentation assimp)
set(fuzz_targets "")
foreach(format ${fuzz_formats})
  set(target fuzz_precheck_${format})
  add_executable(${target} precheck_fuzz.cc)
  target_compile_definitions(${target} PRIVATE QUADGRASP_FUZZ_FORMAT=${format})
  target_link_libraries(${target} PRIVATE quadgrasp_import)
  list(APPEND fuzz_targets precheck_${format})
endforeach()
foreach(name ${fuzz_plain})
  add_executable(fuzz_${name} ${name}_fuzz.cc)
  target_link_libraries(fuzz_${name} PRIVATE quadgrasp_http quadgrasp_shapes)
  list(APPEND fuzz_targets ${name})
endforeach()
# assimp in the fuzzer's process: the one target besides quadgrasp-import that links it.
target_sources(fuzz_assimp PRIVATE ${PROJECT_SOURCE_DIR}/server/import_worker/assimp_reader.cc
                                   ${PROJECT_SOURCE_DIR}/server/import_worker/gltf_bounds.cc)
target_link_libraries(fuzz_assimp PRIVATE assimp::assimp)

add_custom_target(fuzz_all)
foreach(name ${fuzz_targets})
  set_target_properties(fuzz_${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/fuzz
                                                UNITY_BUILD OFF)
  add_dependencies(fuzz_all fuzz_${name})
  if(QUADGRASP_FUZZ)
    target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  else()
    target_sources(fuzz_${name} PRIVATE replay_main.cc)
    add_test(NAME fuzz_replay_${name}
             COMMAND fuzz_${name} ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name}
                     ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${name})
  endif()
endforeach()
