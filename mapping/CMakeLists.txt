add_library(warmstart_mapping
  esdf.cc
)
target_include_directories(warmstart_mapping PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(warmstart_mapping PUBLIC warmstart_common Threads::Threads)
