# SemanticKITTI classes and label groups; label sources (precomputed files, sidecar) and the
# label metrics (Patchwork++ ground protocol, class IoU).
saloam_add_library(saloam_semantic DEPS saloam_scan saloam_kitti)
