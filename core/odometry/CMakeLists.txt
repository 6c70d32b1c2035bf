# Deskew, per-group correspondences, the frame-to-frame solve, degeneracy (METHOD.md section 3).
saloam_add_library(saloam_odometry DEPS saloam_features saloam_parallel saloam_preprocess saloam_residuals saloam_pose
                   saloam_scan Ceres::ceres Eigen3::Eigen)
