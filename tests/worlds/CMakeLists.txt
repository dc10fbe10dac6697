warmstart_add_test(world_test world_test.cc LIBS warmstart_worlds)
warmstart_add_test(scene_generator_test scene_generator_test.cc LIBS warmstart_worlds)
warmstart_add_test(world_json_test world_json_test.cc LIBS warmstart_worlds)
warmstart_add_test(sdf_import_test sdf_import_test.cc LIBS warmstart_worlds)
warmstart_add_test(collision_world_test collision_world_test.cc LIBS warmstart_worlds)
warmstart_add_test(top_view_svg_test top_view_svg_test.cc LIBS warmstart_worlds)
warmstart_add_test(known_map_test known_map_test.cc LIBS warmstart_worlds)
warmstart_add_test(world_file_test world_file_test.cc LIBS warmstart_worlds GTest::gmock)
warmstart_add_test(world_stats_test world_stats_test.cc LIBS warmstart_worlds GTest::gmock)
warmstart_add_test(tilted_obstacle_test tilted_obstacle_test.cc LIBS warmstart_worlds GTest::gmock)
warmstart_add_test(mesh_obstacle_test mesh_obstacle_test.cc LIBS warmstart_worlds GTest::gmock)
warmstart_add_test(triangle_mesh_test triangle_mesh_test.cc LIBS warmstart_worlds)
add_test(NAME worlds.scene_difficulty
         COMMAND ${WARMSTART_TEST_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/scene_difficulty_test.py
                 --source ${PROJECT_SOURCE_DIR}
                 --work ${CMAKE_CURRENT_BINARY_DIR}/scene-difficulty-work)
