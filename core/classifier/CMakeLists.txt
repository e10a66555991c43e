# Model file and the real-time classifier (the public header for robots is classifier.h).
target_sources(tessera_core PRIVATE
  attribute_model.cc
  classifier.cc
  masked_colour.cc
  masked_features.cc
  model_from_json.cc
  point_binner.cc
  voxel_lookup.cc
)
target_link_libraries(tessera_core PRIVATE nlohmann_json::nlohmann_json)
