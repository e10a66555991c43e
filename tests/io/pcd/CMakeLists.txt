# tests for io/pcd
tessera_add_test(io_pcd_test
  SOURCES pcd_file_test.cc ../pcl/pcl_fixtures.cc
  LIBS tessera_io opencv_imgcodecs
  LABELS io)
