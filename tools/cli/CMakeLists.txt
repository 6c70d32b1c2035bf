# What the saloam-* tools' command lines share: option checks with readable messages.
saloam_add_library(saloam_cli DEPS CLI11::CLI11)
