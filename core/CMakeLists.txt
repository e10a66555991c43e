# tessera_core: algorithms on in-memory data. No files, no SQL, no Qt (DESIGN.md, Layers).
add_library(tessera_core
  types/ground_truth.cc
  util/progress.cc
)
add_subdirectory(geometry)
add_subdirectory(render)
add_subdirectory(synth)
add_subdirectory(labels)
add_subdirectory(tessellation)
add_subdirectory(features)
add_library(Tessera::core ALIAS tessera_core)
target_include_directories(tessera_core PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(tessera_core PUBLIC Eigen3::Eigen opencv_core opencv_imgproc)
tessera_target_warnings(tessera_core)
