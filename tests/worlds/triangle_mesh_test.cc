#include "worlds/triangle_mesh.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <random>
#include <thread>

#include "common/error.h"

namespace warmstart::worlds {
namespace {

namespace fs = std::filesystem;

constexpr double kHalf = 0.5;  // half edge of the unit cube

// The axis-aligned cube [-h, h]^3 as 12 outward-wound triangles.
TriangleMesh Cube(double h = kHalf) {
  TriangleMesh mesh;
  for (int i = 0; i < 8; ++i) {
    mesh.vertices.emplace_back(i & 1 ? h : -h, i & 2 ? h : -h, i & 4 ? h : -h);
  }
  // Each face as a quad (counter-clockwise seen from outside), split along one diagonal.
  const int quads[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4},
                           {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  for (const auto& q : quads) {
    mesh.triangles.emplace_back(q[0], q[1], q[2]);
    mesh.triangles.emplace_back(q[0], q[2], q[3]);
  }
  return mesh;
}

double BoxSignedDistance(const Eigen::Vector3d& p, const Eigen::Vector3d& half) {
  const Eigen::Vector3d q = p.cwiseAbs() - half;
  return q.cwiseMax(0.0).norm() + std::min(q.maxCoeff(), 0.0);
}

double SquareSignedDistance(const Eigen::Vector2d& p, double half) {
  const Eigen::Vector2d q = p.cwiseAbs() - Eigen::Vector2d::Constant(half);
  return q.cwiseMax(0.0).norm() + std::min(q.maxCoeff(), 0.0);
}

// An icosahedron subdivided `levels` times, vertices on the sphere of `radius`.
TriangleMesh Icosphere(double radius, int levels) {
  const double g = (1 + std::sqrt(5.0)) / 2;
  TriangleMesh mesh;
  mesh.vertices = {{-1, g, 0},  {1, g, 0},  {-1, -g, 0}, {1, -g, 0}, {0, -1, g},  {0, 1, g},
                   {0, -1, -g}, {0, 1, -g}, {g, 0, -1},  {g, 0, 1},  {-g, 0, -1}, {-g, 0, 1}};
  mesh.triangles = {{0, 11, 5}, {0, 5, 1},  {0, 1, 7},   {0, 7, 10}, {0, 10, 11},
                    {1, 5, 9},  {5, 11, 4}, {11, 10, 2}, {10, 7, 6}, {7, 1, 8},
                    {3, 9, 4},  {3, 4, 2},  {3, 2, 6},   {3, 6, 8},  {3, 8, 9},
                    {4, 9, 5},  {2, 4, 11}, {6, 2, 10},  {8, 6, 7},  {9, 8, 1}};
  for (auto& v : mesh.vertices) v.normalize();
  for (int level = 0; level < levels; ++level) {
    std::map<std::pair<int, int>, int> midpoint;
    auto middle = [&](int a, int b) {
      const auto key = std::minmax(a, b);
      auto [it, added] = midpoint.try_emplace(key, static_cast<int>(mesh.vertices.size()));
      if (added) mesh.vertices.push_back((mesh.vertices[a] + mesh.vertices[b]).normalized());
      return it->second;
    };
    std::vector<Eigen::Vector3i> finer;
    for (const auto& t : mesh.triangles) {
      const int ab = middle(t[0], t[1]), bc = middle(t[1], t[2]), ca = middle(t[2], t[0]);
      finer.insert(finer.end(), {{t[0], ab, ca}, {t[1], bc, ab}, {t[2], ca, bc}, {ab, bc, ca}});
    }
    mesh.triangles = finer;
  }
  for (auto& v : mesh.vertices) v *= radius;
  return mesh;
}

// Random points in [-r, r]^3, many of them on the planes through the cube's edges and face
// diagonals (x == y, x == -z, a coordinate equal to +-h or 0), where the rays of the inside
// test run exactly through shared edges and vertices.
std::vector<Eigen::Vector3d> TrickyPoints(int count, double r, double h, uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> coordinate(-r, r);
  std::uniform_int_distribution<int> kind(0, 7);
  std::vector<Eigen::Vector3d> points;
  for (int n = 0; n < count; ++n) {
    Eigen::Vector3d p(coordinate(rng), coordinate(rng), coordinate(rng));
    switch (kind(rng)) {
      case 0:
        p.y() = p.x();
        break;
      case 1:
        p.z() = -p.x();
        break;
      case 2:
        p.z() = p.y();
        break;
      case 3:
        p.y() = p.x(), p.z() = p.x();
        break;
      case 4:
        p[n % 3] = (n & 4) ? h : -h;
        break;
      case 5:
        p[n % 3] = 0, p[(n + 1) % 3] = p[(n + 2) % 3];
        break;
      case 6:
        p[n % 3] = h, p[(n + 1) % 3] = -h;
        break;
      default:
        break;
    }
    points.push_back(p);
  }
  return points;
}

// Compares Contains and SignedDistance against an analytic signed distance at `points`.
void ExpectMatchesAnalytic(const MeshSolid& solid, const std::vector<Eigen::Vector3d>& points,
                           const std::function<double(const Eigen::Vector3d&)>& analytic) {
  int inside = 0, outside = 0;
  for (const Eigen::Vector3d& p : points) {
    const double expected = analytic(p);
    const double got = solid.SignedDistance(p);
    if (std::abs(expected) < 1e-12) {  // on the surface: only the magnitude is defined
      EXPECT_NEAR(std::abs(got), 0, 1e-9) << p.transpose();
      continue;
    }
    EXPECT_NEAR(got, expected, 1e-9) << p.transpose();
    EXPECT_EQ(solid.Contains(p), expected < 0) << p.transpose();
    (expected < 0 ? inside : outside)++;
  }
  EXPECT_GT(inside, static_cast<int>(points.size()) / 20);
  EXPECT_GT(outside, static_cast<int>(points.size()) / 20);
}

TEST(TriangleMeshTest, CubeMatchesAnalyticBox) {
  const MeshSolid solid(Cube());
  EXPECT_TRUE(solid.topology().closed());
  EXPECT_EQ(solid.bounds().min, Eigen::Vector3d::Constant(-kHalf));
  EXPECT_EQ(solid.bounds().max, Eigen::Vector3d::Constant(kHalf));
  ExpectMatchesAnalytic(solid, TrickyPoints(20000, 1.0, kHalf, 1), [](const Eigen::Vector3d& p) {
    return BoxSignedDistance(p, Eigen::Vector3d::Constant(kHalf));
  });
  // Far outside the bounds.
  EXPECT_FALSE(solid.Contains(Eigen::Vector3d(5, 0, 0)));
  EXPECT_NEAR(solid.SignedDistance(Eigen::Vector3d(5, 0, 0)), 4.5, 1e-12);
}

TEST(TriangleMeshTest, CubeRaysThroughEdgesAndVerticesCountOnce) {
  const MeshSolid solid(Cube());
  // On the diagonal planes every ray of the vote runs through an edge shared by two triangles;
  // on the body diagonal the +x, +y and +z rays meet face-diagonal edges.
  for (double s : {-0.49, -0.25, 0.0, 0.1, 0.3, 0.49}) {
    EXPECT_TRUE(solid.Contains(Eigen::Vector3d(s, s, s))) << s;
    EXPECT_TRUE(solid.Contains(Eigen::Vector3d(s, -s, 0.2))) << s;
    EXPECT_TRUE(solid.Contains(Eigen::Vector3d(0, s, s))) << s;
  }
  EXPECT_TRUE(solid.Contains(Eigen::Vector3d::Zero()));
  for (double s : {-0.9, -0.51, 0.51, 0.9}) {
    EXPECT_FALSE(solid.Contains(Eigen::Vector3d(s, s, s))) << s;
    // In the plane of a face, beside the cube: the rays graze the faces along their edges.
    EXPECT_FALSE(solid.Contains(Eigen::Vector3d(kHalf, s, 0.1))) << s;
    EXPECT_FALSE(solid.Contains(Eigen::Vector3d(-kHalf, -kHalf, s))) << s;
  }
}

TEST(TriangleMeshTest, RotatedTranslatedCubeMatchesAnalyticBox) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translate(Eigen::Vector3d(3, -2, 1.5));
  T.rotate(Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()));
  const Eigen::Vector3d half(0.8, 0.5, 0.3);
  TriangleMesh box = Cube(1.0);
  for (auto& v : box.vertices) v = v.cwiseProduct(half);
  const MeshSolid solid(Transformed(box, T));
  EXPECT_TRUE(solid.topology().closed());
  std::vector<Eigen::Vector3d> points;
  for (const Eigen::Vector3d& q : TrickyPoints(20000, 1.2, 1.0, 2)) {
    points.push_back(T * q.cwiseProduct(half));  // the tricky planes, in the box's frame
  }
  ExpectMatchesAnalytic(solid, points, [&](const Eigen::Vector3d& p) {
    return BoxSignedDistance(T.inverse() * p, half);
  });
}

TEST(TriangleMeshTest, IcosphereWithinPolygonError) {
  const double radius = 1.5;
  const Eigen::Vector3d center(1, 2, 3);
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translate(center);
  const TriangleMesh mesh = Transformed(Icosphere(radius, 3), T);
  ASSERT_EQ(mesh.triangles.size(), 1280u);
  const MeshSolid solid(mesh);
  EXPECT_TRUE(solid.topology().closed());
  EXPECT_EQ(solid.topology().degenerate_triangles, 0u);
  // The inscribed mesh lies within `gap` of the sphere: the deepest point of any triangle.
  const MeshSolid probe(mesh);
  const double gap = radius + probe.SignedDistance(center);
  ASSERT_GT(gap, 0);
  ASSERT_LT(gap, 0.02);
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> c(-2.5, 2.5);
  int inside = 0;
  for (int n = 0; n < 20000; ++n) {
    const Eigen::Vector3d p = center + Eigen::Vector3d(c(rng), c(rng), c(rng));
    const double sphere = (p - center).norm() - radius;
    EXPECT_NEAR(solid.SignedDistance(p), sphere, gap + 1e-12) << p.transpose();
    if (std::abs(sphere) > gap) {
      EXPECT_EQ(solid.Contains(p), sphere < 0) << p.transpose();
      inside += sphere < 0;
    }
  }
  EXPECT_GT(inside, 1000);
}

TEST(TriangleMeshTest, TopologyOfCubeVariants) {
  const MeshTopology cube = AnalyzeTopology(Cube());
  EXPECT_EQ(cube.triangles, 12u);
  EXPECT_EQ(cube.boundary_edges, 0u);
  EXPECT_EQ(cube.nonmanifold_edges, 0u);
  EXPECT_EQ(cube.degenerate_triangles, 0u);
  EXPECT_TRUE(cube.closed());

  TriangleMesh holed = Cube();
  holed.triangles.pop_back();
  const MeshTopology hole = AnalyzeTopology(holed);
  EXPECT_EQ(hole.boundary_edges, 3u);
  EXPECT_FALSE(hole.closed());

  TriangleMesh doubled = Cube();
  doubled.triangles.push_back(doubled.triangles.front());
  const MeshTopology twice = AnalyzeTopology(doubled);
  EXPECT_EQ(twice.nonmanifold_edges, 3u);
  EXPECT_EQ(twice.boundary_edges, 0u);
  EXPECT_FALSE(twice.closed());

  TriangleMesh degenerate = Cube();
  degenerate.triangles.emplace_back(0, 0, 1);             // repeated index
  degenerate.vertices.emplace_back(0.0, -kHalf, -kHalf);  // on edge 0-1: a zero-area sliver
  const int mid = static_cast<int>(degenerate.vertices.size()) - 1;
  degenerate.triangles.emplace_back(0, mid, 1);
  const MeshTopology slivers = AnalyzeTopology(degenerate);
  EXPECT_EQ(slivers.degenerate_triangles, 2u);
  EXPECT_EQ(slivers.triangles, 14u);
}

TEST(TriangleMeshTest, TopologyWeldsDuplicatedVertices) {
  // A triangle soup (as read from STL without joining): every corner its own vertex.
  const TriangleMesh cube = Cube();
  TriangleMesh soup;
  for (const auto& t : cube.triangles) {
    const int first = static_cast<int>(soup.vertices.size());
    for (int i = 0; i < 3; ++i) soup.vertices.push_back(cube.vertices[t[i]]);
    soup.triangles.emplace_back(first, first + 1, first + 2);
  }
  EXPECT_TRUE(AnalyzeTopology(soup).closed());
}

TEST(TriangleMeshTest, BadVertexIndexIsAnInputError) {
  TriangleMesh mesh = Cube();
  mesh.triangles.emplace_back(0, 1, 8);
  EXPECT_THROW(AnalyzeTopology(mesh), InputError);
  EXPECT_THROW(MeshSolid{mesh}, InputError);
}

TEST(TriangleMeshTest, OpenMeshGivesDeterministicAnswers) {
  TriangleMesh open = Cube();
  // Remove the top face (z = +h): its two triangles come from the quad {4, 5, 7, 6}.
  open.triangles.erase(open.triangles.begin() + 2, open.triangles.begin() + 4);
  const MeshSolid solid(open);
  EXPECT_FALSE(solid.topology().closed());
  EXPECT_EQ(solid.topology().boundary_edges, 4u);
  for (const Eigen::Vector3d& p : TrickyPoints(2000, 1.0, kHalf, 4)) {
    const bool first = solid.Contains(p);
    EXPECT_EQ(solid.Contains(p), first);
    EXPECT_TRUE(std::isfinite(solid.SignedDistance(p)));
  }
  // The x and y rays still see two walls-worth of parity: a point in the middle is inside.
  EXPECT_TRUE(solid.Contains(Eigen::Vector3d(0.1, 0.2, 0.3)));
}

TEST(TriangleMeshTest, ConcurrentQueriesMatchSerialOnes) {
  const MeshSolid solid(Transformed(Icosphere(1.0, 3), Eigen::Isometry3d::Identity()));
  const std::vector<Eigen::Vector3d> points = TrickyPoints(4000, 1.3, 0.5, 6);
  std::vector<double> serial;
  for (const auto& p : points) serial.push_back(solid.SignedDistance(p));
  std::vector<std::vector<double>> parallel(4);
  std::vector<std::thread> threads;
  for (auto& out : parallel) {
    threads.emplace_back([&] {
      for (const auto& p : points) out.push_back(solid.SignedDistance(p));
    });
  }
  for (auto& t : threads) t.join();
  for (const auto& out : parallel) EXPECT_EQ(out, serial);
}

// Every cell centre of `grid` through Contains, as Voxelise should give.
std::vector<uint8_t> ContainsPerCell(const MeshSolid& solid, const mapping::GridGeometry& grid,
                                     double altitude_m) {
  std::vector<uint8_t> cells(grid.num_cells());
  for (int k = 0; k < grid.size_cells.z(); ++k) {
    for (int j = 0; j < grid.size_cells.y(); ++j) {
      for (int i = 0; i < grid.size_cells.x(); ++i) {
        Eigen::Vector3d c = grid.CellCenter(i, j, k);
        if (grid.is_2d()) c.z() = altitude_m;
        cells[grid.Index(i, j, k)] = solid.Contains(c) ? 1 : 0;
      }
    }
  }
  return cells;
}

// A cube, a rotated box and a sphere, apart from each other.
TriangleMesh SeveralSolids() {
  TriangleMesh mesh = Cube();
  auto append = [&mesh](const TriangleMesh& part) {
    const int first = static_cast<int>(mesh.vertices.size());
    mesh.vertices.insert(mesh.vertices.end(), part.vertices.begin(), part.vertices.end());
    for (const auto& t : part.triangles)
      mesh.triangles.push_back(t + Eigen::Vector3i::Constant(first));
  };
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translate(Eigen::Vector3d(1.6, 0.3, 0.2));
  T.rotate(Eigen::AngleAxisd(0.5, Eigen::Vector3d(0.3, -0.5, 1).normalized()));
  append(Transformed(Cube(0.4), T));
  Eigen::Isometry3d S = Eigen::Isometry3d::Identity();
  S.translate(Eigen::Vector3d(0.2, 1.5, -0.3));
  append(Transformed(Icosphere(0.6, 2), S));
  return mesh;
}

TEST(TriangleMeshTest, Voxelise3dEqualsContainsPerCell) {
  const MeshSolid solid(SeveralSolids());
  mapping::GridGeometry grid;
  // Cell centres at multiples of 0.05 - 0.025: many on the cube's diagonal planes (i == j).
  grid.origin_m = Eigen::Vector3d(-1.2, -1.2, -1.2);
  grid.resolution_m = 0.05;
  grid.size_cells = Eigen::Vector3i(70, 66, 40);
  const std::vector<uint8_t> voxels = solid.Voxelise(grid);
  const std::vector<uint8_t> expected = ContainsPerCell(solid, grid, 0);
  ASSERT_EQ(voxels.size(), expected.size());
  int occupied = 0;
  for (size_t i = 0; i < voxels.size(); ++i) {
    ASSERT_EQ(voxels[i], expected[i]) << grid.CellOfIndex(i).transpose();
    occupied += voxels[i];
  }
  EXPECT_GT(occupied, 5000);
  // The cube alone: exactly the cells with centres inside [-h, h]^3, 20^3 of them.
  const MeshSolid cube(Cube());
  int cube_cells = 0;
  for (uint8_t v : cube.Voxelise(grid)) cube_cells += v;
  EXPECT_EQ(cube_cells, 20 * 20 * 20);
}

TEST(TriangleMeshTest, Voxelise2dEqualsContainsPerCell) {
  const MeshSolid solid(SeveralSolids());
  mapping::GridGeometry grid;
  grid.origin_m = Eigen::Vector3d(-1.3, -1.3, 0);
  grid.resolution_m = 0.02;
  grid.size_cells = Eigen::Vector3i(170, 180, 1);
  for (double altitude : {-0.7, -0.3, 0.0, 0.2, 0.25, 0.5, 2.0}) {
    const std::vector<uint8_t> voxels = solid.Voxelise(grid, altitude);
    const std::vector<uint8_t> expected = ContainsPerCell(solid, grid, altitude);
    ASSERT_EQ(voxels.size(), expected.size());
    int occupied = 0;
    for (size_t i = 0; i < voxels.size(); ++i) {
      ASSERT_EQ(voxels[i], expected[i]) << altitude << ": " << grid.CellOfIndex(i).transpose();
      occupied += voxels[i];
    }
    if (std::abs(altitude) < 0.5) {
      EXPECT_GT(occupied, 1000) << altitude;
    }
    if (altitude == 2.0) {
      EXPECT_EQ(occupied, 0);
    }
  }
}

TEST(TriangleMeshTest, VoxeliseRejectsBadGrid) {
  const MeshSolid solid(Cube());
  mapping::GridGeometry grid;
  grid.size_cells = Eigen::Vector3i(0, 4, 1);
  EXPECT_THROW(solid.Voxelise(grid), InputError);
}

TEST(TriangleMeshTest, CubeCrossSectionIsTheSquare) {
  const MeshSolid solid(Cube());
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> c(-1, 1);
  for (double z : {-0.5, -0.3, 0.0, 0.1, 0.4999, 0.5}) {
    for (int n = 0; n < 2000; ++n) {
      Eigen::Vector2d xy(c(rng), c(rng));
      if (n % 4 == 0) xy.y() = xy.x();  // through the diagonal edges of the top and bottom
      const double expected = SquareSignedDistance(xy, kHalf);
      const double got = solid.SignedDistanceAtAltitude(xy, z);
      if (std::abs(z) == kHalf && expected < 0) {
        // In the plane of the top or bottom face: the face's edges (and diagonal) are the cut.
        EXPECT_LE(std::abs(got), -expected + 1e-12);
        continue;
      }
      EXPECT_NEAR(got, expected, 1e-12) << z << ": " << xy.transpose();
    }
  }
  EXPECT_EQ(solid.SignedDistanceAtAltitude(Eigen::Vector2d::Zero(), 0.51), HUGE_VAL);
  EXPECT_EQ(solid.SignedDistanceAtAltitude(Eigen::Vector2d(3, 3), -0.6), HUGE_VAL);
}

// ---------------------------------------------------------------------------------------------
// Loading

class LoadTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() /
           (std::string("triangle_mesh_test_") + info->name() + "_" + std::to_string(getpid()));
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  std::string Write(const std::string& name, const std::string& text) {
    const std::string path = (dir_ / name).string();
    std::ofstream(path) << text;
    return path;
  }

