cmake_minimum_required(VERSION 3.25)
project(Tessera VERSION 0.1.0 LANGUAGES CXX C)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo)
endif()

option(TESSERA_BUILD_TESTS "Build the tests" ON)
option(TESSERA_BUILD_BENCH "Build the benchmarks" ON)
option(TESSERA_BUILD_STUDIO "Build the Qt desktop application" ON)
option(TESSERA_WERROR "Treat warnings as errors" OFF)
option(TESSERA_FUZZ "Build the libFuzzer targets of tests/fuzz (clang-16, the sanitize preset)" OFF)

# The build's time is mostly the same headers (PCL, Eigen, CLI11, nlohmann-json, gtest) parsed and
# their inline code emitted again for every source file, and the linking of ~40 executables with
# debug info: batches of sources compiled together and the mold linker halve a clean build
# (docs/design.md, Build pitfalls). -DCMAKE_UNITY_BUILD=OFF builds file by file.
if(NOT DEFINED CMAKE_UNITY_BUILD)
  set(CMAKE_UNITY_BUILD ON)
endif()
find_program(TESSERA_MOLD mold)
if(TESSERA_MOLD)
  add_link_options(-fuse-ld=mold)
endif()

# Warnings apply to our own targets only; third-party headers come in as SYSTEM.
# (-Wnull-dereference is left out: GCC 12 reports false positives inside libstdc++ at -O2.)
set(TESSERA_WARNINGS -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor -Wold-style-cast
    -Wcast-align -Woverloaded-virtual -Wconversion -Wsign-conversion
    -Wdouble-promotion -Wformat=2 -Wimplicit-fallthrough)
# In a batch, a class of a header holding a type of a source file's anonymous namespace is what
# GCC warns of here; it is harmless in a single program and intended for the pimpl classes.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  list(APPEND TESSERA_WARNINGS -Wno-subobject-linkage)
endif()
if(TESSERA_WERROR)
  list(APPEND TESSERA_WARNINGS -Werror)
endif()
function(tessera_target_warnings target)
  target_compile_options(${target} PRIVATE ${TESSERA_WARNINGS})
endfunction()

# Order matters: Qt 6 before PCL (docs/design.md, build pitfalls: PCL's VTK drags in Qt 5 targets).
find_package(Qt6 6.4 REQUIRED COMPONENTS Core Gui Widgets OpenGL OpenGLWidgets Charts Test)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(OpenCV 4.6 REQUIRED COMPONENTS core imgproc imgcodecs ml objdetect video)
find_package(PCL 1.13 REQUIRED COMPONENTS common io sample_consensus segmentation people filters
             search kdtree octree)
find_package(SQLite3 REQUIRED)
find_package(PNG REQUIRED)
find_package(HDF5 1.10 REQUIRED COMPONENTS C)
find_package(ZLIB REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(LIBDEFLATE REQUIRED IMPORTED_TARGET libdeflate)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(Threads REQUIRED)

include(cmake/Version.cmake)
include(cmake/EmbedFiles.cmake)

add_subdirectory(core)
add_subdirectory(io)
add_subdirectory(app)
if(TESSERA_BUILD_STUDIO)
  add_subdirectory(ui)
endif()

if(TESSERA_BUILD_TESTS)
  find_package(GTest REQUIRED)
  enable_testing()
  include(GoogleTest)
  add_subdirectory(tests)
endif()
if(TESSERA_FUZZ AND NOT TESSERA_BUILD_TESTS)  # with the tests, tests/ adds it
  add_subdirectory(tests/fuzz)
endif()
if(TESSERA_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()
