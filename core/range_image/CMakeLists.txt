# Range image of a scan: points ordered by ring and azimuth, for the labeller's neighbourhoods.
saloam_add_library(saloam_range_image DEPS saloam_parallel saloam_scan)