  fs::path dir_;
};

std::string CubeAsciiStl() {
  const TriangleMesh cube = Cube();
  std::string stl = "solid cube\n";
  for (const auto& t : cube.triangles) {
    stl += "  facet normal 0 0 0\n    outer loop\n";
    for (int i = 0; i < 3; ++i) {
      const Eigen::Vector3d& v = cube.vertices[t[i]];
      stl += "      vertex " + std::to_string(v.x()) + " " + std::to_string(v.y()) + " " +
             std::to_string(v.z()) + "\n";
    }
    stl += "    endloop\n  endfacet\n";
  }
  return stl + "endsolid cube\n";
}

// The unit cube with corners at (0..1)^3, as quads.
const char* kCubeObj = R"(# unit cube
v 0 0 0
v 1 0 0
v 1 1 0
v 0 1 0
v 0 0 1
v 1 0 1
v 1 1 1
v 0 1 1
f 1 4 3 2
f 5 6 7 8
f 1 2 6 5
f 2 3 7 6
f 3 4 8 7
f 4 1 5 8
l 1 7
)";

void ExpectBounds(const TriangleMesh& mesh, const Eigen::Vector3d& min,
                  const Eigen::Vector3d& max) {
  const MeshSolid solid(mesh);
  EXPECT_TRUE(solid.bounds().min.isApprox(min, 1e-6)) << solid.bounds().min.transpose();
  EXPECT_TRUE(solid.bounds().max.isApprox(max, 1e-6)) << solid.bounds().max.transpose();
}

