# warmstart_learning: the network's input encoding, the dataset format, the model's config and
# normalisation, the model card, the registry entries of the neural initializers and the loader
# of the network library (no libtorch).
add_library(warmstart_learning
  dataset.cc
  fast_net.cc
  model_card.cc
  model_config.cc
  model_interface.cc
  network_input.cc
  neural_initializer_info.cc
  torch_library.cc
)
target_link_libraries(warmstart_learning PUBLIC warmstart_planning warmstart_common
                      PRIVATE ${CMAKE_DL_LIBS})

# warmstart_learning_torch: the NEO network, training, inference and the `neural` and
# `neural-raw` initializers, TorchScript modules; the only library that compiles <torch/torch.h>
# (model.cc, trainer.cc) or <torch/script.h> (torchscript_model.cc), and its headers carry no
# torch types. A shared library that the CLI opens only when it needs it
# (learning/torch_library.h); tests and benchmarks link it. Without libtorch the two initializers
# are registered as unavailable (neural_initializer_info.cc).
find_package(Torch QUIET)
if(Torch_FOUND)
  add_library(warmstart_learning_torch SHARED
    model.cc
    neural_initializer.cc
    torch_library_entry.cc
    torchscript_model.cc
    trainer.cc
  )
  target_link_libraries(warmstart_learning_torch PUBLIC warmstart_learning
                        PRIVATE ${TORCH_LIBRARIES})
  set_source_files_properties(neural_initializer.cc PROPERTIES
    COMPILE_DEFINITIONS "WARMSTART_SOURCE_DIR=\"${PROJECT_SOURCE_DIR}\"")
  set_source_files_properties(torch_library.cc PROPERTIES COMPILE_DEFINITIONS
    "WARMSTART_TORCH_LIBRARY_BUILD_PATH=\"$<TARGET_FILE:warmstart_learning_torch>\"")
  set_source_files_properties(neural_initializer_info.cc PROPERTIES COMPILE_DEFINITIONS
    WARMSTART_WITH_TORCH=1)
  install(TARGETS warmstart_learning_torch LIBRARY DESTINATION lib)
endif()

# The network's conv kernel runs on the widest instruction set the CPU has (fast_net.cc); without
# fused multiply-add every one gives the same bits.
set_source_files_properties(fast_net.cc PROPERTIES COMPILE_OPTIONS "-ffp-contract=off")
