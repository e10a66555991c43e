# Speed targets are checked here, never in timed unit tests. Run: build/release/bench/tessera_bench
add_executable(tessera_bench import_bench.cc)
target_link_libraries(tessera_bench PRIVATE tessera_jobs benchmark::benchmark)
target_include_directories(tessera_bench PRIVATE ${CMAKE_SOURCE_DIR})
tessera_target_warnings(tessera_bench)

# `tessera synth` frame rate: ray casting, sensor model, PNG writing. Run:
# build/release/bench/tessera_synth_bench
add_executable(tessera_synth_bench synth_bench.cc)
target_link_libraries(tessera_synth_bench PRIVATE tessera_core tessera_io opencv_imgcodecs
                                                  benchmark::benchmark)
target_include_directories(tessera_synth_bench PRIVATE ${CMAKE_SOURCE_DIR})
target_compile_definitions(tessera_synth_bench PRIVATE TESSERA_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
tessera_target_warnings(tessera_synth_bench)

# Dataset file write rate (issue 4): 2000 samples of 10,000 points plus crops with 0, 1 and 2
# compression threads. Run: build/release/bench/tessera_dataset_bench
add_executable(tessera_dataset_bench dataset_bench.cc)
target_link_libraries(tessera_dataset_bench PRIVATE tessera_io benchmark::benchmark)
target_include_directories(tessera_dataset_bench PRIVATE ${CMAKE_SOURCE_DIR})
tessera_target_warnings(tessera_dataset_bench)

# `tessera export` against decoding the same frames alone (issue 4's 80% target). Run:
# build/release/bench/tessera_export_bench
add_executable(tessera_export_bench export_bench.cc)
target_link_libraries(tessera_export_bench PRIVATE tessera_jobs benchmark::benchmark)
target_include_directories(tessera_export_bench PRIVATE ${CMAKE_SOURCE_DIR})
target_compile_definitions(tessera_export_bench PRIVATE TESSERA_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
tessera_target_warnings(tessera_export_bench)
