# The person and hand detector of the second seed paper (docs/detection.md).
target_sources(tessera_core PRIVATE
  depth_grid.cc
  depth_slices.cc
  detector_model.cc
  fourier_features.cc
  hand_detection.cc
  head_candidates.cc
  person_detector.cc
  rbf_svm.cc
  run_length.cc
  silhouette.cc
)
target_link_libraries(tessera_core PRIVATE opencv_ml nlohmann_json::nlohmann_json)
# -O3: at the build type's -O2, GCC 12 puts few of the per-pixel loops on vectors; the detector
# is a tenth faster with it (docs/PERFORMANCE.md). No errno from the maths functions (nothing
# reads it), so their calls are inlined.
set_source_files_properties(depth_grid.cc depth_slices.cc fourier_features.cc hand_detection.cc
  head_candidates.cc person_detector.cc rbf_svm.cc run_length.cc silhouette.cc
  TARGET_DIRECTORY tessera_core PROPERTIES COMPILE_OPTIONS "-O3;-fno-math-errno")
