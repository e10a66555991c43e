# The on-disk, memory-mapped feature matrix cache (docs/feature_cache.md).
target_sources(tessera_io PRIVATE
  feature_cache.cc
  hog_table_file.cc
)
# libdeflate's crc32 hashes the dataset file for the cache key.
target_link_libraries(tessera_io PRIVATE PkgConfig::LIBDEFLATE Threads::Threads)
