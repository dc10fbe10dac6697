#include "worlds/sdf_paths.h"

#include <cstdlib>
#include <filesystem>
#include <sstream>

#include "common/error.h"

namespace warmstart::worlds {
namespace {

// The entries of a colon-separated list of directories, empty ones dropped.
std::vector<std::string> SplitPathList(const char* list) {
  std::vector<std::string> out;
  if (list == nullptr) return out;
  std::stringstream in(list);
  std::string entry;
  while (std::getline(in, entry, ':')) {
    if (!entry.empty()) out.push_back(entry);
  }
  return out;
}

}  // namespace

std::vector<ModelSearchDirectory> ModelSearchPath(const SdfImportOptions& options) {
  std::vector<ModelSearchDirectory> out;
  for (const auto& d : options.model_paths) {
    if (!d.empty()) out.push_back({d, "model path"});
  }
  for (const char* variable : {"GAZEBO_MODEL_PATH", "SDF_PATH"}) {
    for (const auto& d : SplitPathList(std::getenv(variable))) out.push_back({d, variable});
  }
  return out;
}

std::string ResolveMeshUri(const std::string& world_path, const std::string& uri,
                           const std::string& declared_in,
                           const std::vector<ModelSearchDirectory>& search) {
  namespace fs = std::filesystem;
  std::vector<std::string> candidates;
  if (uri.rfind(kModelScheme, 0) == 0) {
    const std::string rest = uri.substr(std::string(kModelScheme).size());
    for (const auto& d : search) {
      candidates.push_back(fs::absolute(fs::path(d.directory) / rest).lexically_normal().string());
    }
  } else if (uri.find("://") != std::string::npos && uri.rfind("file://", 0) != 0) {
    throw InputError(world_path + ": mesh <uri> " + uri +
                     ": expected model://, file:// or a file path (nothing is downloaded)");
  } else {
    fs::path file(uri.rfind("file://", 0) == 0 ? uri.substr(7) : uri);
    if (file.is_relative()) {
      const fs::path base = fs::path(declared_in.empty() ? world_path : declared_in).parent_path();
      file = base / file;
    }
    // Absolute, so that the message says which file was looked for, whatever the current folder.
    candidates.push_back(fs::absolute(file).lexically_normal().string());
  }
  for (const auto& c : candidates) {
    if (fs::is_regular_file(c)) return fs::path(c).lexically_normal().string();
  }
  std::string text = world_path + ": mesh <uri> " + uri + ": file not found; looked for ";
  if (candidates.empty()) text += "nothing (no model directory: none given, GAZEBO_MODEL_PATH and SDF_PATH unset)";
  for (size_t i = 0; i < candidates.size(); ++i) text += (i ? ", " : "") + candidates[i];
  throw InputError(text);
}

std::string MissingModelMessage(const std::string& path, const std::string& uri,
                                const std::vector<ModelSearchDirectory>& search) {
  std::string name = uri.substr(std::string(kModelScheme).size());
  name = name.substr(0, name.find('/'));
  std::string text = path + ": <include> " + uri + ": model not found; searched ";
  if (search.empty()) {
    text += "no model directory (none given, GAZEBO_MODEL_PATH and SDF_PATH unset or empty)";
  }
  for (size_t i = 0; i < search.size(); ++i) {
    text += (i ? ", " : "") + search[i].directory + " [" + search[i].origin + "]";
    if (!std::filesystem::is_directory(search[i].directory)) text += " (not a directory)";
  }
  std::error_code ec;
  text += ", then the current directory " + std::filesystem::current_path(ec).string() +
          "; expected a directory " + name + "/ holding model.config in one of them (add its " +
          "parent with --model-path DIR, a sweep scene's \"model_path\" or GAZEBO_MODEL_PATH)";
  return text;
}

}  // namespace warmstart::worlds
