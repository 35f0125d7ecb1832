# cmake --install: the libraries, headers and package config (component dev), the thicket
# command with its default configuration and plotting script (component runtime); cpack -G DEB
# makes one Debian package of each.
set(THICKET_CONFIG_INSTALL_DIR ${CMAKE_INSTALL_DATADIR}/thicket/config)
set(THICKET_CMAKE_INSTALL_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/thicket)

install(DIRECTORY include/thicket DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} COMPONENT dev)
install(EXPORT thicketTargets NAMESPACE thicket:: DESTINATION ${THICKET_CMAKE_INSTALL_DIR}
        COMPONENT dev)
configure_package_config_file(cmake/thicketConfig.cmake.in
                              ${CMAKE_BINARY_DIR}/cmake/thicketConfig.cmake
                              INSTALL_DESTINATION ${THICKET_CMAKE_INSTALL_DIR}
                              PATH_VARS THICKET_CONFIG_INSTALL_DIR)
write_basic_package_version_file(${CMAKE_BINARY_DIR}/cmake/thicketConfigVersion.cmake
                                 COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_BINARY_DIR}/cmake/thicketConfig.cmake
              ${CMAKE_BINARY_DIR}/cmake/thicketConfigVersion.cmake
        DESTINATION ${THICKET_CMAKE_INSTALL_DIR} COMPONENT dev)

install(TARGETS thicket RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT runtime)
install(DIRECTORY config/ DESTINATION ${THICKET_CONFIG_INSTALL_DIR} COMPONENT runtime)
install(PROGRAMS scripts/plot_experiment.py DESTINATION ${CMAKE_INSTALL_DATADIR}/thicket/scripts
        COMPONENT runtime)

set(CPACK_PACKAGE_NAME thicket)
set(CPACK_PACKAGE_VENDOR "thicket")
set(CPACK_PACKAGE_CONTACT "thicket developers <thicket@localhost>")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY
    "Deliberative monocular flight through clutter (Dey, Shankar, Zeng et al.)")
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_GENERATOR DEB)
set(CPACK_DEB_COMPONENT_INSTALL ON)
set(CPACK_COMPONENTS_ALL runtime dev)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SECTION science)
# The command's shared libraries, found by dpkg-shlibdeps; the plots need matplotlib.
set(CPACK_DEBIAN_RUNTIME_PACKAGE_NAME thicket)
set(CPACK_DEBIAN_RUNTIME_PACKAGE_SHLIBDEPS ON)
set(CPACK_DEBIAN_RUNTIME_PACKAGE_RECOMMENDS "python3-matplotlib")
# The headers and static libraries need the development packages their headers include.
set(CPACK_DEBIAN_DEV_PACKAGE_NAME thicket-dev)
set(CPACK_DEBIAN_DEV_PACKAGE_DEPENDS
    "thicket (= ${PROJECT_VERSION}), libopencv-dev (>= 4.5), libpng-dev, libjpeg-dev, libtiff-dev, libeigen3-dev (>= 3.4), libyaml-cpp-dev, nlohmann-json3-dev, libboost-dev, cmake (>= 3.25)")
include(CPack)
