saloam_add_test(test_number_checks SOURCES test_number_checks.cpp LIBS saloam_cli LABELS asan)
