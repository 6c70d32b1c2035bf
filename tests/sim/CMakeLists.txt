# The drive simulator (tools/sim): path, world, ray casting, sensor model, sidecar, whole drives.
saloam_add_test(test_sim_path SOURCES test_sim_path.cpp LIBS saloam_sim_motion)
saloam_add_test(test_sim_world SOURCES test_sim_world.cpp LIBS saloam_sim)
saloam_add_test(test_sim_raycast SOURCES test_sim_raycast.cpp LIBS saloam_sim_raycast)
saloam_add_test(test_worker_pool SOURCES test_worker_pool.cpp LIBS saloam_sim_raycast LABELS tsan)
saloam_add_test(test_sim_sensor SOURCES test_sim_sensor.cpp LIBS saloam_sim_sensor)
saloam_add_test(test_label_sidecar SOURCES test_label_sidecar.cpp LIBS saloam_sim_output LABELS asan)
saloam_add_test(test_sim_drive SOURCES test_sim_drive.cpp LIBS saloam_sim saloam_source saloam_kitti TIMEOUT 900)
# One revolution of the demo drive (rays built, cast, resolved), 1 and 2 threads.
saloam_add_benchmark(bench_sim SOURCES bench_sim.cpp LIBS saloam_sim)
