#include "worlds/top_view_svg.h"

#include <cmath>
#include <fstream>
#include <sstream>

#include "common/error.h"
#include "common/math_constants.h"

namespace warmstart::worlds {

std::string TopViewSvg(const World& world, double pixels_per_m) {
  const AlignedBox& b = world.bounds;
  const double width_m = b.max.x() - b.min.x(), height_m = b.max.y() - b.min.y();
  std::ostringstream svg;
  svg.precision(6);
  // User units are metres; the y axis is flipped so that world y points up.
  svg << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << width_m * pixels_per_m
      << "\" height=\"" << height_m * pixels_per_m << "\" viewBox=\"" << b.min.x() << " "
      << -b.max.y() << " " << width_m << " " << height_m << "\">\n";
  svg << "<title>" << world.name << "</title>\n";
  svg << "<g transform=\"scale(1,-1)\" stroke-width=\"0.05\">\n";
  svg << "<rect x=\"" << b.min.x() << "\" y=\"" << b.min.y() << "\" width=\"" << width_m
      << "\" height=\"" << height_m << "\" fill=\"white\" stroke=\"grey\"/>\n";
  for (const auto& obstacle : world.obstacles) {
    const std::vector<Eigen::Vector2d> outline = TopOutline(obstacle);
    const auto* upright_box = std::get_if<BoxObstacle>(&obstacle);
    if (upright_box && !upright_box->upright()) upright_box = nullptr;
    if (!upright_box && !outline.empty()) {  // tilted boxes and cylinders: their projection
      svg << "<polygon class=\"" << TypeName(obstacle) << "\" points=\"";
      for (size_t i = 0; i < outline.size(); ++i) {
        svg << (i ? " " : "") << outline[i].x() << "," << outline[i].y();
      }
      svg << "\" fill=\"" << (std::holds_alternative<BoxObstacle>(obstacle) ? "#8c6d46" : "#7f7f9f")
          << "\" stroke=\"black\"/>\n";
    } else if (const auto* box = upright_box) {
      svg << "<rect class=\"box\" x=\"" << -0.5 * box->size.x() << "\" y=\"" << -0.5 * box->size.y()
          << "\" width=\"" << box->size.x() << "\" height=\"" << box->size.y()
          << "\" transform=\"translate(" << box->center.x() << "," << box->center.y() << ") rotate("
          << box->yaw_rad * 180.0 / kPi
          << ")\" fill=\"#8c6d46\" stroke=\"black\"/>\n";
    } else if (const auto* tree = std::get_if<TreeObstacle>(&obstacle)) {
      svg << "<circle class=\"tree\" cx=\"" << tree->base.x() << "\" cy=\"" << tree->base.y()
          << "\" r=\"" << tree->crown_radius << "\" fill=\"#3a7d3a\" stroke=\"black\"/>\n";
      svg << "<circle cx=\"" << tree->base.x() << "\" cy=\"" << tree->base.y() << "\" r=\""
          << tree->trunk_radius << "\" fill=\"#5b3a1e\"/>\n";
    } else {
      Footprint f = FootprintOf(obstacle);
      svg << "<circle class=\"" << TypeName(obstacle) << "\" cx=\"" << f.center.x() << "\" cy=\""
          << f.center.y() << "\" r=\"" << f.radius_m << "\" fill=\"#7f7f9f\" stroke=\"black\"/>\n";
    }
  }
  svg << "<circle class=\"start\" cx=\"" << world.start.x() << "\" cy=\"" << world.start.y()
      << "\" r=\"0.3\" fill=\"green\"/>\n";
  svg << "<circle class=\"goal\" cx=\"" << world.goal.x() << "\" cy=\"" << world.goal.y()
      << "\" r=\"0.3\" fill=\"red\"/>\n";
  svg << "</g>\n</svg>\n";
  return svg.str();
}

void SaveTopViewSvg(const World& world, const std::string& path) {
  std::ofstream out(path);
  if (!out) throw InputError(path + ": cannot write file");
  out << TopViewSvg(world);
  if (!out) throw InputError(path + ": write failed");
}

}  // namespace warmstart::worlds
