saloam_add_test(test_pipeline SOURCES test_pipeline.cpp ../mapping/synthetic_scene.cpp LIBS saloam_pipeline
                LABELS tsan TIMEOUT 900 SHARDS 2)
saloam_add_test(test_channel SOURCES test_channel.cpp LIBS saloam_pipeline LABELS tsan)
saloam_add_test(test_saloam_run SOURCES test_saloam_run.cpp LIBS saloam_map saloam_trajectory nlohmann_json::nlohmann_json DEPENDS saloam-run
                TIMEOUT 600)
saloam_add_test(test_simulated_drive SOURCES test_simulated_drive.cpp LIBS saloam_eval saloam_trajectory
                nlohmann_json::nlohmann_json DEPENDS saloam-run saloam-sim TIMEOUT 1200)
