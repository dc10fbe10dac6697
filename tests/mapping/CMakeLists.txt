find_package(PNG REQUIRED)
warmstart_add_test(esdf_test esdf_test.cc LIBS warmstart_mapping)
warmstart_add_test(mapping_config_test mapping_config_test.cc LIBS warmstart_mapping)
warmstart_add_test(occupancy_map_test occupancy_map_test.cc LIBS warmstart_mapping)
warmstart_add_test(row_ray_ends_test row_ray_ends_test.cc LIBS warmstart_mapping)
warmstart_add_test(map_io_test map_io_test.cc LIBS warmstart_mapping PNG::PNG)
# Against rendered worlds: links sensors and worlds (the mapping library itself never does).
warmstart_add_test(rendered_mapping_test rendered_mapping_test.cc
                   LIBS warmstart_mapping warmstart_sensors warmstart_worlds)
