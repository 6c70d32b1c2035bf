saloam_add_test(test_filter SOURCES test_filter.cpp LIBS saloam_preprocess saloam_kitti LABELS asan tsan)
saloam_add_test(test_radix_sort SOURCES test_radix_sort.cpp LIBS saloam_preprocess LABELS asan)
saloam_add_test(test_kd_tree SOURCES test_kd_tree.cpp LIBS saloam_preprocess LABELS asan)
