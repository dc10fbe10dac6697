#pragma once

// Where the SDFormat importer (worlds/sdf_import.h) finds files: mesh URIs resolved against the
// model search path or the declaring file, and the message for an <include> whose model is
// nowhere on that path.

#include <string>
#include <vector>

#include "worlds/sdf_import.h"

namespace warmstart::worlds {

inline constexpr char kModelScheme[] = "model://";

// Where a mesh <uri> points: model://NAME/... in the model search path, file://PATH, or a plain
// path (relative ones against the SDF file that declared the mesh). InputError naming the URI and
// what was searched when no such file exists.
std::string ResolveMeshUri(const std::string& world_path, const std::string& uri,
                           const std::string& declared_in,
                           const std::vector<ModelSearchDirectory>& search);

// The InputError text for an <include> of `uri` (model://NAME/...) found in none of `search`.
std::string MissingModelMessage(const std::string& path, const std::string& uri,
                                const std::vector<ModelSearchDirectory>& search);

}  // namespace warmstart::worlds
