target_sources(tessera_core PRIVATE
  feature_matrix.cc
  feature_sets.cc
  preprocess.cc
  voxel_features.cc
  voxel_moments.cc
)
