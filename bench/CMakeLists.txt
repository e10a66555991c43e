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

# Real-time classifier (docs/design.md, Method notes): clouds per second of a 100- and a
# 500-stump model on one thread, preprocessing included; TESSERA_BENCH_MODEL=model.json adds a trained model. Run:
# build/release/bench/tessera_classify_bench
add_executable(tessera_classify_bench classify_bench.cc)
target_link_libraries(tessera_classify_bench PRIVATE tessera_core tessera_io benchmark::benchmark)
target_include_directories(tessera_classify_bench PRIVATE ${CMAKE_SOURCE_DIR})
target_compile_definitions(tessera_classify_bench PRIVATE TESSERA_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
tessera_target_warnings(tessera_classify_bench)

# The full feature row of one cloud (feature cache build cost per sample; target well under
# 50 ms for ~13,500 points). Run: build/release/bench/tessera_features_bench
add_executable(tessera_features_bench features_bench.cc)
target_link_libraries(tessera_features_bench PRIVATE tessera_core tessera_io benchmark::benchmark)
target_include_directories(tessera_features_bench PRIVATE ${CMAKE_SOURCE_DIR})
target_compile_definitions(tessera_features_bench PRIVATE TESSERA_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
tessera_target_warnings(tessera_features_bench)

# Learner speed and memory: TrainBoost with 1 and 2 threads against cv::ml::Boost on one matrix
# (docs/learner.md). Run: build/release/bench/tessera_boost_bench
add_executable(tessera_boost_bench boost_bench.cc)
target_link_libraries(tessera_boost_bench PRIVATE tessera_jobs benchmark::benchmark)
target_include_directories(tessera_boost_bench PRIVATE ${CMAKE_SOURCE_DIR})
tessera_target_warnings(tessera_boost_bench)

# The person detector against PCL's on the same frames, and `tessera detect` against decoding
# alone (issue 13's speed targets). Run: build/release/bench/tessera_detect_bench
add_executable(tessera_detect_bench detect_bench.cc)
target_link_libraries(tessera_detect_bench PRIVATE tessera_jobs benchmark::benchmark)
target_include_directories(tessera_detect_bench PRIVATE ${CMAKE_SOURCE_DIR})
target_compile_definitions(tessera_detect_bench PRIVATE TESSERA_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
tessera_target_warnings(tessera_detect_bench)

# The Studio's speed targets (issue 14): open to first paint, a frame step in the recording
# browser, the next person in Annotate. Run: build/release/bench/tessera_studio_bench
if(TESSERA_BUILD_STUDIO)
  add_executable(tessera_studio_bench studio_bench.cc)
  target_link_libraries(tessera_studio_bench PRIVATE tessera_ui benchmark::benchmark)
  target_include_directories(tessera_studio_bench PRIVATE ${CMAKE_SOURCE_DIR})
  target_compile_definitions(tessera_studio_bench PRIVATE TESSERA_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  tessera_target_warnings(tessera_studio_bench)
endif()
