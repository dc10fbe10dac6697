add_library(warmstart_reports
  planning_table.cc
  solves_table.cc
  run_records.cc
  statistics.cc
)
target_link_libraries(warmstart_reports PUBLIC warmstart_common)
