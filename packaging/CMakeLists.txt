# What `cmake --install` puts where, besides the executables (saloam_add_executable installs
# those to bin) and the unit (systemd/): the config to /etc/saloam, the DBC and the nominal
# calibrations to share/saloam, the docs to share/doc/saloam. CPack makes a .deb of the same.
include(GNUInstallDirs)

install(FILES ${PROJECT_SOURCE_DIR}/config/saloamd.yaml DESTINATION ${CMAKE_INSTALL_FULL_SYSCONFDIR}/saloam)
install(FILES ${PROJECT_SOURCE_DIR}/config/saloam.dbc DESTINATION ${CMAKE_INSTALL_DATADIR}/saloam)
install(FILES ${PROJECT_SOURCE_DIR}/config/calibration/hdl64e_s2_nominal.yaml
              ${PROJECT_SOURCE_DIR}/config/calibration/hdl64e_s3_nominal.yaml
        DESTINATION ${CMAKE_INSTALL_DATADIR}/saloam/calibration)
file(GLOB _saloam_docs ${PROJECT_SOURCE_DIR}/docs/*.md)
install(FILES ${PROJECT_SOURCE_DIR}/README.md ${_saloam_docs} DESTINATION ${CMAKE_INSTALL_DOCDIR})

# The .deb: `cpack -G DEB` in the build folder (tests/systemd/test_install_package.cpp).
set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME saloam)
set(CPACK_PACKAGE_VENDOR "saloam")
set(CPACK_PACKAGE_CONTACT "saloam maintainers <saloam@localhost>")
set(CPACK_PACKAGING_INSTALL_PREFIX ${CMAKE_INSTALL_PREFIX})  # the unit names paths under it
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SECTION misc)
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)  # dpkg-shlibdeps: the Debian libraries the binaries link
set(CPACK_DEBIAN_PACKAGE_DESCRIPTION
    "Semantic LiDAR odometry daemon for the Velodyne HDL-64E\n saloamd reads Velodyne packets (live UDP or a pcap replay) and publishes a 6-DoF pose on\n CAN (config/saloam.dbc) and UDP, as a hardened systemd service (Type=notify, watchdog).")
# /etc/saloam/saloamd.yaml is a conffile: local edits survive upgrades.
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/conffiles "${CMAKE_INSTALL_FULL_SYSCONFDIR}/saloam/saloamd.yaml\n")
set(CPACK_DEBIAN_PACKAGE_CONTROL_EXTRA ${CMAKE_CURRENT_BINARY_DIR}/conffiles)
include(CPack)
