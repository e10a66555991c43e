add_executable(tessera_ui_test main_window_test.cc)
set_target_properties(tessera_ui_test PROPERTIES AUTOMOC ON)
target_link_libraries(tessera_ui_test PRIVATE tessera_ui Qt6::Test)
tessera_target_warnings(tessera_ui_test)
add_test(NAME ui.MainWindow COMMAND tessera_ui_test)
set_tests_properties(ui.MainWindow PROPERTIES ENVIRONMENT "QT_QPA_PLATFORM=offscreen")

# Under a real X server: the Studio's 3D view needs OpenGL, which the offscreen platform lacks.
find_program(XVFB_RUN xvfb-run REQUIRED)
add_executable(tessera_gl_view_test gl_view_test.cc)
set_target_properties(tessera_gl_view_test PROPERTIES AUTOMOC ON)
target_link_libraries(tessera_gl_view_test PRIVATE Qt6::OpenGLWidgets Qt6::Test)
tessera_target_warnings(tessera_gl_view_test)
add_test(NAME ui.OpenGLUnderXvfb COMMAND ${XVFB_RUN} -a $<TARGET_FILE:tessera_gl_view_test>)
