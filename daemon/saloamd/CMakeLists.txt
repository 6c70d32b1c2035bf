# The saloamd executable (build/bin/saloamd).
saloam_add_executable(saloamd SOURCES main.cpp DEPS saloam_app CLI11::CLI11 fmt::fmt)
target_compile_definitions(saloamd PRIVATE SALOAM_VERSION="${PROJECT_VERSION}")
