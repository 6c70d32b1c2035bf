# saloam-kitti2pcap: the fitted calibration and the round trip (synthetic and the real scans).
saloam_add_test(test_kitti2pcap SOURCES test_kitti2pcap.cpp LIBS saloam_kitti2pcap saloam_sim_output LABELS asan TIMEOUT 600
                SHARDS 2)
