# tests for io/features (the feature matrix cache)
tessera_add_test(tessera_feature_cache_tests SOURCES feature_cache_test.cc hog_table_file_test.cc LIBS tessera_io LABELS io)
