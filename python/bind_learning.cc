// The network's input encoding, datasets and models (submodule `learning`).
#include "python/bindings.h"

namespace warmstart::python {

void BindLearning(py::module_& m) { m.def_submodule("learning", "the NEO network's inputs and models"); }

}  // namespace warmstart::python
