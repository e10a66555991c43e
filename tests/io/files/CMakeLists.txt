# tests for io/files
tessera_add_test(io_files_test
  SOURCES content_hash_test.cc srl_yaml_model_test.cc temporary_files_test.cc
  LIBS tessera_io
  LABELS io
)
