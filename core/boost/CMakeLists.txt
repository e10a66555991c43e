# AdaBoost over decision stumps: Tessera's own learner and the cv::ml::Boost reference.
target_sources(tessera_core PRIVATE
  boost.cc
  float_sort.cc
  opencv_boost.cc
  own_boost.cc
  quantize.cc
  stump_search.cc
)
target_link_libraries(tessera_core PRIVATE opencv_ml Threads::Threads)
# The split scan is most of a round: let its square roots vectorise (errno is never read), with
# no fused multiply-add in any CPU's clone (it would round differently from the others).
set_source_files_properties(stump_search.cc TARGET_DIRECTORY tessera_core
                            PROPERTIES COMPILE_OPTIONS "-O3;-fno-math-errno;-ffp-contract=off")
