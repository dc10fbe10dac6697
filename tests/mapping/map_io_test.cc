#include "mapping/map_io.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <png.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <filesystem>

#include "common/error.h"
#include "common/json_reader.h"
#include "tests/mapping/synthetic_depth.h"

namespace warmstart::mapping {
namespace {

std::string TempPath(const std::string& name) {
  return (std::filesystem::temp_directory_path() /
          ("warmstart_map_io_test_" + std::to_string(::getpid()) + "_" + name))
      .string();
}

struct Png {
  int width = 0, height = 0;
  std::vector<uint8_t> rgb;
  std::array<uint8_t, 3> At(int x, int y) const {
    const size_t i = (static_cast<size_t>(y) * width + x) * 3;
    return {rgb[i], rgb[i + 1], rgb[i + 2]};
  }
};

bool ReadPngFile(FILE* f, Png* out) {
  png_structp png = png_create_read_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  png_infop info = png_create_info_struct(png);
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_read_struct(&png, &info, nullptr);
    return false;
  }
  png_init_io(png, f);
  png_read_info(png, info);
  out->width = png_get_image_width(png, info);
  out->height = png_get_image_height(png, info);
  EXPECT_EQ(png_get_color_type(png, info), PNG_COLOR_TYPE_RGB);
  out->rgb.resize(static_cast<size_t>(out->width) * out->height * 3);
  for (int r = 0; r < out->height; ++r) {
    png_read_row(png, out->rgb.data() + r * out->width * 3, nullptr);
  }
  png_destroy_read_struct(&png, &info, nullptr);
  return true;
}

Png ReadPng(const std::string& path) {
  Png out;
  FILE* f = std::fopen(path.c_str(), "rb");
  if (f == nullptr) return out;
  if (!ReadPngFile(f, &out)) out = Png{};
  std::fclose(f);
  return out;
}

EsdfMap SmallMap() {
  GridGeometry g;
  g.origin_m = Eigen::Vector3d(0, 0, 1.5);
  g.resolution_m = 0.5;
  g.size_cells = Eigen::Vector3i(4, 3, 1);
  std::vector<uint8_t> states(12, uint8_t(Occupancy::kFree)), obstacle(12, 0);
  states[g.Index(3, 2, 0)] = uint8_t(Occupancy::kOccupied);  // top right
  obstacle[g.Index(3, 2, 0)] = 1;
  states[g.Index(0, 0, 0)] = uint8_t(Occupancy::kUnknown);  // bottom left
  return EsdfMap(g, states, obstacle, EsdfOptions{});
}

TEST(MapIoTest, JsonRoundTrip) {
  const EsdfMap map = SmallMap();
  const nlohmann::json j = MapToJson(map, "free");
  EXPECT_EQ(j.at("schema"), "warmstart.map/1");
  EXPECT_EQ(j.at("unknown_policy"), "free");
  EXPECT_EQ(j.at("occupancy").size(), 12u);
  EXPECT_EQ(j.at("occupancy_codes").at("unknown"), 2);
  EXPECT_TRUE(j.at("esdf").at("max_distance_m").is_null());
  const std::string path = TempPath("map.json");
  WriteJson(map, "free", path);
  const EsdfMap back = MapFromJson(ReadJsonFile(path), path);
  EXPECT_EQ(back.states(), map.states());
  EXPECT_EQ(back.distances_m(), map.distances_m());
  EXPECT_EQ(back.geometry().size_cells, map.geometry().size_cells);
  std::filesystem::remove(path);
  nlohmann::json bad = j;
  bad["extra"] = 1;
  EXPECT_THROW(MapFromJson(bad, "x.json"), InputError);
}

TEST(MapIoTest, SnapshotJsonNamesPolicyAndFrames) {
  MappingConfig c;
  c.bounds_min_m = Eigen::Vector3d(-1, -2, 0);
  c.bounds_max_m = Eigen::Vector3d(4, 2, 4);
  c.unknown_policy = UnknownPolicy::kOccupied;
  OccupancyMap map(c);
  const Eigen::Isometry3d pose = testing::CameraPose(Eigen::Vector3d(0, 0, 2), 0);
  map.Integrate(testing::RenderBoxes(testing::D435Intrinsics(), pose,
                                     {{Eigen::Vector3d(3.05, -1, 0), Eigen::Vector3d(3.3, 1, 4)}}),
                pose);
  const nlohmann::json j = MapToJson(*map.Snapshot());
  EXPECT_EQ(j.at("unknown_policy"), "occupied");
  EXPECT_EQ(j.at("frames_integrated"), 1);
  EXPECT_EQ(j.at("esdf").at("max_distance_m"), 2.0);
  const EsdfMap back = MapFromJson(j, "snapshot");
  EXPECT_EQ(back.distances_m(), map.Snapshot()->distances_m());
}

TEST(MapIoTest, PngOccupancyAndEsdf) {
  const EsdfMap map = SmallMap();
  const std::string path = TempPath("occ.png");
  PngOptions options;
  options.pixels_per_cell = 2;
  WritePng(map, path, options);
  const Png occ = ReadPng(path);
  ASSERT_EQ(occ.width, 8);
  ASSERT_EQ(occ.height, 6);
  EXPECT_EQ(occ.At(7, 0), (std::array<uint8_t, 3>{0, 0, 0}));        // occupied, top right
  EXPECT_EQ(occ.At(0, 5), (std::array<uint8_t, 3>{128, 128, 128}));  // unknown, bottom left
  EXPECT_EQ(occ.At(3, 3), (std::array<uint8_t, 3>{255, 255, 255}));  // free
  options.layer = PngLayer::kEsdf;
  WritePng(map, path, options);
  const Png esdf = ReadPng(path);
  ASSERT_EQ(esdf.width, 8);
  EXPECT_GT(esdf.At(7, 0)[0], esdf.At(7, 0)[2]);  // negative: red
  EXPECT_GT(esdf.At(0, 5)[2], esdf.At(0, 5)[0]);  // far: blue
  std::filesystem::remove(path);
  EXPECT_THROW(WritePng(map, "/nonexistent-dir/x.png"), InputError);
}

}  // namespace
}  // namespace warmstart::mapping
