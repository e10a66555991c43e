target_sources(tessera_core PRIVATE
  backprojection.cc
  floor_fit.cc
  person_crop.cc
  person_sample.cc
)
# PCL's RANSAC is used by floor_fit.cc only; its headers and libraries stay private to core. The
# library files, not PCL's imported targets, which drag VTK, Boost and more along (see io/pcl/).
target_include_directories(tessera_core SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
target_link_libraries(tessera_core PRIVATE ${PCL_COMMON_LIBRARY} ${PCL_SAMPLE_CONSENSUS_LIBRARY})
