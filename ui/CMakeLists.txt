# tessera_ui: Qt widgets over the project database and, later, app/jobs (docs/studio.md). It
# links Tessera's libraries only; PCL's CMake targets stay out of here (DESIGN.md, build
# pitfalls), and widgets never read files themselves.
set(CMAKE_AUTOMOC ON)
add_library(tessera_ui
  main_window.cc
  main_window.h
  project_session.cc
  project_session.h
  start_page.cc
  start_page.h
)
target_include_directories(tessera_ui PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(tessera_ui PUBLIC Qt6::Widgets tessera_io)
tessera_target_warnings(tessera_ui)
