# warmstart_learning: the dataset format, the model's config and normalisation, and the
# recorder interface (no libtorch).
add_library(warmstart_learning
  dataset.cc
  fast_net.cc
  model_config.cc
  recorder.cc
)
target_link_libraries(warmstart_learning PUBLIC warmstart_common)

# warmstart_learning_torch: the NEO network, training and inference. The only library that
# compiles <torch/torch.h> (model.cc, trainer.cc); its headers carry no torch types.
find_package(Torch QUIET)
if(Torch_FOUND)
  add_library(warmstart_learning_torch
    model.cc
    trainer.cc
  )
  target_link_libraries(warmstart_learning_torch PUBLIC warmstart_learning
                        PRIVATE ${TORCH_LIBRARIES})
endif()

# warmstart_learning_record: records datasets by flying the expert through the simulator.
add_library(warmstart_learning_record expert_dataset.cc)
target_link_libraries(warmstart_learning_record PUBLIC warmstart_learning warmstart_sim)
