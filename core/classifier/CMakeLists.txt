# Model file and the real-time classifier (the public header for robots is classifier.h).
target_sources(tessera_core PRIVATE
  attribute_model.cc
  classifier.cc
  colour_conversion.cc
  masked_colour.cc
  masked_features.cc
  model_from_json.cc
  point_binner.cc
  voxel_lookup.cc
)
target_link_libraries(tessera_core PRIVATE nlohmann_json::nlohmann_json)
# Its vector code must round as the scalar reference does: no fused multiply-adds. Its vector
# helpers are always inlined into each CPU's clone, so no vector crosses a call (-Wpsabi).
set_source_files_properties(colour_conversion.cc TARGET_DIRECTORY tessera_core PROPERTIES
  COMPILE_OPTIONS "-ffp-contract=off;-Wno-psabi")
