# warmstart_learning: the dataset format, the model's config and normalisation, the Eigen
# inference path (no libtorch).
add_library(warmstart_learning
  dataset.cc
  fast_net.cc
  model_config.cc
)
target_link_libraries(warmstart_learning PUBLIC warmstart_planning warmstart_common)

# warmstart_learning_torch: the NEO network, training, inference and the `neural` and
# `neural-raw` initializers. The only library that compiles <torch/torch.h> (model.cc,
# trainer.cc); its headers carry no torch types. Without libtorch the two initializers are
# registered as unavailable (neural_initializer_unavailable.cc).
find_package(Torch QUIET)
if(Torch_FOUND)
  add_library(warmstart_learning_torch
    model.cc
    neural_initializer.cc
    trainer.cc
  )
  target_link_libraries(warmstart_learning_torch PUBLIC warmstart_learning
                        PRIVATE ${TORCH_LIBRARIES})
  set_source_files_properties(neural_initializer.cc PROPERTIES
    COMPILE_DEFINITIONS "WARMSTART_SOURCE_DIR=\"${PROJECT_SOURCE_DIR}\"")
else()
  target_sources(warmstart_learning PRIVATE neural_initializer_unavailable.cc)
endif()
