# The rule-based labeller (no neural network): ground, outliers, range-image segments named by
# their shape; and the label source that runs it.
saloam_add_library(saloam_labeller DEPS saloam_ground saloam_parallel saloam_range_image saloam_semantic Eigen3::Eigen)
