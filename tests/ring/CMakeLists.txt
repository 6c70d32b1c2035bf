saloam_add_test(test_spsc_ring SOURCES test_spsc_ring.cpp LIBS saloam_ring LABELS asan)
saloam_add_test(test_spsc_ring_stress SOURCES test_spsc_ring_stress.cpp LIBS saloam_ring LABELS tsan TIMEOUT 120)
saloam_add_benchmark(bench_spsc_ring SOURCES bench_spsc_ring.cpp LIBS saloam_ring saloam_velodyne)
