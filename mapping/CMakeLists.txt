add_library(warmstart_mapping
  esdf.cc
  map_io.cc
  mapping_config.cc
  occupancy_map.cc
)
target_include_directories(warmstart_mapping PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(warmstart_mapping PUBLIC warmstart_common Threads::Threads)
