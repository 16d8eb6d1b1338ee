#pragma once
// Small self-contained SVG line plots for the study report (no plotting
// library on the machines): linear axes with rounded ticks, a legend.
#include <string>
#include <vector>

namespace flexmdo::orchestrator {

struct Series {
  std::string name;
  std::vector<double> x, y;
  bool dashed = false;
  bool markers = false;  ///< a dot at every point (few points: iterations)
};

/// An SVG document (width x height px) plotting the series.
std::string svg_line_plot(const std::string& title, const std::string& x_label, const std::string& y_label,
                          const std::vector<Series>& series, int width = 640, int height = 380);

/// Text for XML and HTML: <, > and & escaped.
std::string xml_escape(const std::string& text);

/// "Nice" tick values covering [lo, hi], about `count` of them (1, 2, 5 x 10^k steps).
std::vector<double> nice_ticks(double lo, double hi, int count);

/// The section layout drawn along the aft fuselage: per row (concept) the
/// outline's half-height and the section boundaries with their lengths.
struct LayoutRow {
  std::string name;
  std::vector<double> boundaries_m;  ///< 0, end of section 1, ..., Lf
};
std::string svg_layout(const std::string& title, const std::vector<double>& profile_station_m,
                       const std::vector<double>& half_height_m, const std::vector<LayoutRow>& rows);

}  // namespace flexmdo::orchestrator
