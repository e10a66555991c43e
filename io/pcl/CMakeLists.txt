target_sources(tessera_io PRIVATE
  cloud_formats.cc
  grabber_reader.cc
  pcd_reader.cc
  pcl_people_detector.cc
  srl_files.cc
  srl_reader.cc
  srl_splits.cc
)
# PCL's PCD headers are included by io/pcd/pcd_file.cc only (docs/design.md, Build pitfalls on
# Debian 12); the include path below serves it too, as one target. Link the library files,
# not PCL's imported targets: Debian's pcl_io target carries VTK's Qt 5 support, its include paths
# and its libraries into everything that links tessera_io (tessera-studio uses Qt 6). The shared
# libraries bring their own dependencies.
target_include_directories(tessera_io SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
target_link_libraries(tessera_io PRIVATE ${PCL_COMMON_LIBRARY} ${PCL_IO_LIBRARY})
# The peer person detector (pcl_people_detector.cc, the only file with PCL's people headers), with
# the SVM PCL ships compiled in (sample_data/pcl_people/LICENSE.txt).
tessera_embed_text(TARGET tessera_pcl_people_svm OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/pcl_people_svm.cc
                   NAMESPACE tessera::pcl_people_svm
                   FILES ${CMAKE_SOURCE_DIR}/sample_data/pcl_people/trainedLinearSVMForPeopleDetectionWithHOG.yaml)
add_dependencies(tessera_io tessera_pcl_people_svm)
target_sources(tessera_io PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/pcl_people_svm.cc)
# PCL's person_cluster.h includes its visualizer, hence VTK's headers, for that file only (found by
# path: find_package(VTK) would bring VTK's Qt 5 targets, docs/design.md's build pitfall).
find_path(TESSERA_VTK_INCLUDE_DIR vtkSmartPointer.h PATH_SUFFIXES vtk-9.1 vtk-9.2 vtk-9.0 vtk
          REQUIRED)
set_source_files_properties(pcl_people_detector.cc TARGET_DIRECTORY tessera_io PROPERTIES
  COMPILE_OPTIONS "-isystem;${TESSERA_VTK_INCLUDE_DIR}")
# VTK's headers give every file that includes them static objects of vtkCommonCore.
find_library(TESSERA_VTK_COMMON_CORE NAMES vtkCommonCore-9.1 vtkCommonCore-9.2 vtkCommonCore-9.0
             vtkCommonCore REQUIRED)
target_link_libraries(tessera_io PRIVATE ${TESSERA_VTK_COMMON_CORE})
target_link_libraries(tessera_io PRIVATE ${PCL_PEOPLE_LIBRARY} ${PCL_FILTERS_LIBRARY}
                      ${PCL_SEGMENTATION_LIBRARY} ${PCL_SEARCH_LIBRARY} ${PCL_KDTREE_LIBRARY}
                      ${PCL_SAMPLE_CONSENSUS_LIBRARY} ${PCL_OCTREE_LIBRARY})
