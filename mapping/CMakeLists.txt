add_library(warmstart_mapping
  esdf.cc
  map_io.cc
  mapping_config.cc
  occupancy_map.cc
  occupancy_ray_casting.cc
  row_ray_ends.cc
)
target_include_directories(warmstart_mapping PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(warmstart_mapping PUBLIC warmstart_common Threads::Threads)
# RowRayEnds has AVX2/AVX-512 clones that must round as the baseline does: no FMA contraction;
# without trapping math GCC if-converts its selections, so that it vectorises.
set_source_files_properties(row_ray_ends.cc PROPERTIES COMPILE_OPTIONS
                            "-ffp-contract=off;-fno-trapping-math")
