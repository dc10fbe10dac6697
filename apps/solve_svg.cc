#include "apps/solve_svg.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iostream>
#include <sstream>

#include "common/error.h"
#include "worlds/top_view_svg.h"

namespace warmstart::apps {
namespace {

// Ten distinguishable colours (matplotlib's "tab10"), one per initializer.
const char* InitializerColour(size_t index) {
  static const char* kColours[] = {"#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd",
                                   "#8c564b", "#e377c2", "#7f7f7f", "#bcbd22", "#17becf"};
  return kColours[index % 10];
}

std::vector<Eigen::Vector3d> SampleTrajectory(const Trajectory& trajectory, double step_s) {
  std::vector<Eigen::Vector3d> points;
  if (trajectory.empty()) return points;
  const int count = std::max(1, static_cast<int>(std::ceil(trajectory.duration_s() / step_s)));
  for (int k = 0; k <= count; ++k) {
    points.push_back(trajectory.Evaluate(trajectory.duration_s() * k / count, 0));
  }
  return points;
}

// A tick spacing of 1, 2 or 5 times a power of ten giving about `target` ticks over `span_m`.
double TickStep(double span_m, int target) {
  const double raw = span_m / target;
  const double power = std::pow(10.0, std::floor(std::log10(raw)));
  for (double m : {1.0, 2.0, 5.0}) {
    if (m * power >= raw) return m * power;
  }
  return 10 * power;
}

std::string EscapeXml(const std::string& text) {
  std::string out;
  for (char c : text) {
    switch (c) {
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '&': out += "&amp;"; break;
      case '"': out += "&quot;"; break;
      default: out += c;
    }
  }
  return out;
}

// One solve's curves, sampled in world metres.
struct Curves {
  std::vector<std::vector<Eigen::Vector3d>> guesses;
  std::vector<Eigen::Vector3d> solution;
};

std::vector<Curves> SampleCurves(const SolveSetup& s, const std::vector<SolveRun>& runs) {
  const optimizer::PlanningProblem problem = ProblemFromObservation(s.obs);
  std::vector<Curves> curves;
  for (const SolveRun& run : runs) {
    Curves c;
    for (const InitialGuess& guess : run.result.guesses) {
      c.guesses.push_back(SampleTrajectory(optimizer::MakeTrajectory(problem, guess), 0.05));
    }
    c.solution = SampleTrajectory(run.result.trajectory, 0.05);
    curves.push_back(std::move(c));
  }
  return curves;
}

// Where the figure's parts go: the view in world metres [lo, hi], and the plot of it in pixels.
struct Layout {
  Eigen::Vector2d lo, hi;
  double width_m = 0, height_m = 0, px_per_m = 0;
  double plot_w = 0, plot_h = 0;
  double left = 60, top = 40;
  double figure_w = 0, figure_h = 0;

