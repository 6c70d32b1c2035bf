# The status report: latency histogram (lock-free, one writer), sensor presence, rates and
# changes over the reporting period.
saloam_add_library(saloam_status DEPS saloam_udp_pose saloam_pose fmt::fmt)
