# saloam-sim: an HDL-64E drive simulator. One library per sub-folder:
#   motion/   ego path (C2 spline), parametric paths, stations             -> saloam_sim_motion
#   world/    roads, world plan, tiles and meshes                            -> saloam_sim_world
#   traffic/  road users, their lanes and the traffic plan                   -> saloam_sim_traffic
#   sensor/   HDL-64E timing and beams (drivers/velodyne), return model      -> saloam_sim_sensor
#   output/   label sidecar, SemanticKITTI folders, previews                 -> saloam_sim_output
#   raycast/  Embree scene of tiles and moving instances, worker pool        -> saloam_sim_raycast
# and here the drive itself (scene, windows of rays, scan outputs)           -> saloam_sim
saloam_add_subdirectories()
saloam_add_library(saloam_sim
  SOURCES scene.cpp simulator.cpp world_streamer.cpp window_rays.cpp scan_outputs.cpp
  DEPS saloam_sim_traffic saloam_sim_sensor saloam_sim_output saloam_sim_raycast saloam_source saloam_velodyne saloam_trajectory)
saloam_add_executable(saloam-sim SOURCES main.cpp DEPS saloam_sim saloam_cli CLI11::CLI11)
