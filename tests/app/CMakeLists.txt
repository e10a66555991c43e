tessera_add_test(tessera_jobs_test
  SOURCES check_frames_test.cc import_job_test.cc render_frame_job_test.cc synth_job_test.cc
          votes_job_test.cc labels_job_test.cc evaluate_splits_test.cc annotation_test.cc
          job_options_test.cc
  LIBS tessera_jobs SQLite::SQLite3 nlohmann_json::nlohmann_json)
tessera_add_test(tessera_many_writers_test
  SOURCES many_writers_test.cc
  LIBS tessera_jobs tessera_ui SQLite::SQLite3
  LABELS app)
tessera_add_test(tessera_cli_test
  SOURCES cli_test.cc cli_votes_test.cc cli_labels_test.cc cli_tessellations_test.cc
          cli_features_test.cc cli_runner.cc
  LIBS tessera_io SQLite::SQLite3)
add_dependencies(tessera_cli_test tessera)

# The export tests share one generated project (the tiny synthetic set with its votes), made once
# per CTest run by a fixture test; tests that change it work on a copy of the database.
set(TESSERA_TINY_PROJECT_DIR ${CMAKE_BINARY_DIR}/test_data/tiny_project)
add_test(NAME tiny_project_fixture
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/make_tiny_project.sh $<TARGET_FILE:tessera>
                 ${CMAKE_SOURCE_DIR} ${TESSERA_TINY_PROJECT_DIR})
set_tests_properties(tiny_project_fixture PROPERTIES FIXTURES_SETUP tiny_project)
add_executable(tessera_export_test export_job_test.cc cli_export_test.cc cli_runner.cc)
target_link_libraries(tessera_export_test PRIVATE tessera_jobs tessera_test_support GTest::gtest
                      GTest::gtest_main)
target_compile_definitions(tessera_export_test PRIVATE
  TESSERA_TINY_PROJECT_DIR="${TESSERA_TINY_PROJECT_DIR}")
tessera_target_warnings(tessera_export_test)
add_dependencies(tessera_export_test tessera)
gtest_discover_tests(tessera_export_test DISCOVERY_TIMEOUT 60
                     PROPERTIES LABELS app FIXTURES_REQUIRED tiny_project)

# train, classify and evaluate on the fixture's tiny.h5.
add_executable(tessera_train_test cli_train_test.cc cli_runner.cc)
target_link_libraries(tessera_train_test PRIVATE tessera_test_support nlohmann_json::nlohmann_json
                      GTest::gtest GTest::gtest_main)
target_compile_definitions(tessera_train_test PRIVATE
  TESSERA_TINY_PROJECT_DIR="${TESSERA_TINY_PROJECT_DIR}")
tessera_target_warnings(tessera_train_test)
add_dependencies(tessera_train_test tessera)
gtest_discover_tests(tessera_train_test DISCOVERY_TIMEOUT 60
                     PROPERTIES LABELS app FIXTURES_REQUIRED tiny_project)

# evaluate --splits on the fixture's tiny.h5, with split lists the tests write.
add_executable(tessera_evaluate_test cli_evaluate_test.cc cli_runner.cc)
target_link_libraries(tessera_evaluate_test PRIVATE tessera_jobs tessera_test_support
                      nlohmann_json::nlohmann_json GTest::gtest GTest::gtest_main)
target_compile_definitions(tessera_evaluate_test PRIVATE
  TESSERA_TINY_PROJECT_DIR="${TESSERA_TINY_PROJECT_DIR}")
tessera_target_warnings(tessera_evaluate_test)
add_dependencies(tessera_evaluate_test tessera)
gtest_discover_tests(tessera_evaluate_test DISCOVERY_TIMEOUT 60
                     PROPERTIES LABELS app FIXTURES_REQUIRED tiny_project)

# The report job on a hand-built experiment and a small dataset file it writes itself.
tessera_add_test(tessera_report_test
  SOURCES report_job_test.cc
  LIBS tessera_jobs nlohmann_json::nlohmann_json opencv_imgcodecs
  LABELS app)

# find_package(Tessera) from an outside project: install the core, build examples/classify_pcd.
add_test(NAME sdk_example_classifies_a_pcd_file
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/check_sdk_example.sh ${CMAKE_BINARY_DIR}
                 ${CMAKE_SOURCE_DIR} $<TARGET_FILE:tessera> ${CMAKE_BINARY_DIR}/test_data/sdk)
set_tests_properties(sdk_example_classifies_a_pcd_file PROPERTIES LABELS app SKIP_RETURN_CODE 77
                     TIMEOUT 300)

# docs/evaluation.md, Subsets: the authors' per-frame results give Fig. 4's jacket row.
add_test(NAME srl_authors_results_pooled_per_subset_are_fig4s_jacket_row
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/check_srl_results_by_subset.sh ${CMAKE_SOURCE_DIR})
set_tests_properties(srl_authors_results_pooled_per_subset_are_fig4s_jacket_row
                     PROPERTIES LABELS app SKIP_RETURN_CODE 77 TIMEOUT 60)

# docs/accuracy.md, The walking pattern of sequence 2: the real walks the generator's plans rest on.
add_test(NAME srl_authors_walks_give_the_sequence_2_path
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/check_srl_walks.sh ${CMAKE_SOURCE_DIR})
set_tests_properties(srl_authors_walks_give_the_sequence_2_path
                     PROPERTIES LABELS app SKIP_RETURN_CODE 77 TIMEOUT 60)

