# saloam-run: the whole pipeline offline on a KITTI sequence or a Velodyne capture.
saloam_add_executable(saloam-run SOURCES main.cpp scan_sources.cpp run_report.cpp
                      DEPS saloam_pipeline saloam_map saloam_kitti saloam_trajectory saloam_source saloam_velodyne saloam_labeller saloam_semantic saloam_settings
                           nlohmann_json::nlohmann_json CLI11::CLI11 fmt::fmt)
