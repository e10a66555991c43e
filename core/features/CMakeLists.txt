target_sources(tessera_core PRIVATE
  feature_matrix.cc
  feature_sets.cc
  grouped_sums.cc
  preprocess.cc
  voxel_features.cc
  voxel_moments.cc
)
# Its sums are of integers small enough to be exact in any order (grouped_sums.cc), which lets
# the compiler add them several lanes at once.
set_source_files_properties(grouped_sums.cc TARGET_DIRECTORY tessera_core PROPERTIES
  COMPILE_OPTIONS "-O3;-fassociative-math;-fno-signed-zeros;-fno-trapping-math")
# Its vector code must do the scalar code's operations, without contracting them into FMAs.
set_source_files_properties(voxel_moments.cc TARGET_DIRECTORY tessera_core PROPERTIES
  COMPILE_OPTIONS "-ffp-contract=off")
