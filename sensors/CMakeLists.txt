find_package(embree 3 REQUIRED)
find_package(PNG REQUIRED)

add_library(warmstart_sensors
  depth_camera.cc
  depth_png.cc
  depth_preview.cc
  direct_row_tracer.cc
  ray_primitives.cc
  view_integration.cc
)
target_include_directories(warmstart_sensors PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(warmstart_sensors PUBLIC warmstart_worlds warmstart_mapping warmstart_common
                      PRIVATE embree PNG::PNG Threads::Threads)
# The ray-limit loop takes square roots; without errno to set, it vectorises. The intersection
# code, once in the same file, keeps the same options.
set_source_files_properties(depth_camera.cc direct_row_tracer.cc ray_primitives.cc
                            PROPERTIES COMPILE_OPTIONS "-fno-math-errno")
