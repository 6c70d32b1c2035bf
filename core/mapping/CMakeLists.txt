# Frame-to-map mapping (METHOD.md section 4): local map and per-group k-d trees, A-LOAM's line
# and plane tests, the solve, the second dynamic filter and its visibility image.
saloam_add_library(saloam_mapping DEPS saloam_map saloam_odometry saloam_residuals saloam_features saloam_preprocess
                   saloam_semantic saloam_range_image saloam_scan saloam_parallel Ceres::ceres Eigen3::Eigen)