  Eigen::Vector2d ToPx(double x_m, double y_m) const {
    return Eigen::Vector2d(left + (x_m - lo.x()) * px_per_m, top + (hi.y() - y_m) * px_per_m);
  }
};

// The view: the start, the target and the curves with a margin, inside the world's bounds.
Layout LayoutOf(const SolveSetup& s, const std::vector<SolveRun>& runs,
                const std::vector<Curves>& curves) {
  Layout v;
  v.lo = s.problem.start.position.head<2>().cwiseMin(s.problem.target.position.head<2>());
  v.hi = s.problem.start.position.head<2>().cwiseMax(s.problem.target.position.head<2>());
  auto grow = [&](const std::vector<Eigen::Vector3d>& points) {
    for (const auto& p : points) {
      v.lo = v.lo.cwiseMin(p.head<2>());
      v.hi = v.hi.cwiseMax(p.head<2>());
    }
  };
  for (const Curves& c : curves) {
    for (const auto& guess : c.guesses) grow(guess);
    grow(c.solution);
  }
  const AlignedBox& bounds = s.problem.world.bounds;
  constexpr double kMarginM = 2.0;
  v.lo = (v.lo.array() - kMarginM).max(bounds.min.head<2>().array()).matrix();
  v.hi = (v.hi.array() + kMarginM).min(bounds.max.head<2>().array()).matrix();
  v.width_m = std::max(v.hi.x() - v.lo.x(), 1.0);
  v.height_m = std::max(v.hi.y() - v.lo.y(), 1.0);
  v.px_per_m = std::clamp(800.0 / std::max(v.width_m, v.height_m), 10.0, 200.0);
  v.plot_w = v.width_m * v.px_per_m;
  v.plot_h = v.height_m * v.px_per_m;
  size_t longest_label = 36;  // characters, the longest fixed legend label
  for (const SolveRun& run : runs) {
    longest_label =
        std::max(longest_label, run.name.size() + run.verdict.reject_reason.size() + 13);
  }
  const double legend_w = 50 + 7.5 * longest_label, bottom = 50;
  v.figure_w = v.left + v.plot_w + 20 + legend_w;
  v.figure_h = v.top + std::max(v.plot_h, 40.0 + 22.0 * (runs.size() + 6)) + bottom;
  return v;
}

// What the planner saw of a depth-map problem: the online map's occupied cells in the view.
void WriteOccupiedCells(const SolveSetup& s, const Layout& v, std::ostream& curves_svg) {
  const double cell_m = s.map.map->resolution();
  const double z = s.problem.start.position.z();
  curves_svg << "<g class=\"occupied\" fill=\"#404040\" fill-opacity=\"0.6\">\n";
  for (double x = v.lo.x(); x < v.hi.x(); x += cell_m) {
    for (double y = v.lo.y(); y < v.hi.y(); y += cell_m) {
      if (s.map.map->At(Eigen::Vector3d(x + 0.5 * cell_m, y + 0.5 * cell_m, z)) ==
          Occupancy::kOccupied) {
        curves_svg << "<rect x=\"" << x << "\" y=\"" << y << "\" width=\"" << cell_m
                   << "\" height=\"" << cell_m << "\"/>\n";
      }
    }
  }
  curves_svg << "</g>\n";
}

// The map: TopViewSvg with the curves in world metres inside its scale(1,-1) group.
std::string MapWithCurvesSvg(const SolveSetup& s, const std::vector<SolveRun>& runs,
                             const std::vector<Curves>& curves, const Layout& v) {
  std::ostringstream curves_svg;
  curves_svg.precision(6);
  auto polyline = [&curves_svg](const std::vector<Eigen::Vector3d>& points, const std::string& cls,
                                const std::string& style) {
    if (points.size() < 2) return;
    curves_svg << "<polyline class=\"" << cls << "\" fill=\"none\" " << style << " points=\"";
    for (const auto& p : points) curves_svg << p.x() << "," << p.y() << " ";
    curves_svg << "\"/>\n";
  };
  if (s.problem.map_source != "known") WriteOccupiedCells(s, v, curves_svg);
  for (size_t i = 0; i < runs.size(); ++i) {
    const std::string colour = InitializerColour(i);
    const std::string name = EscapeXml(runs[i].name);
    curves_svg << "<g class=\"solve\" data-initializer=\"" << name << "\">\n";
    for (const auto& guess : curves[i].guesses) {
      polyline(guess, "guess",
               "stroke=\"" + colour + "\" stroke-width=\"0.04\" stroke-dasharray=\"0.2,0.12\"");
    }
    // Earlier solutions drawn wider, so that equal ones still show under later ones.
    const double width_m = 0.04 + 0.08 * (runs.size() - i) / runs.size();
    polyline(curves[i].solution, "solution",
             "stroke=\"" + colour + "\" stroke-width=\"" + std::to_string(width_m) + "\"");
    curves_svg << "</g>\n";
  }
  const Eigen::Vector3d& start = s.problem.start.position;
  const Eigen::Vector3d& target = s.problem.target.position;
  curves_svg << "<circle class=\"problem-start\" cx=\"" << start.x() << "\" cy=\"" << start.y()
             << "\" r=\"0.15\" fill=\"white\" stroke=\"black\" stroke-width=\"0.05\"/>\n";
  curves_svg << "<rect class=\"problem-target\" x=\"" << target.x() - 0.15 << "\" y=\""
             << target.y() - 0.15
             << "\" width=\"0.3\" height=\"0.3\" fill=\"black\" stroke=\"black\"/>\n";
  std::string map_svg = worlds::TopViewSvg(s.problem.world, 1.0);
  const std::string anchor = "</g>\n</svg>";
  const size_t at = map_svg.rfind(anchor);
  map_svg.insert(at == std::string::npos ? map_svg.size() : at, curves_svg.str());
  return map_svg;
}

// Axes in metres along the plot's bottom and left edges.
void WriteAxes(const Layout& v, std::ostream& svg) {
  svg << "<g class=\"axes\" stroke=\"black\">\n";
  const double step_x = TickStep(v.width_m, 8), step_y = TickStep(v.height_m, 6);
  for (double x = std::ceil(v.lo.x() / step_x) * step_x; x <= v.hi.x() + 1e-9; x += step_x) {
    const Eigen::Vector2d p = v.ToPx(x, v.lo.y());
    svg << "<line x1=\"" << p.x() << "\" y1=\"" << p.y() << "\" x2=\"" << p.x() << "\" y2=\""
        << p.y() + 5 << "\"/><text class=\"tick\" x=\"" << p.x() << "\" y=\"" << p.y() + 18
        << "\" text-anchor=\"middle\" stroke=\"none\">" << (std::abs(x) < 1e-9 ? 0.0 : x)
        << "</text>\n";
  }
  for (double y = std::ceil(v.lo.y() / step_y) * step_y; y <= v.hi.y() + 1e-9; y += step_y) {
    const Eigen::Vector2d p = v.ToPx(v.lo.x(), y);
    svg << "<line x1=\"" << p.x() - 5 << "\" y1=\"" << p.y() << "\" x2=\"" << p.x() << "\" y2=\""
        << p.y() << "\"/><text class=\"tick\" x=\"" << p.x() - 8 << "\" y=\"" << p.y() + 4
        << "\" text-anchor=\"end\" stroke=\"none\">" << (std::abs(y) < 1e-9 ? 0.0 : y)
        << "</text>\n";
  }
  svg << "<text class=\"axis-label\" x=\"" << v.left + 0.5 * v.plot_w << "\" y=\""
      << v.top + v.plot_h + 38 << "\" text-anchor=\"middle\" stroke=\"none\">x (m)</text>\n";
  svg << "<text class=\"axis-label\" transform=\"translate(16," << v.top + 0.5 * v.plot_h
      << ") rotate(-90)\" text-anchor=\"middle\" stroke=\"none\">y (m)</text>\n";
  svg << "</g>\n";
}

// The legend's keys to the line styles and markers, from (lx, *ly) down.
void WriteLegendKeys(const SolveSetup& s, const Layout& v, double lx, double* ly,
                     std::ostream& svg) {
  auto key = [&](const std::string& cls, const std::string& mark, const std::string& label) {
    svg << "<g class=\"legend-key " << cls << "\">" << mark << "<text x=\"" << lx + 38 << "\" y=\""
        << *ly + 4 << "\">" << label << "</text></g>\n";
    *ly += 22;
  };
  key("guess",
      "<line x1=\"" + std::to_string(lx) + "\" y1=\"" + std::to_string(*ly) + "\" x2=\"" +
          std::to_string(lx + 30) + "\" y2=\"" + std::to_string(*ly) +
          "\" stroke=\"black\" stroke-width=\"2\" stroke-dasharray=\"6,4\"/>",
      "initial guess (dashed)");
  key("solution",
      "<line x1=\"" + std::to_string(lx) + "\" y1=\"" + std::to_string(*ly) + "\" x2=\"" +
          std::to_string(lx + 30) + "\" y2=\"" + std::to_string(*ly) +
          "\" stroke=\"black\" stroke-width=\"4\"/>",
      "solution (solid)");
  key("problem-start",
      "<circle cx=\"" + std::to_string(lx + 15) + "\" cy=\"" + std::to_string(*ly) +
          "\" r=\"6\" fill=\"white\" stroke=\"black\" stroke-width=\"2\"/>",
      "start");
  key("problem-target",
      "<rect x=\"" + std::to_string(lx + 9) + "\" y=\"" + std::to_string(*ly - 6) +
          "\" width=\"12\" height=\"12\" fill=\"black\"/>",
      "target");
  auto in_view = [&](const Eigen::Vector3d& p) {
    return p.x() >= v.lo.x() && p.x() <= v.hi.x() && p.y() >= v.lo.y() && p.y() <= v.hi.y();
  };
  if (in_view(s.problem.world.start) || in_view(s.problem.world.goal)) {
    key("world-start-goal",
        "<circle cx=\"" + std::to_string(lx + 8) + "\" cy=\"" + std::to_string(*ly) +
            "\" r=\"5\" fill=\"green\"/><circle cx=\"" + std::to_string(lx + 22) + "\" cy=\"" +
            std::to_string(*ly) + "\" r=\"5\" fill=\"red\"/>",
        "the world's start and goal");
  }
  key("obstacle",
      "<rect x=\"" + std::to_string(lx + 5) + "\" y=\"" + std::to_string(*ly - 7) +
          "\" width=\"20\" height=\"14\" fill=\"#7f7f9f\" stroke=\"black\"/>",
      s.problem.map_source == "known" ? "obstacle" : "obstacle (grey cells: the depth map)");
}

// The legend: one entry per initializer, then the line styles and markers.
void WriteLegend(const SolveSetup& s, const std::vector<SolveRun>& runs, const Layout& v,
                 std::ostream& svg) {
  const double lx = v.left + v.plot_w + 20;
  double ly = v.top + 10;
  svg << "<g class=\"legend\">\n";
  for (size_t i = 0; i < runs.size(); ++i, ly += 22) {
    const std::string verdict =
        runs[i].verdict.accepted() ? "accepted" : "rejected: " + runs[i].verdict.reject_reason;
    svg << "<g class=\"legend-entry\" data-initializer=\"" << EscapeXml(runs[i].name)
        << "\"><line x1=\"" << lx << "\" y1=\"" << ly << "\" x2=\"" << lx + 30 << "\" y2=\"" << ly
        << "\" stroke=\"" << InitializerColour(i) << "\" stroke-width=\"4\"/><text x=\"" << lx + 38
        << "\" y=\"" << ly + 4 << "\">" << EscapeXml(runs[i].name) << " (" << EscapeXml(verdict)
        << ")</text></g>\n";
  }
  ly += 8;
  WriteLegendKeys(s, v, lx, &ly, svg);
  svg << "</g>\n";
}

}  // namespace

std::string SolveSvg(const SolveSetup& s, const std::vector<SolveRun>& runs) {
  const std::vector<Curves> curves = SampleCurves(s, runs);
  const Layout v = LayoutOf(s, runs, curves);
  const AlignedBox& bounds = s.problem.world.bounds;
  const std::string map_svg = MapWithCurvesSvg(s, runs, curves, v);

  std::ostringstream svg;
  svg.precision(6);
  svg << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << v.figure_w << "\" height=\""
      << v.figure_h << "\" font-family=\"sans-serif\" font-size=\"13\">\n";
  svg << "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
  svg << "<text class=\"title\" x=\"" << v.left << "\" y=\"24\" font-size=\"15\">"
      << EscapeXml(s.problem.source) << ": " << runs.size() << " initializer"
      << (runs.size() == 1 ? "" : "s") << ", map " << EscapeXml(s.problem.map_source) << ", seed "
      << s.obs.seed << "</text>\n";
  // The map, cropped: its pixel (u, v) is the world point (min.x + u, max.y - v).
  svg << "<svg class=\"map\" x=\"" << v.left << "\" y=\"" << v.top << "\" width=\"" << v.plot_w
      << "\" height=\"" << v.plot_h << "\" viewBox=\"" << v.lo.x() - bounds.min.x() << " "
      << bounds.max.y() - v.hi.y() << " " << v.width_m << " " << v.height_m
      << "\" preserveAspectRatio=\"none\">\n"
      << map_svg << "</svg>\n";
  svg << "<rect x=\"" << v.left << "\" y=\"" << v.top << "\" width=\"" << v.plot_w
      << "\" height=\"" << v.plot_h << "\" fill=\"none\" stroke=\"black\"/>\n";
  WriteAxes(v, svg);
  WriteLegend(s, runs, v, svg);
  svg << "</svg>\n";
  return svg.str();
}

void WriteSolveSvg(const std::string& path, const SolveSetup& s,
                   const std::vector<SolveRun>& runs) {
  std::ofstream out(path);
  if (!out) throw InputError("--svg: " + path + ": cannot write file");
  out << SolveSvg(s, runs);
  if (!out) throw InputError("--svg: " + path + ": write failed");
  std::cerr << "wrote " << path << "\n";
}

}  // namespace warmstart::apps
