# Model file and the real-time classifier (the public header for robots is classifier.h).
target_sources(tessera_core PRIVATE
  attribute_model.cc
  classifier.cc
  colour_codes.cc
  model_features.cc
  model_from_json.cc
  point_binner.cc
  list_sums.cc
  reference_model_json.cc
  srl_reference.cc
  srl_scorer.cc
  voxel_lookup.cc
)
target_link_libraries(tessera_core PRIVATE nlohmann_json::nlohmann_json)
# The vector helpers are always inlined into each CPU's clone, so no vector crosses a call
# (-Wpsabi).
set_source_files_properties(colour_codes.cc TARGET_DIRECTORY tessera_core PROPERTIES
  COMPILE_OPTIONS "-Wno-psabi")
# Its counting sort by list is a hot loop of the real-time classifier (docs/PERFORMANCE.md).
set_source_files_properties(list_sums.cc TARGET_DIRECTORY tessera_core PROPERTIES
  COMPILE_OPTIONS "-O3")