TEST_F(LoadTest, AsciiStlWithScale) {
  const std::string path = Write("cube.stl", CubeAsciiStl());
  const TriangleMesh mesh = LoadTriangleMesh(path, Eigen::Vector3d(2, 3, 4));
  EXPECT_EQ(mesh.triangles.size(), 12u);
  ExpectBounds(mesh, Eigen::Vector3d(-1, -1.5, -2), Eigen::Vector3d(1, 1.5, 2));
  EXPECT_TRUE(AnalyzeTopology(mesh).closed());
  const MeshSolid solid(mesh);
  EXPECT_TRUE(solid.Contains(Eigen::Vector3d(0.9, 1.4, 1.9)));
  EXPECT_NEAR(solid.SignedDistance(Eigen::Vector3d(0, 0, 3)), 1.0, 1e-6);
}

TEST_F(LoadTest, ObjQuadsAreTriangulatedAndLinesDropped) {
  const std::string path = Write("cube.obj", kCubeObj);
  const TriangleMesh mesh = LoadTriangleMesh(path, Eigen::Vector3d(0.5, 0.5, 2));
  EXPECT_EQ(mesh.triangles.size(), 12u);
  EXPECT_EQ(mesh.vertices.size(), 8u);  // joined
  ExpectBounds(mesh, Eigen::Vector3d::Zero(), Eigen::Vector3d(0.5, 0.5, 2));
  EXPECT_TRUE(AnalyzeTopology(mesh).closed());
}

