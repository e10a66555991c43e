# tests for io/pcd
tessera_add_test(io_pcd_test
  SOURCES pcd_file_test.cc ../pcl/pcl_fixtures.cc
  LIBS tessera_io opencv_imgcodecs
  LABELS io)
# PCL's own writer, to compare the bytes WritePcd forms itself with.
target_include_directories(io_pcd_test SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
target_link_libraries(io_pcd_test PRIVATE ${PCL_COMMON_LIBRARY} ${PCL_IO_LIBRARY})
