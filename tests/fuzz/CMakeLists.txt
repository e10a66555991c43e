# One fuzz target per reader (docs/RELIABILITY.md, Fuzzing). With TESSERA_FUZZ (the sanitize preset,
# clang-16) they are libFuzzer executables that scripts/fuzz.sh runs; in the ordinary build each
# is a replay test over its seed corpus and the inputs of past findings.
set(TESSERA_FUZZ_TARGETS pcd vote_csv synth_config model_file srl_files image_header grabber_xml
    recordings cad60 pcl_svm dataset feature_cache)
if(TESSERA_FUZZ)
  add_custom_target(tessera_fuzzers)
endif()
foreach(name IN LISTS TESSERA_FUZZ_TARGETS)
  if(TESSERA_FUZZ)
    add_executable(${name}_fuzz ${name}_fuzz.cc)
    target_link_options(${name}_fuzz PRIVATE -fsanitize=fuzzer)
    add_dependencies(tessera_fuzzers ${name}_fuzz)
    set(target ${name}_fuzz)
  else()
    add_executable(${name}_replay ${name}_fuzz.cc replay_main.cc)
    add_test(NAME fuzz_replay.${name}
             COMMAND ${name}_replay ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name}
                     ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${name})
    set_tests_properties(fuzz_replay.${name} PROPERTIES LABELS io)
    set(target ${name}_replay)
  endif()
  target_link_libraries(${target} PRIVATE tessera_io)
  if(name STREQUAL "dataset")  # counts the HDF5 objects left open
    target_include_directories(${target} SYSTEM PRIVATE ${HDF5_C_INCLUDE_DIRS} ${HDF5_INCLUDE_DIRS})
    target_link_libraries(${target} PRIVATE ${HDF5_C_LIBRARIES})
  endif()
  if(name STREQUAL "feature_cache")  # the cache of this dataset is what the target opens
    target_compile_definitions(${target} PRIVATE
      TESSERA_FUZZ_DATASET="${CMAKE_CURRENT_SOURCE_DIR}/corpus/dataset/one_sample.h5")
  endif()
  target_include_directories(${target} PRIVATE ${CMAKE_SOURCE_DIR})
  tessera_target_warnings(${target})
endforeach()
