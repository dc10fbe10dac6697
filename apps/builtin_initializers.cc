#include "apps/builtin_initializers.h"

#include "initializers/astar_initializer.h"
#include "initializers/multistart_initializer.h"
#include "initializers/ompl_initializer.h"
#include "initializers/previous_initializer.h"
#include "initializers/uniform_initializer.h"
#include "learning/neural_initializer.h"

namespace warmstart {

// No self-registering statics: an entry missing here is missing everywhere, visibly.
void RegisterBuiltinInitializers(InitializerRegistry* registry) {
  registry->Add(AstarInitializerInfo());
  registry->Add(MultistartInitializerInfo());
  registry->Add(NeuralInitializerInfo());
  registry->Add(NeuralRawInitializerInfo());
  registry->Add(OmplInitializerInfo());
  registry->Add(PreviousInitializerInfo());
  registry->Add(UniformInitializerInfo());
}

}  // namespace warmstart
