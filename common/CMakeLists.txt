find_package(PNG REQUIRED)
add_library(warmstart_common
  config_archive.cc
  json_reader.cc
  png_file.cc
  trajectory.cc
)
target_include_directories(warmstart_common PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
                                                  $<INSTALL_INTERFACE:include/warmstart>)
target_link_libraries(warmstart_common PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json
                      PRIVATE PNG::PNG)
