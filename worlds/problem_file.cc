#include "worlds/problem_file.h"

#include <filesystem>

#include "common/json_reader.h"
#include "worlds/world_json.h"

namespace warmstart::worlds {
namespace {

State ReadState(JsonObjectReader reader) {
  State state;
  state.position = reader.Vector3("position");
  state.velocity = reader.Vector3("velocity", Eigen::Vector3d::Zero());
  state.acceleration = reader.Vector3("acceleration", Eigen::Vector3d::Zero());
  reader.ExpectNoUnknownKeys();
  return state;
}

void ExpectOutsideObstacles(const World& world, const Eigen::Vector3d& p,
                            const std::string& source, const std::string& key) {
  const double clearance = SignedDistance(world, p);
  if (clearance < 0) {
    throw InputError(source + ": " + key + ": expected a point outside every obstacle, got [" +
                     std::to_string(p.x()) + ", " + std::to_string(p.y()) + ", " +
                     std::to_string(p.z()) + "], " + std::to_string(-clearance) +
                     " m inside an obstacle");
  }
}

}  // namespace

ProblemFile ProblemFromJson(const nlohmann::json& json, const std::string& source,
                            const std::string& base_directory) {
  JsonObjectReader r(json, source);
  r.ExpectSchema(kProblemSchema);
  ProblemFile problem;
  problem.source = source;
  if (r.Has("world") == r.Has("world_file")) {
    throw InputError(source + ": world: expected exactly one of \"world\" (inline) or "
                     "\"world_file\"");
  }
  if (r.Has("world")) {
    r.Object("world");  // type check and mark known
    problem.world = WorldFromJson(json.at("world"), source + " (world)");
  } else {
    std::filesystem::path world_path = r.String("world_file");
    if (world_path.is_relative()) world_path = std::filesystem::path(base_directory) / world_path;
    problem.world = LoadWorld(world_path.string());
  }
  problem.map_source = r.Choice("map_source", {"known", "depth"}, "known");
  if (r.Has("pose")) {
    JsonObjectReader pose = r.Object("pose");
    const Eigen::Vector3d position = pose.Vector3("position");
    const double yaw = pose.Number("yaw_rad", 0);
    pose.ExpectNoUnknownKeys();
    problem.pose = Eigen::Translation3d(position) * Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ());
  }
  problem.velocity = r.Vector3("velocity", Eigen::Vector3d::Zero());
  problem.start = ReadState(r.Object("start"));
  problem.target = ReadState(r.Object("target"));
  if (!r.Has("pose")) problem.pose.translation() = problem.start.position;
  problem.pieces = r.Integer("pieces", problem.pieces);
  if (problem.pieces < 1) r.Fail("pieces", "an integer >= 1", problem.pieces);
  problem.dimension = r.Integer("dimension", problem.dimension);
  if (problem.dimension != 2 && problem.dimension != 3) {
    r.Fail("dimension", "2 or 3", problem.dimension);
  }
  if (r.Has("optimizer")) {
    r.Object("optimizer");
    problem.optimizer_overrides = json.at("optimizer");
  }
  if (r.Has("retry")) problem.retry = r.Raw("retry");
  if (r.Has("initial_guess")) {
    JsonObjectReader g = r.Object("initial_guess");
    InitialGuess guess;
    guess.waypoints = g.Columns("waypoints", problem.dimension);
    guess.durations_s = g.Vector("durations_s", problem.pieces);
    if (guess.waypoints.cols() != problem.pieces - 1) {
      g.Fail("waypoints", std::to_string(problem.pieces - 1) + " waypoints (pieces - 1)",
             json.at("initial_guess").at("waypoints"));
    }
    g.ExpectNoUnknownKeys();
    problem.initial_guess = guess;
  }
  r.ExpectNoUnknownKeys();
  ExpectOutsideObstacles(problem.world, problem.start.position, source, "start.position");
  ExpectOutsideObstacles(problem.world, problem.target.position, source, "target.position");
  return problem;
}

ProblemFile LoadProblemFile(const std::string& path) {
  const std::string directory = std::filesystem::path(path).parent_path().string();
  return ProblemFromJson(ReadJsonFile(path), path, directory.empty() ? "." : directory);
}

void CheckGuessDurations(const ProblemFile& problem, double min_s, double max_s) {
  if (!problem.initial_guess) return;
  const Eigen::VectorXd& d = problem.initial_guess->durations_s;
  for (int i = 0; i < d.size(); ++i) {
    if (d(i) < min_s || d(i) > max_s) {
      throw InputError(problem.source + ": initial_guess.durations_s[" + std::to_string(i) +
                       "]: expected a duration in [" + std::to_string(min_s) + ", " +
                       std::to_string(max_s) + "] s (the optimizer's piece bounds), got " +
                       std::to_string(d(i)));
    }
  }
}

}  // namespace warmstart::worlds
