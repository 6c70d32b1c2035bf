# saloam-label: the rule-based labeller offline, on KITTI .bin scans or decoded Velodyne pcaps,
# scored against ground truth (SemanticKITTI .label or a label sidecar) when given.
saloam_add_executable(saloam-label SOURCES main.cpp kitti_mode.cpp pcap_mode.cpp label_summary.cpp
  DEPS saloam_labeller saloam_kitti saloam_parallel saloam_semantic saloam_source saloam_velodyne saloam_cli CLI11::CLI11 fmt::fmt)
