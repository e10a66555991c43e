# tessera_ui: Qt widgets over app/jobs and the project database (docs/studio.md). It links
# Tessera's libraries only; PCL's CMake targets stay out of here (docs/design.md, Build pitfalls
# on Debian 12), and widgets never read files themselves.
set(CMAKE_AUTOMOC ON)
add_library(tessera_ui
  annotate_view.cc
  annotate_view.h
  annotation_models.cc
  annotation_models.h
  cloud_panel.cc
  cloud_panel.h
  cloud_view.cc
  cloud_view.h
  error_text.cc
  error_text.h
  image_view.cc
  job_dialog.cc
  job_dialog.h
  image_view.h
  main_window.cc
  main_window.h
  project_session.cc
  recording_browser.cc
  recording_browser.h
  results_view.cc
  results_view.h
  review_models.cc
  review_models.h
  review_view.cc
  review_view.h
  project_session.h
  start_page.cc
  start_page.h
)
target_include_directories(tessera_ui PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(tessera_ui PUBLIC Qt6::Widgets Qt6::OpenGL Qt6::OpenGLWidgets Qt6::Charts tessera_jobs)
tessera_target_warnings(tessera_ui)
