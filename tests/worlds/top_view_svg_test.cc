#include "worlds/top_view_svg.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "worlds/scene_generator.h"

namespace warmstart::worlds {
namespace {

using ::testing::HasSubstr;

int Count(const std::string& text, const std::string& what) {
  int n = 0;
  for (size_t i = text.find(what); i != std::string::npos; i = text.find(what, i + 1)) ++n;
  return n;
}

TEST(TopViewSvgTest, DrawsEveryObstacleStartAndGoal) {
  World poles = GenerateScene("poles", 2);
  std::string svg = TopViewSvg(poles);
  EXPECT_THAT(svg, HasSubstr("<svg xmlns=\"http://www.w3.org/2000/svg\""));
  EXPECT_EQ(Count(svg, "class=\"box\"") + Count(svg, "class=\"cylinder\""), 13);
  EXPECT_EQ(Count(svg, "class=\"start\""), 1);
  EXPECT_EQ(Count(svg, "class=\"goal\""), 1);
  EXPECT_THAT(svg, HasSubstr("</svg>"));
  EXPECT_EQ(Count(TopViewSvg(GenerateScene("forest", 2)), "class=\"tree\""), 14);

  std::string path = ::testing::TempDir() + "/top.svg";
  SaveTopViewSvg(poles, path);
  std::stringstream read;
  read << std::ifstream(path).rdbuf();
  EXPECT_EQ(read.str(), svg);
}

}  // namespace
}  // namespace warmstart::worlds
