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
