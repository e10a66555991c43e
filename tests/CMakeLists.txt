# tessera_add_test(NAME SOURCES <files> [LIBS <targets>] [LABELS <labels>])
# One gtest executable per module; every TEST becomes its own CTest test (gtest_discover_tests).
function(tessera_add_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS;LABELS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} tessera_test_support GTest::gtest GTest::gtest_main)
  tessera_target_warnings(${name})
  if(ARG_LABELS)
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS "${ARG_LABELS}")
  else()
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
  endif()
endfunction()

# The shared folder beside the checkout holds real data; tests skip when it is absent.
get_filename_component(TESSERA_SHARED_DIR ${CMAKE_SOURCE_DIR}/../shared ABSOLUTE)

add_library(tessera_test_support STATIC support/test_support.cc)
target_include_directories(tessera_test_support PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(tessera_test_support PUBLIC GTest::gtest opencv_core)
# Where the real data and the `tessera` binary are; $TESSERA_SHARED and $TESSERA_BIN override.
# (Compiled in rather than set per test: gtest_discover_tests splits ENVIRONMENT lists.)
target_compile_definitions(tessera_test_support PRIVATE
  TESSERA_SHARED_DIR="${TESSERA_SHARED_DIR}" TESSERA_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
  TESSERA_BIN_DIR="$<TARGET_FILE_DIR:tessera>")
tessera_target_warnings(tessera_test_support)

add_subdirectory(core)
add_subdirectory(io)
add_subdirectory(app)
add_subdirectory(fuzz)
add_subdirectory(reliability)
if(TESSERA_BUILD_STUDIO)
  add_subdirectory(ui)
endif()
