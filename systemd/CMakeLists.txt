# The systemd unit: saloamd.service for the install (ExecStart in the installed bin folder) and
# a copy pointing at the build tree's saloamd, which `systemd-analyze verify` needs (it refuses
# a unit whose ExecStart binary does not exist). tests/systemd checks both.
include(GNUInstallDirs)
set(SALOAM_CONFIG_FILE ${CMAKE_INSTALL_FULL_SYSCONFDIR}/saloam/saloamd.yaml)
set(SALOAM_DOC_DIR ${CMAKE_INSTALL_FULL_DOCDIR})

set(SALOAM_BIN_DIR ${CMAKE_INSTALL_FULL_BINDIR})
configure_file(saloamd.service.in ${CMAKE_CURRENT_BINARY_DIR}/saloamd.service @ONLY)
set(SALOAM_BIN_DIR ${CMAKE_BINARY_DIR}/bin)
configure_file(saloamd.service.in ${CMAKE_CURRENT_BINARY_DIR}/build-tree/saloamd.service @ONLY)

# Debian's systemd reads /lib/systemd/system; under a /usr prefix this is usr/lib/systemd/system,
# the same folder on a merged-/usr system (Debian 12).
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/saloamd.service DESTINATION lib/systemd/system)
