# tessera_jobs: use cases shared by the CLI and the GUI; each takes options, a progress sink and a
# stop token.
add_library(tessera_jobs
  annotation.cc
  box_options.cc
  check_frames.cc
  classify_job.cc
  dataset_info_job.cc
  detect_job.cc
  detect_shards.cc
  detector_data.cc
  export_job.cc
  evaluate_detector_job.cc
  evaluate_hog.cc
  evaluate_job.cc
  evaluate_results.cc
  evaluate_rounds.cc
  evaluate_shards.cc
  evaluate_splits.cc
  export_samples.cc
  export_shards.cc
  job_options.cc
  person_region.cc
  results_job.cc
  review_job.cc
  labels_job.cc
  votes_job.cc
  import_job.cc
  paper_figures.cc
  render_frame_job.cc
  report_charts.cc
  report_experiment.cc
  report_failures.cc
  report_html.cc
  report_job.cc
  report_ordering.cc
  report_tables.cc
  synth_job.cc
  synth_merge.cc
  train_detector_job.cc
  features_cache_job.cc
  train_job.cc
  training.cc
)
target_include_directories(tessera_jobs PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(tessera_jobs PUBLIC tessera_io tessera_core)
tessera_target_warnings(tessera_jobs)
target_link_libraries(tessera_jobs PRIVATE nlohmann_json::nlohmann_json)
add_dependencies(tessera_jobs tessera_git_commit)
