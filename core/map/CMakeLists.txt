# The rolling cube map of frame-to-map mapping (A-LOAM's 21 x 21 x 11 cubes of 50 m, kept per
# label group) and its export to PCD / PLY.
saloam_add_library(saloam_map DEPS saloam_semantic Eigen3::Eigen)
