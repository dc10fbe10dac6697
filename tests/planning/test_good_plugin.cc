// A plugin that registers one initializer, for registry_test.
#include "initializers/uniform_initializer.h"
#include "planning/registry.h"

extern "C" void warmstart_register_initializers(warmstart::InitializerRegistry* registry) {
  warmstart::InitializerInfo info = warmstart::UniformInitializerInfo();
  info.name = "plugin-uniform";
  info.summary = "uniform, registered from a plugin";
  registry->Add(info);
}
