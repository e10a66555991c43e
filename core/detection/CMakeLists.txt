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
