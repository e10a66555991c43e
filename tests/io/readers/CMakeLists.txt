# tests for io/readers
tessera_add_test(io_readers_test
  SOURCES
    reader_fixtures.cc
    format_detection_test.cc
    image_header_test.cc
    png_write_test.cc
    frame_loading_test.cc
    tum_reader_test.cc
    cad60_reader_test.cc
    tessera_reader_test.cc
  LIBS tessera_io opencv_imgcodecs
  LABELS io
)