// A COLLADA scene: one triangle mesh instanced by two nodes, one of them translated, in cm.
const char* kTwoCubesDae = R"(<?xml version="1.0" encoding="utf-8"?>
<COLLADA xmlns="http://www.collada.org/2005/11/COLLADASchema" version="1.4.1">
  <asset><unit name="centimeter" meter="0.01"/><up_axis>Z_UP</up_axis></asset>
  <library_geometries>
    <geometry id="cube" name="cube">
      <mesh>
        <source id="cube-positions">
          <float_array id="cube-positions-array" count="24">0 0 0 100 0 0 100 100 0 0 100 0 0 0 100 100 0 100 100 100 100 0 100 100</float_array>
          <technique_common>
            <accessor source="#cube-positions-array" count="8" stride="3">
              <param name="X" type="float"/><param name="Y" type="float"/><param name="Z" type="float"/>
            </accessor>
          </technique_common>
        </source>
        <vertices id="cube-vertices"><input semantic="POSITION" source="#cube-positions"/></vertices>
        <triangles count="12">
          <input semantic="VERTEX" source="#cube-vertices" offset="0"/>
          <p>0 3 2 0 2 1 4 5 6 4 6 7 0 1 5 0 5 4 1 2 6 1 6 5 2 3 7 2 7 6 3 0 4 3 4 7</p>
        </triangles>
      </mesh>
    </geometry>
  </library_geometries>
  <library_visual_scenes>
    <visual_scene id="scene">
      <node id="a"><instance_geometry url="#cube"/></node>
      <node id="b"><translate>300 0 50</translate><instance_geometry url="#cube"/></node>
    </visual_scene>
  </library_visual_scenes>
  <scene><instance_visual_scene url="#scene"/></scene>
