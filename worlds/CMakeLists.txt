find_package(fcl REQUIRED)
find_package(sdformat12 REQUIRED)
find_package(assimp REQUIRED)

add_library(warmstart_worlds
  collision_world.cc
  known_map.cc
  mesh_distance_tree.cc
  mesh_loading.cc
  mesh_obstacle.cc
  mesh_ray_bins.cc
  mesh_topology.cc
  problem_file.cc
  scene_generator.cc
  sdf_geometry.cc
  sdf_import.cc
  sdf_paths.cc
  sdf_state.cc
  top_view_svg.cc
  triangle_mesh.cc
  world.cc
  world_file.cc
  world_json.cc
  world_stats.cc
)
target_include_directories(warmstart_worlds PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(warmstart_worlds PUBLIC warmstart_common warmstart_mapping
                      PRIVATE fcl sdformat12::sdformat12 assimp::assimp)
