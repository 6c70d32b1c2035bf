# Progress checks of every stage and the systemd notifications (READY, WATCHDOG, STATUS,
# STOPPING) through libsystemd's sd_notify.
saloam_add_library(saloam_supervisor DEPS PkgConfig::SYSTEMD fmt::fmt)
