// The SVG top view of one flight: the world's top view with the flight drawn in, framed by a title,
// axes in metres, a legend and a scale bar.
#include <cmath>
#include <sstream>

#include "sim/flight_svg.h"
#include "worlds/top_view_svg.h"

namespace warmstart::sim {
namespace {

constexpr double kPixelsPerM = 25.0;
constexpr int kLeftPx = 60, kTopPx = 48, kBottomPx = 52, kLegendWidthPx = 230;

std::string Escaped(const std::string& text) {
  std::string out;
  for (char c : text) {
    if (c == '&') out += "&amp;";
    else if (c == '<') out += "&lt;";
    else if (c == '>') out += "&gt;";
    else if (c == '"') out += "&quot;";
    else out += c;
  }
  return out;
}

// A step of 1, 2 or 5 times a power of ten giving about `count` ticks over `span_m`.
double TickStep(double span_m, double count) {
  const double raw = span_m / count;
  const double magnitude = std::pow(10.0, std::floor(std::log10(raw)));
  for (double m : {1.0, 2.0, 5.0}) {
    if (m * magnitude >= raw * 0.999) return m * magnitude;
  }
  return 10.0 * magnitude;
}

std::string Number(double v) {
  std::ostringstream s;
  s << (std::abs(v) < 1e-9 ? 0.0 : v);
  return s.str();
}

// The flight drawn in world metres (the world's top view's y axis points up), and how many
// plans and guesses it drew.
struct FlightLayer {
  std::string svg;
  int accepted = 0, rejected = 0, guesses = 0;
};

FlightLayer DrawFlight(const FlightTrace& trace) {
  FlightLayer layer;
  std::ostringstream flight;
  flight.precision(6);
  auto polyline = [&flight](const std::vector<Eigen::Vector3d>& points, const char* cls,
                            const char* style) {
    if (points.size() < 2) return;
    flight << "<polyline class=\"" << cls << "\" fill=\"none\" " << style << " points=\"";
    for (const auto& p : points) flight << p.x() << "," << p.y() << " ";
    flight << "\"/>\n";
  };
  for (const auto& plan : trace.plans) {
    for (const auto& guess : plan.guesses) {
      polyline(guess, "guess",
               "stroke=\"#999999\" stroke-width=\"0.03\" stroke-dasharray=\"0.15,0.1\"");
      ++layer.guesses;
    }
  }
  for (const auto& plan : trace.plans) {
    polyline(plan.trajectory, plan.accepted ? "plan" : "rejected-plan",
             plan.accepted ? "stroke=\"#1f77b4\" stroke-width=\"0.04\" stroke-opacity=\"0.7\""
                           : "stroke=\"#d62728\" stroke-width=\"0.04\" stroke-opacity=\"0.7\"");
    ++(plan.accepted ? layer.accepted : layer.rejected);
  }
  std::vector<Eigen::Vector3d> flown, desired;
  for (const auto& s : trace.samples) {
    flown.push_back(s.position_m);
    desired.push_back(s.desired_position_m);
  }
  // The desired path on top: it is usually within centimetres of the flown one.
  polyline(flown, "flown", "stroke=\"black\" stroke-width=\"0.1\"");
  polyline(desired, "desired",
           "stroke=\"#ff7f0e\" stroke-width=\"0.05\" stroke-dasharray=\"0.3,0.2\"");
  layer.svg = flight.str();
  return layer;
}

// The world's top view without its <svg> opening tag and title, the flight drawn into its
// content group: the body of the nested <svg> placed in the plot area.
std::string TopViewWithFlight(const worlds::World& world, const std::string& flight_svg) {
  std::string top = worlds::TopViewSvg(world);
  top.erase(0, top.find('\n') + 1);  // the <svg> opening tag
  if (top.compare(0, 7, "<title>") == 0) top.erase(0, top.find('\n') + 1);
  const std::string anchor = "</g>\n</svg>";
  top.insert(top.rfind(anchor), flight_svg);
  return top;
}

struct LegendEntry {
  std::string id, label, swatch;
};

// One entry per drawn class; trees only when the world has some.
std::vector<LegendEntry> Legend(const worlds::World& world, const FlightLayer& layer) {
  bool trees = false;
  for (const auto& obstacle : world.obstacles) trees |= worlds::TypeName(obstacle) == "tree";
  std::vector<LegendEntry> legend = {
      {"flown", "flown path",
       "<line x1=\"0\" y1=\"0\" x2=\"28\" y2=\"0\" stroke=\"black\" stroke-width=\"2\"/>"},
      {"desired", "reference (desired) path",
       "<line x1=\"0\" y1=\"0\" x2=\"28\" y2=\"0\" stroke=\"#ff7f0e\" stroke-width=\"1.5\" "
       "stroke-dasharray=\"7,4\"/>"},
      {"plan", "accepted plans (" + std::to_string(layer.accepted) + ")",
       "<line x1=\"0\" y1=\"0\" x2=\"28\" y2=\"0\" stroke=\"#1f77b4\" stroke-width=\"1.5\"/>"},
      {"rejected-plan", "rejected plans (" + std::to_string(layer.rejected) + ")",
       "<line x1=\"0\" y1=\"0\" x2=\"28\" y2=\"0\" stroke=\"#d62728\" stroke-width=\"1.5\"/>"},
      {"guess", "initial guesses (" + std::to_string(layer.guesses) + ")",
       "<line x1=\"0\" y1=\"0\" x2=\"28\" y2=\"0\" stroke=\"#999999\" stroke-width=\"1\" "
       "stroke-dasharray=\"4,2.5\"/>"},
      {"obstacle", "obstacles (box, pole)",
       "<rect x=\"1\" y=\"-6\" width=\"12\" height=\"12\" fill=\"#8c6d46\" stroke=\"black\"/>"
       "<circle cx=\"21\" cy=\"0\" r=\"6\" fill=\"#7f7f9f\" stroke=\"black\"/>"},
  };
  if (trees) {
    legend.push_back({"tree", "trees (crown, trunk)",
                      "<circle cx=\"14\" cy=\"0\" r=\"7\" fill=\"#3a7d3a\" stroke=\"black\"/>"
                      "<circle cx=\"14\" cy=\"0\" r=\"2\" fill=\"#5b3a1e\"/>"});
  }
  legend.push_back({"start", "start", "<circle cx=\"14\" cy=\"0\" r=\"7\" fill=\"green\"/>"});
  legend.push_back({"goal", "goal", "<circle cx=\"14\" cy=\"0\" r=\"7\" fill=\"red\"/>"});
  return legend;
}

// Axes: ticks every `step` metres along the bottom (x) and left (y) edges of the plot of `b`.
void WriteAxes(const AlignedBox& b, double plot_w, double plot_h, double step,
               std::ostream& svg) {
  auto px = [&](double x) { return kLeftPx + (x - b.min.x()) * kPixelsPerM; };
  auto py = [&](double y) { return kTopPx + (b.max.y() - y) * kPixelsPerM; };
  const double bottom = kTopPx + plot_h;
  svg << "<g id=\"axes\" stroke=\"black\">\n";
  svg << "<line class=\"x-axis\" x1=\"" << kLeftPx << "\" y1=\"" << bottom << "\" x2=\""
      << kLeftPx + plot_w << "\" y2=\"" << bottom << "\"/>\n";
  svg << "<line class=\"y-axis\" x1=\"" << kLeftPx << "\" y1=\"" << kTopPx << "\" x2=\""
      << kLeftPx << "\" y2=\"" << bottom << "\"/>\n";
  for (double x = std::ceil(b.min.x() / step - 1e-9) * step; x <= b.max.x() + 1e-9; x += step) {
    svg << "<line class=\"tick x-tick\" x1=\"" << px(x) << "\" y1=\"" << bottom << "\" x2=\""
        << px(x) << "\" y2=\"" << bottom + 5 << "\"/>\n";
    svg << "<text class=\"tick-label x-tick-label\" x=\"" << px(x) << "\" y=\"" << bottom + 18
        << "\" text-anchor=\"middle\" stroke=\"none\">" << Number(x) << "</text>\n";
  }
  for (double y = std::ceil(b.min.y() / step - 1e-9) * step; y <= b.max.y() + 1e-9; y += step) {
    svg << "<line class=\"tick y-tick\" x1=\"" << kLeftPx - 5 << "\" y1=\"" << py(y) << "\" x2=\""
        << kLeftPx << "\" y2=\"" << py(y) << "\"/>\n";
    svg << "<text class=\"tick-label y-tick-label\" x=\"" << kLeftPx - 8 << "\" y=\"" << py(y) + 4
        << "\" text-anchor=\"end\" stroke=\"none\">" << Number(y) << "</text>\n";
  }
  svg << "<text class=\"axis-label\" x=\"" << kLeftPx + plot_w / 2 << "\" y=\"" << bottom + 38
      << "\" text-anchor=\"middle\" stroke=\"none\">x (m)</text>\n";
  svg << "<text class=\"axis-label\" transform=\"translate(" << kLeftPx - 40 << ","
      << kTopPx + plot_h / 2 << ") rotate(-90)\" text-anchor=\"middle\" stroke=\"none\">y (m)"
      << "</text>\n";
  svg << "</g>\n";
}

// Legend rows of `row_px` at x = legend_x, then a scale bar of `step` metres.
void WriteLegend(const std::vector<LegendEntry>& legend, double legend_x, double row_px,
                 double step, std::ostream& svg) {
  svg << "<g id=\"legend\" transform=\"translate(" << legend_x << "," << kTopPx << ")\">\n";
  for (size_t i = 0; i < legend.size(); ++i) {
    svg << "<g class=\"legend-entry\" id=\"legend-" << legend[i].id << "\" transform=\"translate(0,"
        << 10 + row_px * i << ")\">" << legend[i].swatch << "<text x=\"36\" y=\"4\">"
        << Escaped(legend[i].label) << "</text></g>\n";
  }
  const double bar_y = 10 + row_px * legend.size() + 16, bar_px = step * kPixelsPerM;
  svg << "<g id=\"scale-bar\" transform=\"translate(0," << bar_y << ")\" stroke=\"black\">"
      << "<line x1=\"0\" y1=\"0\" x2=\"" << bar_px << "\" y2=\"0\" stroke-width=\"2\"/>"
      << "<line x1=\"0\" y1=\"-4\" x2=\"0\" y2=\"4\"/><line x1=\"" << bar_px << "\" y1=\"-4\" x2=\""
      << bar_px << "\" y2=\"4\"/><text x=\"" << bar_px / 2
      << "\" y=\"18\" text-anchor=\"middle\" stroke=\"none\">" << Number(step)
      << " m</text></g>\n";
  svg << "</g>\n";
}

}  // namespace

std::string FlightSvg(const worlds::World& world, const FlightTrace& trace,
                      const FlightInfo& info) {
  const FlightLayer flight = DrawFlight(trace);
  // The top view becomes a nested <svg> placed in the plot area.
  const AlignedBox& b = world.bounds;
  const double width_m = b.max.x() - b.min.x(), height_m = b.max.y() - b.min.y();
  const double plot_w = width_m * kPixelsPerM, plot_h = height_m * kPixelsPerM;
  const std::string top = TopViewWithFlight(world, flight.svg);
  const std::vector<LegendEntry> legend = Legend(world, flight);
  const double row_px = 22;
  const double legend_h = row_px * legend.size() + 70;  // the entries, then the scale bar

  const double width = kLeftPx + plot_w + 20 + kLegendWidthPx;
  const double height = kTopPx + std::max(plot_h, legend_h) + kBottomPx;
  std::ostringstream svg;
  svg.precision(6);
  svg << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << width << "\" height=\"" << height
      << "\" viewBox=\"0 0 " << width << " " << height
      << "\" font-family=\"DejaVu Sans, Arial, sans-serif\" font-size=\"12\">\n";
  std::ostringstream title;
  title << "scene " << info.scene << ", seed " << info.world_seed << " | planner "
        << info.planner << " | run seed " << info.run_seed;
  svg << "<title>" << Escaped(title.str()) << "</title>\n";
  svg << "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
  svg << "<text id=\"title\" x=\"" << kLeftPx << "\" y=\"28\" font-size=\"16\">"
      << Escaped(title.str()) << "</text>\n";
  svg << "<svg id=\"plot\" x=\"" << kLeftPx << "\" y=\"" << kTopPx << "\" width=\"" << plot_w
      << "\" height=\"" << plot_h << "\" viewBox=\"" << b.min.x() << " " << -b.max.y() << " "
      << width_m << " " << height_m << "\">\n"
      << top;
  const double step = TickStep(std::max(width_m, height_m), 7);
  WriteAxes(b, plot_w, plot_h, step, svg);
  // Legend and scale bar, right of the plot.
  WriteLegend(legend, kLeftPx + plot_w + 20, row_px, step, svg);
  svg << "</svg>\n";
  return svg.str();
}

}  // namespace warmstart::sim
