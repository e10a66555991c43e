# tessera_io: everything that touches disk. PCL headers stay in io/pcl/ (docs/design.md, Build
# pitfalls on Debian 12).
add_library(tessera_io
  embedded_file.h
)
add_subdirectory(db)
add_subdirectory(pcd)
add_subdirectory(readers)
add_subdirectory(pcl)
add_subdirectory(image)
add_subdirectory(files)
add_subdirectory(fixtures)
add_subdirectory(writers)
add_subdirectory(synth)
add_subdirectory(dataset)
add_subdirectory(features)
add_library(Tessera::io ALIAS tessera_io)
target_include_directories(tessera_io PUBLIC ${CMAKE_SOURCE_DIR} ${TESSERA_GENERATED_DIR})
target_link_libraries(tessera_io PUBLIC tessera_core PUBLIC opencv_imgcodecs PRIVATE SQLite::SQLite3 PNG::PNG
                      nlohmann_json::nlohmann_json)
tessera_target_warnings(tessera_io)
