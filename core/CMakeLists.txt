# tessera_core: algorithms on in-memory data. No files, no SQL, no Qt (docs/design.md, Layers).
add_library(tessera_core
  types/ground_truth.cc
  util/json_checks.cc
  util/progress.cc
  util/worker_pool.cc
)
add_subdirectory(geometry)
add_subdirectory(render)
add_subdirectory(synth)
add_subdirectory(labels)
add_subdirectory(tessellation)
add_subdirectory(features)
add_subdirectory(boost)
add_subdirectory(classifier)
add_subdirectory(evaluation)
add_subdirectory(detection)
add_subdirectory(tracking)
add_library(Tessera::core ALIAS tessera_core)
target_include_directories(tessera_core PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(tessera_core PUBLIC Eigen3::Eigen opencv_core opencv_imgproc)
target_link_libraries(tessera_core PRIVATE nlohmann_json::nlohmann_json)
tessera_target_warnings(tessera_core)

# Installable package for programs that classify in real time (examples/classify_pcd,
# docs/model_file.md): find_package(Tessera) gives Tessera::core, with the headers of
# core/classifier/classifier.h under include/tessera so that "core/..." includes keep working.
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
set(TESSERA_INSTALL_CMAKEDIR ${CMAKE_INSTALL_LIBDIR}/cmake/Tessera)
set_target_properties(tessera_core PROPERTIES EXPORT_NAME core)
# The include directory above is the source tree, which an installed package cannot name.
set_property(TARGET tessera_core PROPERTY INTERFACE_INCLUDE_DIRECTORIES
             $<BUILD_INTERFACE:${CMAKE_SOURCE_DIR}>
             $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/tessera>)
target_compile_features(tessera_core PUBLIC cxx_std_20)  # the headers use std::span
install(TARGETS tessera_core EXPORT TesseraTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT tessera_sdk
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT tessera_sdk)
foreach(header
    classifier/classifier.h classifier/attribute_model.h classifier/srl_reference.h boost/boost.h
    features/feature_matrix.h
    features/preprocess.h features/voxel_features.h tessellation/tessellation.h
    types/point_cloud.h types/voxel_bounds.h)
  get_filename_component(dir ${header} DIRECTORY)
  install(FILES ${header} DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/tessera/core/${dir}
          COMPONENT tessera_sdk)
endforeach()
install(EXPORT TesseraTargets NAMESPACE Tessera:: DESTINATION ${TESSERA_INSTALL_CMAKEDIR}
        COMPONENT tessera_sdk)
# The packages the exported target names: a static library brings its private dependencies to
# the consumer's link too. Read from what the core links (all its subdirectories came above).
get_target_property(_tessera_core_links tessera_core LINK_LIBRARIES)
set(TESSERA_OPENCV_COMPONENTS "")
set(TESSERA_FIND_DEPENDENCIES "")
foreach(_lib IN LISTS _tessera_core_links)
  if(_lib MATCHES "^::@")
    # CMake's marker of a link from another directory, not a library
  elseif(_lib MATCHES "^opencv_(.+)$")
    list(APPEND TESSERA_OPENCV_COMPONENTS ${CMAKE_MATCH_1})
  elseif(_lib STREQUAL "Eigen3::Eigen")
    list(APPEND TESSERA_FIND_DEPENDENCIES "find_dependency(Eigen3 3.4 NO_MODULE)")
  elseif(_lib STREQUAL "Threads::Threads")
    list(APPEND TESSERA_FIND_DEPENDENCIES "find_dependency(Threads)")
  elseif(_lib STREQUAL "nlohmann_json::nlohmann_json")
    list(APPEND TESSERA_FIND_DEPENDENCIES "find_dependency(nlohmann_json 3)")
  elseif(_lib MATCHES "::")
    message(WARNING "TesseraConfig.cmake does not know which package gives ${_lib}: "
                    "add it in core/CMakeLists.txt")
  endif()  # anything else is a library file, exported by its path
endforeach()
list(REMOVE_DUPLICATES TESSERA_OPENCV_COMPONENTS)
list(JOIN TESSERA_OPENCV_COMPONENTS " " TESSERA_OPENCV_COMPONENTS)
list(REMOVE_DUPLICATES TESSERA_FIND_DEPENDENCIES)
list(JOIN TESSERA_FIND_DEPENDENCIES "\n" TESSERA_FIND_DEPENDENCIES)
configure_package_config_file(${CMAKE_SOURCE_DIR}/cmake/TesseraConfig.cmake.in
                              ${CMAKE_BINARY_DIR}/TesseraConfig.cmake
                              INSTALL_DESTINATION ${TESSERA_INSTALL_CMAKEDIR})
write_basic_package_version_file(${CMAKE_BINARY_DIR}/TesseraConfigVersion.cmake
                                 VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_BINARY_DIR}/TesseraConfig.cmake ${CMAKE_BINARY_DIR}/TesseraConfigVersion.cmake
        DESTINATION ${TESSERA_INSTALL_CMAKEDIR} COMPONENT tessera_sdk)
