# saloam-eval: APE / RPE (evo) and the KITTI relative error, a table, JSON and a PNG plot.
saloam_add_executable(saloam-eval SOURCES main.cpp report.cpp plot.cpp
                      DEPS saloam_eval nlohmann_json::nlohmann_json saloam_cli CLI11::CLI11 PkgConfig::CAIRO fmt::fmt)
