# saloamd's threads and their wiring: receiver, decoder, labeller, publisher, the supervisor
# loop (signals, status, watchdog), map export. The nominal calibrations are compiled in.
file(READ ${PROJECT_SOURCE_DIR}/config/calibration/hdl64e_s2_nominal.yaml SALOAM_CAL_S2)
file(READ ${PROJECT_SOURCE_DIR}/config/calibration/hdl64e_s3_nominal.yaml SALOAM_CAL_S3)
configure_file(builtin_calibration.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/builtin_calibration.cpp @ONLY)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS
             ${PROJECT_SOURCE_DIR}/config/calibration/hdl64e_s2_nominal.yaml
             ${PROJECT_SOURCE_DIR}/config/calibration/hdl64e_s3_nominal.yaml)

file(GLOB _app_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
saloam_add_library(saloam_app
  SOURCES ${_app_sources} ${CMAKE_CURRENT_BINARY_DIR}/builtin_calibration.cpp
  DEPS saloam_parallel saloam_settings saloam_logging saloam_status saloam_supervisor saloam_source saloam_velodyne saloam_can
       saloam_udp_pose saloam_ring saloam_scan saloam_pose saloam_pipeline saloam_map saloam_labeller saloam_semantic
       spdlog::spdlog fmt::fmt Threads::Threads)
