target_sources(tessera_core PRIVATE
  voxel_features.cc
)
