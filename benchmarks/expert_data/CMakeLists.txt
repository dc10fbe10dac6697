# warmstart_expert_data: records training datasets (learning/'s format) by flying the expert
# through the simulator. Kept out of learning/ so the network never depends on the simulator.
add_library(warmstart_expert_data
  expert_dataset.cc
  recorder.cc
)
target_link_libraries(warmstart_expert_data PUBLIC warmstart_learning warmstart_sim
                      warmstart_worlds warmstart_common)
