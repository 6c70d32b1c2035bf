# saloam-kitti2pcap: KITTI / SemanticKITTI scans -> HDL-64E packets (motion compensation undone),
# fitted calibration, sweep motion, labels.
saloam_add_library(saloam_kitti2pcap SOURCES laser_fit.cpp motion_fit.cpp scan_packer.cpp convert.cpp
  DEPS saloam_kitti saloam_velodyne saloam_source saloam_sim_sensor saloam_sim_output saloam_trajectory
       saloam_odometry Ceres::ceres)
saloam_add_executable(saloam-kitti2pcap SOURCES main.cpp DEPS saloam_kitti2pcap saloam_cli CLI11::CLI11)
