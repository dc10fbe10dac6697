// Triangle-mesh obstacles: import (Assimp), MeshSolid construction, voxelisation at 0.1 m and
// per-query Contains / SignedDistance on a ~200k-triangle closed mesh (208 UV spheres of 960
// triangles each spread over 30 m x 20 m x 5 m). Target: import + voxelise <= 2 s.
#include <benchmark/benchmark.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>
#include <vector>

#include "worlds/triangle_mesh.h"

namespace {

using warmstart::worlds::LoadTriangleMesh;
using warmstart::worlds::MeshSolid;
using warmstart::worlds::TriangleMesh;

constexpr int kRings = 16;     // latitude bands per sphere
constexpr int kSegments = 32;  // longitude segments per sphere
constexpr double kResolutionM = 0.1;

void AppendUvSphere(const Eigen::Vector3d& center, double radius_m, TriangleMesh* mesh) {
  const int north = static_cast<int>(mesh->vertices.size());
  mesh->vertices.push_back(center + Eigen::Vector3d(0, 0, radius_m));
  for (int ring = 1; ring < kRings; ++ring) {
    const double polar = M_PI * ring / kRings;
    for (int s = 0; s < kSegments; ++s) {
      const double azimuth = 2 * M_PI * s / kSegments;
      mesh->vertices.push_back(center +
                               radius_m * Eigen::Vector3d(std::sin(polar) * std::cos(azimuth),
                                                          std::sin(polar) * std::sin(azimuth),
                                                          std::cos(polar)));
    }
  }
  const int south = static_cast<int>(mesh->vertices.size());
  mesh->vertices.push_back(center - Eigen::Vector3d(0, 0, radius_m));
  auto at = [&](int ring, int s) { return north + 1 + (ring - 1) * kSegments + s % kSegments; };
  for (int s = 0; s < kSegments; ++s) {
    mesh->triangles.emplace_back(north, at(1, s), at(1, s + 1));
    for (int ring = 1; ring + 1 < kRings; ++ring) {
      mesh->triangles.emplace_back(at(ring, s), at(ring + 1, s), at(ring + 1, s + 1));
      mesh->triangles.emplace_back(at(ring, s), at(ring + 1, s + 1), at(ring, s + 1));
    }
    mesh->triangles.emplace_back(south, at(kRings - 1, s + 1), at(kRings - 1, s));
  }
}

// 16 x 13 spheres on a jittered lattice over [0, 30] x [0, 20] x [0, 5], none overlapping.
TriangleMesh SphereField() {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> unit(0, 1);
  TriangleMesh mesh;
  const double dx = 30.0 / 16, dy = 20.0 / 13;
  for (int i = 0; i < 16; ++i) {
    for (int j = 0; j < 13; ++j) {
      const double radius = 0.4 + 0.3 * unit(rng);
      const Eigen::Vector3d center((i + 0.5) * dx, (j + 0.5) * dy,
                                   radius + (5 - 2 * radius) * unit(rng));
      AppendUvSphere(center, radius, &mesh);
    }
  }
  return mesh;
}

void WriteBinaryStl(const TriangleMesh& mesh, const std::string& path) {
  std::ofstream out(path, std::ios::binary);
  const char header[80] = "mesh_benchmark sphere field";
  out.write(header, sizeof(header));
  const uint32_t count = static_cast<uint32_t>(mesh.triangles.size());
  out.write(reinterpret_cast<const char*>(&count), sizeof(count));
  for (const auto& t : mesh.triangles) {
    float record[12] = {0, 0, 0};  // the normal is left 0: readers recompute it
    for (int i = 0; i < 3; ++i) {
      for (int c = 0; c < 3; ++c)
        record[3 + 3 * i + c] = static_cast<float>(mesh.vertices[t[i]][c]);
    }
    out.write(reinterpret_cast<const char*>(record), sizeof(record));
    const uint16_t attributes = 0;
    out.write(reinterpret_cast<const char*>(&attributes), sizeof(attributes));
  }
}

void WriteAsciiStl(const TriangleMesh& mesh, const std::string& path) {
  std::FILE* out = std::fopen(path.c_str(), "w");
  std::fprintf(out, "solid field\n");
  for (const auto& t : mesh.triangles) {
    std::fprintf(out, " facet normal 0 0 0\n  outer loop\n");
    for (int i = 0; i < 3; ++i) {
      const Eigen::Vector3d& v = mesh.vertices[t[i]];
      std::fprintf(out, "   vertex %.7g %.7g %.7g\n", v.x(), v.y(), v.z());
    }
    std::fprintf(out, "  endloop\n endfacet\n");
  }
  std::fprintf(out, "endsolid field\n");
  std::fclose(out);
}

// The mesh, written once per process to temporary files.
struct Fixture {
  Fixture() {
    const auto dir = std::filesystem::temp_directory_path();
    const std::string stem = "mesh_benchmark_" + std::to_string(getpid());
    binary_stl = (dir / (stem + "_binary.stl")).string();
    ascii_stl = (dir / (stem + "_ascii.stl")).string();
    const TriangleMesh mesh = SphereField();
    WriteBinaryStl(mesh, binary_stl);
    WriteAsciiStl(mesh, ascii_stl);
  }
  ~Fixture() {
    std::filesystem::remove(binary_stl);
    std::filesystem::remove(ascii_stl);
  }
  std::string binary_stl, ascii_stl;
};

const Fixture& Files() {
  static const Fixture fixture;
  return fixture;
}

const MeshSolid& Solid() {
  static const MeshSolid solid(LoadTriangleMesh(Files().binary_stl, Eigen::Vector3d::Ones()));
  return solid;
}

warmstart::mapping::GridGeometry GridOver(const warmstart::AlignedBox& box) {
  warmstart::mapping::GridGeometry grid;
  grid.origin_m = box.min;
  grid.resolution_m = kResolutionM;
  const Eigen::Vector3d cells = ((box.max - box.min) / kResolutionM).array().ceil();
  grid.size_cells = cells.cast<int>().cwiseMax(2);
  return grid;
}

void SetMeshCounters(benchmark::State& state, const MeshSolid& solid) {
  state.counters["triangles"] = static_cast<double>(solid.mesh().triangles.size());
}

// Times loading one of the files written by Files().
void TimeLoad(benchmark::State& state, const std::string& path) {
  Files();  // written before the timing starts
  size_t triangles = 0;
  for (auto _ : state) {
    triangles = LoadTriangleMesh(path, Eigen::Vector3d::Ones()).triangles.size();
  }
  state.counters["triangles"] = static_cast<double>(triangles);
}

void BM_LoadBinaryStl(benchmark::State& state) { TimeLoad(state, Files().binary_stl); }
BENCHMARK(BM_LoadBinaryStl)->Unit(benchmark::kMillisecond);

void BM_LoadAsciiStl(benchmark::State& state) { TimeLoad(state, Files().ascii_stl); }
BENCHMARK(BM_LoadAsciiStl)->Unit(benchmark::kMillisecond);

void BM_BuildMeshSolid(benchmark::State& state) {
  const TriangleMesh mesh = LoadTriangleMesh(Files().binary_stl, Eigen::Vector3d::Ones());
  for (auto _ : state) {
    MeshSolid solid(mesh);
    benchmark::DoNotOptimize(solid.bounds());
  }
  state.counters["triangles"] = static_cast<double>(mesh.triangles.size());
}
BENCHMARK(BM_BuildMeshSolid)->Unit(benchmark::kMillisecond);

void BM_Voxelise3d(benchmark::State& state) {
  const MeshSolid& solid = Solid();
  const auto grid = GridOver(solid.bounds());
  int64_t occupied = 0;
  for (auto _ : state) {
    const std::vector<uint8_t> cells = solid.Voxelise(grid);
    occupied = 0;
    for (uint8_t c : cells) occupied += c;
  }
  SetMeshCounters(state, solid);
  state.counters["cells"] = static_cast<double>(grid.num_cells());
  state.counters["occupied"] = static_cast<double>(occupied);
}
BENCHMARK(BM_Voxelise3d)->Unit(benchmark::kMillisecond);

void BM_Voxelise2d(benchmark::State& state) {
  const MeshSolid& solid = Solid();
  auto grid = GridOver(solid.bounds());
  grid.size_cells.z() = 1;
  for (auto _ : state) benchmark::DoNotOptimize(solid.Voxelise(grid, 2.5));
  state.counters["cells"] = static_cast<double>(grid.num_cells());
}
BENCHMARK(BM_Voxelise2d)->Unit(benchmark::kMillisecond);

// The whole pipeline from the binary STL file to the 0.1 m occupancy grid.
void BM_ImportAndVoxelise(benchmark::State& state) {
  Files();
  for (auto _ : state) {
    const MeshSolid solid(LoadTriangleMesh(Files().binary_stl, Eigen::Vector3d::Ones()));
    benchmark::DoNotOptimize(solid.Voxelise(GridOver(solid.bounds())));
  }
}
BENCHMARK(BM_ImportAndVoxelise)->Unit(benchmark::kMillisecond);

std::vector<Eigen::Vector3d> QueryPoints(const warmstart::AlignedBox& box) {
  std::mt19937_64 rng(1);
  std::uniform_real_distribution<double> unit(0, 1);
  std::vector<Eigen::Vector3d> points(4096);
  for (auto& p : points) {
    p = box.min +
        (box.max - box.min).cwiseProduct(Eigen::Vector3d(unit(rng), unit(rng), unit(rng)));
  }
  return points;
}

void BM_Contains(benchmark::State& state) {
  const MeshSolid& solid = Solid();
  const auto points = QueryPoints(solid.bounds());
  size_t i = 0;
  for (auto _ : state) benchmark::DoNotOptimize(solid.Contains(points[i++ & 4095]));
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_Contains)->Unit(benchmark::kNanosecond);

void BM_SignedDistance(benchmark::State& state) {
  const MeshSolid& solid = Solid();
  const auto points = QueryPoints(solid.bounds());
  size_t i = 0;
  for (auto _ : state) benchmark::DoNotOptimize(solid.SignedDistance(points[i++ & 4095]));
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_SignedDistance)->Unit(benchmark::kNanosecond);

}  // namespace

BENCHMARK_MAIN();