</COLLADA>
)";

TEST_F(LoadTest, ColladaNodeTransformsAndUnits) {
  const std::string path = Write("cubes.dae", kTwoCubesDae);
  const TriangleMesh mesh = LoadTriangleMesh(path, Eigen::Vector3d::Ones());
  EXPECT_EQ(mesh.triangles.size(), 24u);
  ExpectBounds(mesh, Eigen::Vector3d::Zero(), Eigen::Vector3d(4, 1, 1.5));
  const MeshSolid solid(mesh);
  EXPECT_TRUE(solid.Contains(Eigen::Vector3d(0.5, 0.5, 0.5)));
  EXPECT_TRUE(solid.Contains(Eigen::Vector3d(3.5, 0.5, 1.2)));
  EXPECT_FALSE(solid.Contains(Eigen::Vector3d(2, 0.5, 0.5)));
}

void ExpectInputErrorNaming(const std::string& path, const Eigen::Vector3d& scale,
                            const std::string& also) {
  try {
    LoadTriangleMesh(path, scale);
    ADD_FAILURE() << "no InputError for " << path;
  } catch (const InputError& e) {
    const std::string message = e.what();
    EXPECT_EQ(message.rfind(path + ": ", 0), 0u) << message;
    EXPECT_NE(message.find(also), std::string::npos) << message;
  }
}

