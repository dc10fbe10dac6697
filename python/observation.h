#pragma once

// warmstart.Observation: what an initializer sees, as Python sees it. Either borrowed (the
// observation of one Initialize call, given to a Python initializer and released when the call
// returns, so that no array is copied unless Python asks for it) or owned (made from a problem,
// with whatever it points to kept alive by `owner`).

#include <memory>

#include "planning/initializer.h"
#include "python/bindings.h"

namespace warmstart::python {

class ObservationHandle {
 public:
  // Borrowed: valid until Release().
  explicit ObservationHandle(const Observation* borrowed) : observation_(borrowed) {}
  // Owned: `owner` keeps `observation` and what it points to alive.
  ObservationHandle(std::shared_ptr<const void> owner, const Observation* observation)
      : owner_(std::move(owner)), observation_(observation) {}

  // Throws std::runtime_error once released (an observation kept past its initializer call).
  const Observation& get() const;
  void Release() { observation_ = nullptr; }

 private:
  std::shared_ptr<const void> owner_;
  const Observation* observation_;
};

}  // namespace warmstart::python
