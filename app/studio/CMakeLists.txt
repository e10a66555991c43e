add_executable(tessera-studio main.cc)
target_include_directories(tessera-studio PRIVATE ${TESSERA_GENERATED_DIR})
target_link_libraries(tessera-studio PRIVATE tessera_ui)
tessera_target_warnings(tessera-studio)
