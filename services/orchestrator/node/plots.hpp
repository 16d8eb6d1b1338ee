#pragma once
// Small self-contained SVG line plots for the study report (no plotting
// library on the machines): linear axes with rounded ticks, a legend.
#include <limits>
#include <string>
#include <vector>

namespace flexmdo::orchestrator {

struct Series {
  std::string name;
  std::vector<double> x, y;
  bool dashed = false;
  bool markers = false;  ///< a dot at every point (few points: iterations)
  bool line = true;      ///< false: the dots alone (points, not a curve)
};

/// An SVG document (width x height px) plotting the series; with x_max
/// finite, only the part of the x axis up to it.
std::string svg_line_plot(const std::string& title, const std::string& x_label, const std::string& y_label,
                          const std::vector<Series>& series, int width = 640, int height = 380,
                          double x_max = std::numeric_limits<double>::infinity());

/// The convex hull of points (x, y), counter-clockwise, closed (the first
/// point repeated at the end): the "potato" around correlated loads.
Series convex_hull(const std::string& name, const std::vector<double>& x, const std::vector<double>& y);

/// Text for XML and HTML: <, > and & escaped.
std::string xml_escape(const std::string& text);

/// Whether values are round-off of a load whose group (forces, or moments)
/// reaches `group_scale`: all below 1e-6 of it. Such a load is reported as
/// zero and not plotted (a symmetric gust's torsion, say).
bool is_round_off(const std::vector<double>& values, double group_scale);

/// The time up to which a history plot is worth drawing: the last time any
/// series is more than 2 % of its largest excursion from its first value,
/// plus a quarter of that, rounded up to a tick; the whole span if later.
double active_span_s(const std::vector<Series>& series);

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
