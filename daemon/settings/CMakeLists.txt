# saloamd's configuration: one description of every key (bind), read from YAML, printed as the
# documented default file and as the effective config.
saloam_add_library(saloam_settings DEPS saloam_config saloam_velodyne saloam_source saloam_can saloam_udp_pose
                   saloam_ring saloam_odometry saloam_pipeline saloam_labeller fmt::fmt)
