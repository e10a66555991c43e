add_executable(tessera
  main.cc
  cli_context.cc
  json_output.cc
  command_project.cc
  command_import.cc
  command_frames.cc
  command_fixtures.cc
  command_synth.cc
  command_votes.cc
  command_persons.cc
  command_tracks.cc
  job_options_cli.cc
  command_labels.cc
  command_export.cc
  command_features.cc
  command_features_cache.cc
  command_tessellations.cc
  command_train.cc
  command_detect.cc
  command_evaluate.cc
  command_evaluate_detector.cc
  command_report.cc
  command_help.cc
  command_merge.cc
)
add_dependencies(tessera tessera_git_commit)
target_include_directories(tessera PRIVATE ${CMAKE_SOURCE_DIR} ${TESSERA_GENERATED_DIR})
target_link_libraries(tessera PRIVATE tessera_jobs CLI11::CLI11 nlohmann_json::nlohmann_json)
tessera_target_warnings(tessera)

include(GNUInstallDirs)
install(TARGETS tessera RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
