# PCD files (header, ascii, binary, binary_compressed): below both the recording readers and the
# PCL-based readers of io/pcl, which include it, so neither folder includes the other's headers
# in a cycle. PCL's include path comes from io/pcl/CMakeLists.txt (one target).
target_sources(tessera_io PRIVATE
  pcd_file.cc
  pcd_header.cc
)
