# Filter 1: geometric gates, outliers and moving objects out, movable clusters marked.
saloam_add_library(saloam_preprocess DEPS saloam_parallel saloam_scan saloam_semantic nanoflann::nanoflann)
