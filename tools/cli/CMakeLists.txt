# What the saloam-* tools share: option checks with readable messages, their output folders made.
saloam_add_library(saloam_cli DEPS CLI11::CLI11)
