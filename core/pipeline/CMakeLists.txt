# The pipeline of METHOD.md section 0 on two threads (odometry, mapping), its queues, the map
# correction hand-over and the published pose.
saloam_add_library(saloam_pipeline DEPS saloam_map saloam_mapping saloam_odometry saloam_parallel saloam_ring saloam_pose saloam_scan saloam_semantic
                   Threads::Threads)
