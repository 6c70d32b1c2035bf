# saloam-kitti2pcap: the fitted calibration and the round trip (synthetic and the real scans).
# One shard per case: under ASan the real scans' round trip alone takes about a minute, and two
# shards left it with the synthetic cones (92 s of the ASan phase's 104 s).
saloam_add_test(test_kitti2pcap SOURCES test_kitti2pcap.cpp LIBS saloam_kitti2pcap saloam_sim_output LABELS asan TIMEOUT 600
                SHARDS 5)
