tessera_add_test(tessera_jobs_test
  SOURCES check_frames_test.cc import_job_test.cc render_frame_job_test.cc synth_job_test.cc
  LIBS tessera_jobs SQLite::SQLite3 nlohmann_json::nlohmann_json)
tessera_add_test(tessera_cli_test
  SOURCES cli_test.cc cli_runner.cc
  LIBS tessera_io SQLite::SQLite3)
add_dependencies(tessera_cli_test tessera)
