# The HDF5 dataset file (docs/design.md, Dataset file; schemas/dataset_file.md).
target_sources(tessera_io PRIVATE
  dataset_writer.cc
  dataset_reader.cc
  hdf5_header_check.cc
  hdf5_util.cc
)
# SYSTEM: the HDF5 macros (H5S_ALL, H5P_DEFAULT) are C casts that -Wold-style-cast would flag.
target_include_directories(tessera_io SYSTEM PRIVATE ${HDF5_C_INCLUDE_DIRS} ${HDF5_INCLUDE_DIRS})
target_link_libraries(tessera_io PRIVATE ${HDF5_C_LIBRARIES} ZLIB::ZLIB PkgConfig::LIBDEFLATE
                      Threads::Threads)
