# Ground segmentation: concentric-zone plane fitting on the range image.
saloam_add_library(saloam_ground DEPS saloam_parallel saloam_range_image Eigen3::Eigen)
