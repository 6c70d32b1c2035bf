saloam_add_test(test_daemon_config SOURCES test_daemon_config.cpp LIBS saloam_settings LABELS asan)
saloam_add_test(test_saloamd_udp SOURCES test_saloamd_udp.cpp LIBS saloam_source saloam_velodyne saloam_map
                DEPENDS saloamd saloam-replay saloam-listen TIMEOUT 120)
saloam_add_test(test_saloamd_notify SOURCES test_saloamd_notify.cpp LIBS saloam_source saloam_velodyne
                DEPENDS saloamd TIMEOUT 180)
# The QEMU CAN test: udp_tap runs in the guest only (not a ctest of its own).
add_executable(udp_tap udp_tap.cpp)
set_target_properties(udp_tap PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
saloam_target_options(udp_tap)
saloam_add_test(test_saloamd_vm SOURCES test_saloamd_vm.cpp LIBS saloam_can saloam_source saloam_velodyne
                nlohmann_json::nlohmann_json DEPENDS saloamd saloam-listen saloam-sim udp_tap TIMEOUT 240 LABELS vm)
saloam_add_test(test_daemon_status SOURCES test_daemon_status.cpp LIBS saloam_status LABELS asan tsan)
saloam_add_test(test_daemon_supervisor SOURCES test_daemon_supervisor.cpp LIBS saloam_supervisor LABELS asan)
saloam_add_test(test_daemon_logging SOURCES test_daemon_logging.cpp LIBS saloam_logging LABELS asan tsan)
saloam_add_test(test_daemon_app_parts SOURCES test_daemon_app_parts.cpp LIBS saloam_app LABELS asan tsan)
saloam_add_test(test_receiver SOURCES test_receiver.cpp LIBS saloam_app LABELS tsan)
# Not under the sanitizers: a sanitizer build never locks (its shadow memory is too large).
saloam_add_test(test_memory_lock SOURCES test_memory_lock.cpp LIBS saloam_app)
saloam_add_test(test_saloamd_cli SOURCES test_saloamd_cli.cpp DEPENDS saloamd TIMEOUT 120)
