#pragma once

// The catalogue of built-in initializers, a library of its own so that the tests can use it too.

#include "planning/registry.h"

namespace warmstart {

// Adds every built-in initializer, the classical ones (initializers/) and the network's
// (learning/): one sorted list, one line per initializer. It lives at the top so that neither
// folder depends on the other.
void RegisterBuiltinInitializers(InitializerRegistry* registry);

}  // namespace warmstart
