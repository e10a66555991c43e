add_executable(tessera-studio main.cc)
target_include_directories(tessera-studio PRIVATE ${TESSERA_GENERATED_DIR})
target_link_libraries(tessera-studio PRIVATE tessera_ui)
tessera_target_warnings(tessera-studio)

# Installed with the CLI (docs/studio.md): the program, its desktop entry and its icon.
include(GNUInstallDirs)
install(TARGETS tessera-studio RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(FILES share/tessera-studio.desktop DESTINATION ${CMAKE_INSTALL_DATADIR}/applications)
install(FILES share/tessera-studio.svg
        DESTINATION ${CMAKE_INSTALL_DATADIR}/icons/hicolor/scalable/apps)
