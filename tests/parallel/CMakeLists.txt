saloam_add_test(test_helper_thread SOURCES test_helper_thread.cpp LIBS saloam_parallel LABELS asan tsan)
saloam_add_test(test_background SOURCES test_background.cpp LIBS saloam_parallel)
