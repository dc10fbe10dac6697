#pragma once

// A closed unit cube (edge 1 m, centred on the origin, 12 triangles, outward normals) written as
// Wavefront OBJ, for the tests that compare mesh obstacles with the analytic box.

#include <filesystem>
#include <fstream>
#include <string>

namespace warmstart::testing {

// Writes the cube to `path` (creating its directory); `drop_top` leaves out the two triangles of
// the +z face, giving an open mesh. Returns `path`.
inline std::string WriteUnitCubeObj(const std::string& path, bool drop_top = false) {
  std::filesystem::create_directories(std::filesystem::path(path).parent_path());
  std::ofstream out(path);
  for (int k = 0; k < 8; ++k) {
    out << "v " << ((k & 1) ? 0.5 : -0.5) << " " << ((k & 2) ? 0.5 : -0.5) << " "
        << ((k & 4) ? 0.5 : -0.5) << "\n";
  }
  // Vertex k (1-based k + 1) has x = bit 0, y = bit 1, z = bit 2.
  out << "f 1 3 4\nf 1 4 2\n"   // -z
      << "f 1 2 6\nf 1 6 5\n"   // -y
      << "f 1 5 7\nf 1 7 3\n"   // -x
      << "f 2 4 8\nf 2 8 6\n"   // +x
      << "f 3 7 8\nf 3 8 4\n";  // +y
  if (!drop_top) out << "f 5 6 8\nf 5 8 7\n";  // +z
  return path;
}

}  // namespace warmstart::testing
