# What `cmake --install build/release --prefix P` puts in place, and the .deb CPack makes of it
# (docs/install.md). The programs find their data at <prefix>/bin/../share/flowsculpt
# (src/io/data_dir.cpp), so the layout below is fixed: bin/ and share/, whatever GNUInstallDirs
# would say.
install(TARGETS flowsculpt flowsculpt-studio RUNTIME DESTINATION bin)
install(DIRECTORY ${CMAKE_SOURCE_DIR}/scenes ${CMAKE_SOURCE_DIR}/presets DESTINATION share/flowsculpt)
install(FILES ${CMAKE_SOURCE_DIR}/apps/studio/desktop/flowsculpt-studio.desktop DESTINATION share/applications)
install(FILES ${CMAKE_SOURCE_DIR}/apps/studio/desktop/flowsculpt-studio.png
        DESTINATION share/icons/hicolor/256x256/apps)
install(FILES ${CMAKE_SOURCE_DIR}/README.md ${CMAKE_SOURCE_DIR}/CHANGELOG.md DESTINATION share/doc/flowsculpt)

# `cpack --config build/release/CPackConfig.cmake`: flowsculpt_VERSION_ARCH.deb for Debian 12,
# its library dependencies found by dpkg-shlibdeps, plus the Mesa EGL / DRI drivers that the
# headless renderer loads at run time (no program links them).
set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME flowsculpt)
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_PACKAGE_CONTACT "flowsculpt maintainers <flowsculpt@localhost>")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "fluid-art studio: 2D SPH liquid shaped by control strokes, 3D curl-noise sketching")
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SECTION graphics)
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
set(CPACK_DEBIAN_PACKAGE_DEPENDS "libegl-mesa0, libgl1-mesa-dri")
set(CPACK_DEBIAN_PACKAGE_RECOMMENDS "xdg-user-dirs")
set(CPACK_STRIP_FILES ON)
set(CPACK_DEBIAN_COMPRESSION_TYPE gzip)
include(CPack)
