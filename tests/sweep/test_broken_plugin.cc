// A plugin of deliberately broken initializers, for the tests that check a misbehaving plugin
// never takes a sweep down:
//   broken-throw       throws from Initialize
//   broken-nan         returns a guess full of NaN
//   broken-wrong-size  returns a guess with the wrong number of waypoints and durations
//   broken-raw-wrong-size  the same, for a planner that does not optimize its guess
//   broken-oversleep   sleeps "sleep_s" (default 30 s) whatever its deadline
//   broken-segfault    raises SIGSEGV
//   broken-abort       calls abort()
#include <chrono>
#include <csignal>
#include <cstdlib>
#include <limits>
#include <stdexcept>
#include <thread>

#include "common/json_reader.h"
#include "initializers/uniform_initializer.h"
#include "planning/registry.h"

namespace {

using warmstart::Deadline;
using warmstart::InitResult;
using warmstart::Observation;

enum class Fault { kThrow, kNan, kWrongSize, kOversleep, kSegfault, kAbort };

class BrokenInitializer : public warmstart::Initializer {
 public:
  BrokenInitializer(Fault fault, double sleep_s) : fault_(fault), sleep_s_(sleep_s) {}

  InitResult Initialize(const Observation& obs, const Deadline&) const override {
    InitResult result;
    result.status = warmstart::InitStatus::kOk;
    warmstart::InitialGuess guess = warmstart::UniformInitializer().Guess(obs);
    switch (fault_) {
      case Fault::kThrow:
        throw std::runtime_error("broken-throw: this initializer always throws");
      case Fault::kNan:
        guess.waypoints.setConstant(std::numeric_limits<double>::quiet_NaN());
        guess.durations_s.setConstant(std::numeric_limits<double>::quiet_NaN());
        break;
      case Fault::kWrongSize:
        guess.waypoints = Eigen::MatrixXd::Ones(obs.dimension + 1, obs.piece_count + 3);
        guess.durations_s = Eigen::VectorXd::Ones(1);
        break;
      case Fault::kOversleep:
        std::this_thread::sleep_for(std::chrono::duration<double>(sleep_s_));
        break;
      case Fault::kSegfault:
        std::raise(SIGSEGV);
        break;
      case Fault::kAbort:
        std::abort();
    }
    result.candidates.push_back(guess);
    return result;
  }

 private:
  Fault fault_;
  double sleep_s_;
};

void Add(warmstart::InitializerRegistry* registry, const std::string& name, Fault fault,
         bool optimize = true) {
  warmstart::InitializerInfo info;
  info.name = name;
  info.summary = "deliberately broken (tests)";
  info.default_config = {{"sleep_s", 30.0}};
  info.optimize_candidates = optimize;
  info.factory = [fault](warmstart::JsonObjectReader r) {
    const double sleep_s = r.NonNegativeNumber("sleep_s", 30.0);
    r.ExpectNoUnknownKeys();
    return std::make_unique<BrokenInitializer>(fault, sleep_s);
  };
  registry->Add(info);
}

}  // namespace

extern "C" void warmstart_register_initializers(warmstart::InitializerRegistry* registry) {
  Add(registry, "broken-throw", Fault::kThrow);
  Add(registry, "broken-nan", Fault::kNan);
  Add(registry, "broken-wrong-size", Fault::kWrongSize);
  Add(registry, "broken-raw-wrong-size", Fault::kWrongSize, /*optimize=*/false);
  Add(registry, "broken-oversleep", Fault::kOversleep);
  Add(registry, "broken-segfault", Fault::kSegfault);
  Add(registry, "broken-abort", Fault::kAbort);
}
