# The unit (systemd-analyze verify / security) and the install tree and .deb.
saloam_add_test(test_systemd_unit SOURCES test_systemd_unit.cpp DEPENDS saloamd TIMEOUT 60)
# The install tree holds every tool: the test builds them all first.
saloam_add_test(test_install_package SOURCES test_install_package.cpp TIMEOUT 300
  DEPENDS saloamd saloam-decode saloam-eval saloam-kitti2pcap saloam-listen saloam-replay saloam-sim)