TEST_F(LoadTest, ErrorsNameTheFile) {
  const Eigen::Vector3d one = Eigen::Vector3d::Ones();
  const std::string unreadable = "cannot read mesh (Assimp: ";
  ExpectInputErrorNaming((dir_ / "missing.stl").string(), one, unreadable);
  ExpectInputErrorNaming(Write("garbage.stl", "this is not a mesh\n"), one, unreadable);
  ExpectInputErrorNaming(Write("garbage.dae", "<COLLADA><oops"), one, unreadable);
  const std::string empty = "expected at least one triangle";
  ExpectInputErrorNaming(Write("empty.stl", "solid empty\nendsolid empty\n"), one, empty);
  // Only points and a line, which are dropped.
  ExpectInputErrorNaming(Write("lines.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nl 1 2\np 3\n"), one, empty);
}

TEST_F(LoadTest, ScaleMustBePositive) {
  const std::string path = Write("cube.stl", CubeAsciiStl());
  for (const Eigen::Vector3d& scale :
       {Eigen::Vector3d(1, 0, 1), Eigen::Vector3d(-1, 1, 1), Eigen::Vector3d(1, 1, NAN)}) {
    ExpectInputErrorNaming(path, scale, "scale: expected 3 numbers > 0");
  }
}

}  // namespace
}  // namespace warmstart::worlds