# Issue 5's control check on the main job's demo set: random_label inside the binomial 99% band.
add_test(NAME random_label_lies_in_the_binomial_band_on_the_demo_set
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/check_random_label_band.sh ${CMAKE_SOURCE_DIR}
                 $<TARGET_FILE:tessera> ${CMAKE_BINARY_DIR}/test_data/random_label_band)
set_tests_properties(random_label_lies_in_the_binomial_band_on_the_demo_set PROPERTIES
                     LABELS "app;slow" TIMEOUT 1200)

# Issue 17: the feature cache computed as shards and merged equals the unsharded file.
add_test(NAME feature_cache_shards_merge_to_the_unsharded_file
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/check_feature_cache_shards.sh $<TARGET_FILE:tessera>
                 ${TESSERA_TINY_PROJECT_DIR}/tiny.h5 ${CMAKE_BINARY_DIR}/test_data/cache_shards)
set_tests_properties(feature_cache_shards_merge_to_the_unsharded_file PROPERTIES
                     LABELS app FIXTURES_REQUIRED tiny_project TIMEOUT 600)

# Issue 17: evaluate as shards, merged into one experiment equal to the unsharded one.
add_test(NAME evaluate_shards_merge_to_the_unsharded_experiment
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/check_evaluate_shards.sh $<TARGET_FILE:tessera>
                 ${TESSERA_TINY_PROJECT_DIR} ${CMAKE_BINARY_DIR}/test_data/evaluate_shards)
set_tests_properties(evaluate_shards_merge_to_the_unsharded_experiment PROPERTIES
                     LABELS "app;slow" FIXTURES_REQUIRED tiny_project TIMEOUT 900)

# ... and the evaluation pipeline and synth through a one-node Slurm: array jobs with afterok merges.
add_test(NAME evaluate_and_synth_through_slurm_equal_the_unsharded_runs
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/check_slurm_evaluate.sh $<TARGET_FILE:tessera>
                 ${TESSERA_TINY_PROJECT_DIR} ${CMAKE_SOURCE_DIR}
                 ${CMAKE_BINARY_DIR}/test_data/slurm_evaluate)
set_tests_properties(evaluate_and_synth_through_slurm_equal_the_unsharded_runs PROPERTIES
                     LABELS "app;slow" FIXTURES_REQUIRED tiny_project SKIP_RETURN_CODE 77
                     RESOURCE_LOCK slurm TIMEOUT 900)

# The detector: train-detector, detect and evaluate-detector on a small generated home set.
set(TESSERA_DETECT_PROJECT_DIR ${CMAKE_BINARY_DIR}/test_data/detect_project)
add_test(NAME detect_project_fixture
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/make_detect_project.sh $<TARGET_FILE:tessera>
                 ${CMAKE_SOURCE_DIR} ${TESSERA_DETECT_PROJECT_DIR})
set_tests_properties(detect_project_fixture PROPERTIES FIXTURES_SETUP detect_project)
add_executable(tessera_detect_test cli_detect_test.cc cli_runner.cc)
target_link_libraries(tessera_detect_test PRIVATE tessera_test_support nlohmann_json::nlohmann_json
                      SQLite::SQLite3 GTest::gtest GTest::gtest_main)
target_compile_definitions(tessera_detect_test PRIVATE
  TESSERA_DETECT_PROJECT_DIR="${TESSERA_DETECT_PROJECT_DIR}")
tessera_target_warnings(tessera_detect_test)
add_dependencies(tessera_detect_test tessera)
gtest_discover_tests(tessera_detect_test DISCOVERY_TIMEOUT 60
                     PROPERTIES LABELS app FIXTURES_REQUIRED detect_project)

# Issue 17: synth, export and detect as shards, merged, equal to the unsharded run.
add_test(NAME synth_shards_merge_to_the_unsharded_folder
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/check_synth_shards.sh $<TARGET_FILE:tessera>
                 ${CMAKE_SOURCE_DIR} ${CMAKE_BINARY_DIR}/test_data/synth_shards)
set_tests_properties(synth_shards_merge_to_the_unsharded_folder PROPERTIES LABELS app TIMEOUT 600)
add_test(NAME export_shards_merge_to_the_unsharded_file
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/check_export_shards.sh $<TARGET_FILE:tessera>
                 ${TESSERA_TINY_PROJECT_DIR} ${CMAKE_BINARY_DIR}/test_data/export_shards)
set_tests_properties(export_shards_merge_to_the_unsharded_file PROPERTIES
                     LABELS app FIXTURES_REQUIRED tiny_project TIMEOUT 600)
add_test(NAME detect_shards_merge_to_the_unsharded_project
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/check_detect_shards.sh $<TARGET_FILE:tessera>
                 ${TESSERA_DETECT_PROJECT_DIR} ${CMAKE_BINARY_DIR}/test_data/detect_shards)
set_tests_properties(detect_shards_merge_to_the_unsharded_project PROPERTIES
                     LABELS app FIXTURES_REQUIRED detect_project TIMEOUT 600)

# docs/accuracy.md, Pattern contrast and distance, Colour across the sequences: their scripts.
add_test(NAME colour_scripts_read_a_synthetic_export
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/check_colour_scripts.sh ${CMAKE_SOURCE_DIR}
                 ${TESSERA_TINY_PROJECT_DIR})
set_tests_properties(colour_scripts_read_a_synthetic_export
                     PROPERTIES LABELS app FIXTURES_REQUIRED tiny_project TIMEOUT 120)
