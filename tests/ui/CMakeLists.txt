# Qt Test programs on the offscreen platform.
function(tessera_add_qt_test name target source)
  add_executable(${target} ${source})
  set_target_properties(${target} PROPERTIES AUTOMOC ON)
  target_link_libraries(${target} PRIVATE tessera_ui Qt6::Test)
  tessera_target_warnings(${target})
  add_test(NAME ${name} COMMAND ${target})
  set_tests_properties(${name} PROPERTIES ENVIRONMENT "QT_QPA_PLATFORM=offscreen")
endfunction()
tessera_add_qt_test(ui.MainWindow tessera_ui_test main_window_test.cc)
tessera_add_qt_test(ui.Annotate tessera_annotate_test annotate_test.cc)
target_compile_definitions(tessera_annotate_test PRIVATE TESSERA_CLI="$<TARGET_FILE:tessera>")
add_dependencies(tessera_annotate_test tessera)
tessera_add_qt_test(ui.RecordingBrowser tessera_browser_test browser_test.cc)
target_compile_definitions(tessera_browser_test PRIVATE
  TESSERA_TINY_PROJECT_DIR="${CMAKE_BINARY_DIR}/test_data/tiny_project")
set_tests_properties(ui.RecordingBrowser PROPERTIES FIXTURES_REQUIRED tiny_project)
tessera_add_qt_test(ui.Review tessera_review_test review_test.cc)
tessera_add_qt_test(ui.Results tessera_results_test results_test.cc)
target_compile_definitions(tessera_results_test PRIVATE
  TESSERA_TINY_PROJECT_DIR="${CMAKE_BINARY_DIR}/test_data/tiny_project")
set_tests_properties(ui.Results PROPERTIES FIXTURES_REQUIRED tiny_project)
tessera_add_qt_test(ui.JobDialog tessera_job_dialog_test job_dialog_test.cc)
target_compile_definitions(tessera_job_dialog_test PRIVATE TESSERA_CLI="$<TARGET_FILE:tessera>"
  TESSERA_TINY_PROJECT_DIR="${CMAKE_BINARY_DIR}/test_data/tiny_project")
set_tests_properties(ui.JobDialog PROPERTIES FIXTURES_REQUIRED tiny_project)
add_dependencies(tessera_job_dialog_test tessera)

# Under a real X server: the Studio's 3D view needs OpenGL, which the offscreen platform lacks.
find_program(XVFB_RUN xvfb-run REQUIRED)
add_executable(tessera_gl_view_test gl_view_test.cc)
set_target_properties(tessera_gl_view_test PROPERTIES AUTOMOC ON)
target_link_libraries(tessera_gl_view_test PRIVATE Qt6::OpenGLWidgets Qt6::Test)
tessera_target_warnings(tessera_gl_view_test)
add_test(NAME ui.OpenGLUnderXvfb COMMAND ${XVFB_RUN} -a $<TARGET_FILE:tessera_gl_view_test>)
add_executable(tessera_cloud_view_test cloud_view_test.cc)
set_target_properties(tessera_cloud_view_test PROPERTIES AUTOMOC ON)
target_link_libraries(tessera_cloud_view_test PRIVATE tessera_ui Qt6::Test)
tessera_target_warnings(tessera_cloud_view_test)
add_test(NAME ui.CloudViewUnderXvfb
         COMMAND ${XVFB_RUN} -a -s "-screen 0 1600x1000x24" $<TARGET_FILE:tessera_cloud_view_test>)

# The install tree (cmake --install), into a scratch prefix under the build tree.
add_test(NAME install.Layout
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/install_test.sh ${CMAKE_BINARY_DIR}
                 ${CMAKE_CURRENT_BINARY_DIR}/install_test)
