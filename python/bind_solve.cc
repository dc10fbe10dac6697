// Problems (warmstart.Problem), solves (solve) and an observation of a problem
// (Observation.from_problem): `warmstart solve`'s own code (apps/solve.h), so that the same
// problem gives the same record from Python and from the CLI.
#include <filesystem>
#include <memory>

#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include "apps/solve.h"
#include "common/error.h"
#include "python/bindings.h"
#include "python/observation.h"
#include "worlds/problem_file.h"
#include "worlds/world_json.h"

namespace warmstart::python {
namespace {

// A state given as a position (3 numbers) or a dict with position, velocity, acceleration.
nlohmann::json StateJson(const py::handle& state, const std::string& name) {
  if (py::isinstance<py::dict>(state)) return PythonToJson(state, name);
  return {{"position", PythonToJson(state, name)}};
}

worlds::ProblemFile MakeProblem(const PyWorld& world, const py::handle& start,
                                const py::handle& target, int pieces, int dimension,
                                const std::string& map_source, const py::object& pose,
                                const py::object& velocity, const py::object& optimizer,
                                const py::object& retry) {
  nlohmann::json json = {{"schema", worlds::kProblemSchema},
                         {"start", StateJson(start, "start")},
                         {"target", StateJson(target, "target")},
                         {"pieces", pieces},
                         {"dimension", dimension},
                         {"map_source", map_source}};
  json["world"] = worlds::WorldToJson(world.world);
  if (!pose.is_none()) json["pose"] = PythonToJson(pose, "pose");
  if (!velocity.is_none()) json["velocity"] = PythonToJson(velocity, "velocity");
  if (!optimizer.is_none()) json["optimizer"] = PythonToJson(optimizer, "optimizer");
  if (!retry.is_none()) json["retry"] = PythonToJson(retry, "retry");
  return worlds::ProblemFromJson(json, "Problem(...)", std::filesystem::current_path().string());
}

// The solve's setup, kept where nothing moves it: its observation points into its map.
std::shared_ptr<apps::SolveSetup> Setup(const apps::SolveOptions& options,
                                        worlds::ProblemFile problem) {
  auto setup = std::make_shared<apps::SolveSetup>(apps::PrepareSolve(options, std::move(problem)));
  setup->obs.map = setup->map.map.get();
  if (setup->obs.depth != nullptr) setup->obs.depth = &setup->map.depth;
  return setup;
}

py::dict GuessToPython(const nlohmann::json& guess) {
  py::dict out;
  // waypoints are stored as columns in the record: back to D x (M-1).
  const auto columns = guess.at("waypoints").get<std::vector<std::vector<double>>>();
  const int d = columns.empty() ? 0 : static_cast<int>(columns.front().size());
  Eigen::MatrixXd waypoints(d, columns.size());
  for (size_t j = 0; j < columns.size(); ++j) {
    for (int i = 0; i < d; ++i) waypoints(i, j) = columns[j][i];
  }
  out["waypoints"] = waypoints;
  const auto durations = guess.at("durations_s").get<std::vector<double>>();
  out["durations_s"] = Eigen::VectorXd(Eigen::Map<const Eigen::VectorXd>(durations.data(), durations.size()));
  return out;
}

py::dict SamplesToPython(const nlohmann::json& samples) {
  const Eigen::Index n = static_cast<Eigen::Index>(samples.size());
  Eigen::VectorXd t(n);
  Eigen::MatrixXd position(n, 3), velocity(n, 3);
  for (Eigen::Index k = 0; k < n; ++k) {
    t[k] = samples[k]["t"].get<double>();
    for (int i = 0; i < 3; ++i) {
      position(k, i) = samples[k]["position"][i].get<double>();
      velocity(k, i) = samples[k]["velocity"][i].get<double>();
    }
  }
  py::dict out;
  out["t_s"] = t;
  out["position"] = position;
  out["velocity"] = velocity;
  return out;
}

// The record as a dict, with its guess, solution and samples also as arrays.
py::dict SolveToPython(const nlohmann::json& record) {
  py::dict out;
  out["record"] = JsonToPython(record);
  for (const char* key : {"status", "stop_reason", "iterations", "evaluations", "cost",
                          "initial_cost", "accepted", "ok", "rejection_reason", "init_status",
                          "used_fallback", "init_time_ms", "opt_time_ms", "total_time_ms"}) {
    out[key] = record.contains(key) ? JsonToPython(record[key]) : py::none();
  }
  out["initial_guess"] =
      record.contains("initial_guess") ? py::object(GuessToPython(record["initial_guess"])) : py::none();
  out["solution"] =
      record.contains("solution") ? py::object(GuessToPython(record["solution"])) : py::none();
  out["samples"] = SamplesToPython(record["samples"]);
  return out;
}

// `map` (a warmstart.Map) in place of the problem's own: the solve sees it, and its record says
// map_source "given".
void UseGivenMap(const PyMap& map, apps::SolveSetup* setup) {
  setup->map.map = map.map;
  setup->map.policy = map.unknown_policy;
  setup->map.depth_map_info = nullptr;
  setup->problem.map_source = "given";
  setup->obs.map = setup->map.map.get();
}

py::dict Solve(const worlds::ProblemFile& problem, const std::string& initializer,
               const py::object& params, const py::object& optimizer, uint64_t seed,
               const py::object& retry, bool history, double init_budget_ms,
               const py::object& map) {
  apps::SolveOptions options;
  options.seed = seed;
  options.history = history;
  options.init_budget_ms = init_budget_ms;
  if (!retry.is_none()) options.retry = py::str(retry);
  worlds::ProblemFile patched = problem;
  if (!optimizer.is_none()) {
    patched.optimizer_overrides.merge_patch(PythonToJson(optimizer, "optimizer"));
  }
  const nlohmann::json params_json =
      params.is_none() ? nlohmann::json::object() : PythonToJson(params, "params");
  std::shared_ptr<apps::SolveSetup> setup;
  apps::ChosenInitializer chosen;
  {
    py::gil_scoped_release release;
    setup = Setup(options, std::move(patched));
  }
  if (!map.is_none()) UseGivenMap(map.cast<const PyMap&>(), setup.get());
  chosen = apps::MakeChosen(initializer, params_json, "params", setup->problem, PackageRegistry());
  apps::SolveRun run;
  {
    py::gil_scoped_release release;
    run = apps::SolveWith(options, *setup, std::move(chosen));
  }
  return SolveToPython(run.record);
}

}  // namespace

void BindSolve(py::module_& m) {
  py::class_<worlds::ProblemFile>(m, "Problem", "One planning problem (warmstart.problem/1).")
      .def(py::init(&MakeProblem), py::arg("world"), py::arg("start"), py::arg("target"),
           py::arg("pieces") = 3, py::arg("dimension") = 2, py::arg("map_source") = "known",
           py::arg("pose") = py::none(), py::arg("velocity") = py::none(),
           py::arg("optimizer") = py::none(), py::arg("retry") = py::none(),
           "a problem in `world` (a World) from start to target (positions, or dicts of "
           "position, velocity, acceleration); map_source known or depth (then pose: "
           "{\"position\": [x, y, z], \"yaw_rad\": r}); optimizer: overrides")
      .def_static("load", &worlds::LoadProblemFile, py::arg("path"),
                  py::call_guard<py::gil_scoped_release>())
      .def_readonly("source", &worlds::ProblemFile::source)
      .def_readonly("map_source", &worlds::ProblemFile::map_source)
      .def_readonly("pieces", &worlds::ProblemFile::pieces)
      .def_readonly("dimension", &worlds::ProblemFile::dimension);
  m.def("solve", &Solve, py::arg("problem"), py::arg("initializer") = "uniform",
        py::arg("params") = py::none(), py::arg("optimizer") = py::none(), py::arg("seed") = 0,
        py::arg("retry") = py::none(), py::arg("history") = false,
        py::arg("init_budget_ms") = 0.0, py::arg("map") = py::none(),
        "as `warmstart solve`: returns the warmstart.solve/1 record (\"record\"), its main "
        "fields, and the initial guess, solution and samples as arrays; map: a warmstart.Map "
        "the solve uses instead of the problem's (its record says map_source \"given\")");
  m.def(
      "observation_of",
      [](const worlds::ProblemFile& problem, uint64_t seed) {
        apps::SolveOptions options;
        options.seed = seed;
        std::shared_ptr<apps::SolveSetup> setup;
        {
          py::gil_scoped_release release;
          setup = Setup(options, problem);
        }
        return std::make_shared<ObservationHandle>(setup, &setup->obs);
      },
      py::arg("problem"), py::arg("seed") = 0,
      "the observation `solve` gives the initializer for this problem");
}

}  // namespace warmstart::python
