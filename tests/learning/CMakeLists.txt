warmstart_add_test(dataset_test dataset_test.cc LIBS warmstart_learning GTest::gmock)
if(TARGET warmstart_learning_torch)
  find_package(Torch QUIET)  # model_test writes archives by hand
  warmstart_add_test(model_test model_test.cc LIBS warmstart_learning_torch GTest::gmock
                     "${TORCH_LIBRARIES}")
  warmstart_add_test(trainer_test trainer_test.cc LIBS warmstart_learning_torch GTest::gmock)
  warmstart_add_test(neural_initializer_test neural_initializer_test.cc
                     LIBS warmstart_builtin_initializers warmstart_learning_torch GTest::gmock)
  # Writes TorchScript modules with torch::jit::Module.
  warmstart_add_test(torchscript_model_test torchscript_model_test.cc
                     LIBS warmstart_builtin_initializers warmstart_learning_torch GTest::gmock
                     "${TORCH_LIBRARIES}")
endif()
warmstart_add_test(fast_net_test fast_net_test.cc LIBS warmstart_learning)
# Its reference conv must round each product as fast_net.cc does (no fused multiply-add).
set_source_files_properties(fast_net_test.cc PROPERTIES COMPILE_OPTIONS "-ffp-contract=off")
