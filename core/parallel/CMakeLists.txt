# Fork-join inside a stage: a persistent helper thread that takes one task while the caller
# does another; background scheduling for the threads off a scan's critical path.
saloam_add_library(saloam_parallel DEPS Threads::Threads)
