# Logging for saloamd: the asynchronous spdlog logger (drops the oldest message rather than
# block), event queues that hot threads write instead of logging, and rate-limited warnings.
saloam_add_library(saloam_logging DEPS saloam_ring spdlog::spdlog fmt::fmt PkgConfig::SYSTEMD)
