# tests for io/pcl
tessera_add_test(io_pcl_test
  SOURCES pcd_reader_test.cc grabber_reader_test.cc srl_reader_test.cc
          srl_splits_test.cc realdata_test.cc pcl_fixtures.cc
  LIBS tessera_io opencv_imgcodecs
  LABELS io)
