target_sources(tessera_core PRIVATE
  preprocess.cc
  voxel_features.cc
)
