# Feature extraction: semantic (labels define candidates) and geometric (A-LOAM curvature).
saloam_add_library(saloam_features DEPS saloam_parallel saloam_preprocess saloam_semantic)
