// Initializers written in Python (python/python_initializer.h).
#include "python/python_initializer.h"

#include <chrono>
#include <cmath>
#include <sstream>

#include <pybind11/eigen.h>

#include "common/error.h"
#include "python/bindings.h"
#include "python/observation.h"

namespace warmstart::python {

SharedPyObject ShareWithoutGil(py::object object) {
  return SharedPyObject(new py::object(std::move(object)), [](py::object* held) {
    py::gil_scoped_acquire gil;
    delete held;
  });
}

namespace {

std::string Shape(const Eigen::Index rows, const Eigen::Index cols) {
  return std::to_string(rows) + " x " + std::to_string(cols);
}

// One (waypoints, durations) pair, checked against the observation's M and D.
InitialGuess GuessFromPython(const py::handle& pair, const Observation& obs) {
  const py::tuple parts = py::cast<py::tuple>(pair);
  if (parts.size() != 2) {
    throw std::invalid_argument("expected (waypoints, durations), got a sequence of " +
                                std::to_string(parts.size()));
  }
  InitialGuess guess;
  guess.waypoints = parts[0].cast<Eigen::MatrixXd>();
  guess.durations_s = parts[1].cast<Eigen::VectorXd>();
  const int m = obs.piece_count, d = obs.dimension;
  if (guess.waypoints.rows() != d || guess.waypoints.cols() != m - 1) {
    throw std::invalid_argument("waypoints: expected D x (M-1) = " + Shape(d, m - 1) + ", got " +
                                Shape(guess.waypoints.rows(), guess.waypoints.cols()));
  }
  if (guess.durations_s.size() != m) {
    throw std::invalid_argument("durations: expected M = " + std::to_string(m) + " values, got " +
                                std::to_string(guess.durations_s.size()));
  }
  if (!guess.waypoints.allFinite() || !guess.durations_s.allFinite()) {
    throw std::invalid_argument("the guess holds NaN or inf");
  }
  if ((guess.durations_s.array() <= 0).any()) {
    throw std::invalid_argument("durations: expected every value > 0");
  }
  return guess;
}

// initialize() returns (waypoints, durations), or a list of such pairs (candidates, best first).
std::vector<InitialGuess> CandidatesFromPython(const py::object& returned, const Observation& obs) {
  if (py::isinstance<py::list>(returned)) {
    std::vector<InitialGuess> candidates;
    for (const auto& pair : returned) candidates.push_back(GuessFromPython(pair, obs));
    if (candidates.empty()) throw std::invalid_argument("returned no candidates");
    return candidates;
  }
  return {GuessFromPython(returned, obs)};
}

class PythonInitializer : public Initializer {
 public:
  PythonInitializer(std::string name, SharedPyObject instance, bool reads_depth)
      : name_(std::move(name)), instance_(std::move(instance)), reads_depth_(reads_depth) {}

  bool ReadsDepth() const override { return reads_depth_; }

  // Whatever goes wrong in Python (an exception, a wrong shape, NaN) is a failed initializer
  // with the message, as for C++ initializers: the planner falls back and the flight goes on.
  InitResult Initialize(const Observation& obs, const Deadline&) const override {
    const auto t0 = std::chrono::steady_clock::now();
    InitResult result;
    {
      py::gil_scoped_acquire gil;
      auto handle = std::make_shared<ObservationHandle>(&obs);
      try {
        const py::object returned = instance_->attr("initialize")(handle);
        result.candidates = CandidatesFromPython(returned, obs);
        result.status = InitStatus::kOk;
      } catch (const std::exception& e) {
        result.status = InitStatus::kFailed;
        result.candidates.clear();
        result.message = "Python initializer " + name_ + ": " + e.what();
      }
      handle->Release();
    }
    result.metrics["python_call_ms"] =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    return result;
  }

 private:
  std::string name_;
  SharedPyObject instance_;
  bool reads_depth_;
};

}  // namespace

InitializerInfo PythonInitializerInfo(const std::string& name, py::object cls, bool reads_depth,
                                      const std::string& summary, py::dict defaults) {
  InitializerInfo info;
  info.name = name;
  info.summary = (summary.empty() ? name : summary) +
                 " (Python; its initializer time includes the Python call)";
  info.default_config = PythonToJson(defaults, name + ".defaults");
  const SharedPyObject shared_cls = ShareWithoutGil(std::move(cls));
  const nlohmann::json default_config = info.default_config;
  info.factory = [name, shared_cls, reads_depth,
                  default_config](JsonObjectReader params) -> std::unique_ptr<Initializer> {
    nlohmann::json merged = default_config;
    for (const auto& [key, value] : default_config.items()) {
      if (params.Has(key)) merged[key] = params.Raw(key);
    }
    params.ExpectNoUnknownKeys();
    py::gil_scoped_acquire gil;
    try {
      py::dict kwargs = py::cast<py::dict>(JsonToPython(merged));
      return std::make_unique<PythonInitializer>(name, ShareWithoutGil((*shared_cls)(**kwargs)),
                                                 reads_depth);
    } catch (const py::error_already_set& e) {
      const std::string where = params.path().empty() ? params.source()
                                                      : params.source() + ": " + params.path();
      throw InputError(where + ": " + name + "(**params) raised: " + e.what());
    }
  };
  return info;
}

}  // namespace warmstart::python
