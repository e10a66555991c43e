# tests for io/dataset (the HDF5 dataset file; schemas/dataset_file.md)
tessera_add_test(tessera_dataset_tests SOURCES dataset_file_test.cc LIBS tessera_io LABELS io)
# The tests open files with the HDF5 C API directly (fake files, leak checks) and write the
# expectations for read_dataset.py as JSON.
target_include_directories(tessera_dataset_tests SYSTEM PRIVATE ${HDF5_C_INCLUDE_DIRS}
                           ${HDF5_INCLUDE_DIRS})
target_link_libraries(tessera_dataset_tests PRIVATE ${HDF5_C_LIBRARIES} nlohmann_json::nlohmann_json)
