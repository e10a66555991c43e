# tests for io/db
tessera_add_test(tessera_db_tests
  SOURCES db_test_util.cc
          concurrent_writers_test.cc
          project_database_test.cc
          recording_import_test.cc
          votes_test.cc
          persons_test.cc
          vote_import_test.cc
          vote_csv_test.cc
          labels_test.cc
          experiments_test.cc
          detector_runs_test.cc
          tracks_test.cc
  LIBS tessera_io SQLite::SQLite3
  LABELS io)
