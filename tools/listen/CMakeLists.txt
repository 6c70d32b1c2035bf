saloam_add_executable(saloam-listen
  SOURCES main.cpp listen_output.cpp udp_listener.cpp candump_checker.cpp
  DEPS saloam_can saloam_udp_pose saloam_trajectory saloam_cli CLI11::CLI11 fmt::fmt)
