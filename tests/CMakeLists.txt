# tessera_add_test(NAME SOURCES <files> [LIBS <targets>] [LABELS <labels>] [ONE_PROCESS])
# One gtest executable per module; every TEST becomes its own CTest test (gtest_discover_tests),
# except with ONE_PROCESS: tests sharing a costly fixture (a trained model) then run in one
# process, one CTest test named after the executable, so the fixture is made once.
# Those labelled core or io are what the sanitize preset builds (tessera_core_io_tests).
add_custom_target(tessera_core_io_tests)
function(tessera_add_test name)
  cmake_parse_arguments(ARG "ONE_PROCESS" "" "SOURCES;LIBS;LABELS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  if("core" IN_LIST ARG_LABELS OR "io" IN_LIST ARG_LABELS)
    add_dependencies(tessera_core_io_tests ${name})
  endif()
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} tessera_test_support GTest::gtest GTest::gtest_main)
  tessera_target_warnings(${name})
  if(ARG_ONE_PROCESS)
    add_test(NAME ${name} COMMAND ${name})
    set_tests_properties(${name} PROPERTIES LABELS "${ARG_LABELS}")
  elseif(ARG_LABELS)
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
