add_library(warmstart_reports
  calibration_quantities.cc
  calibration_table.cc
  cases_table.cc
  paper_numbers.cc
  planning_table.cc
  planning_table_text.cc
  protocol_check.cc
  solves_table.cc
  run_records.cc
  ompl_benchmark.cc
  runs_csv.cc
  statistics.cc
  tracking_table.cc
)
find_package(SQLite3 REQUIRED)  # libsqlite3-dev: the Planner Arena database
target_link_libraries(warmstart_reports PUBLIC warmstart_common PRIVATE SQLite::SQLite3)
