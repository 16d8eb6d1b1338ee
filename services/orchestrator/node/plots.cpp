#include "plots.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <sstream>

namespace flexmdo::orchestrator {

namespace {

const char* kColors[] = {"#1f77b4", "#d62728", "#2ca02c", "#ff7f0e", "#9467bd", "#8c564b", "#e377c2", "#17becf"};

std::string tick_label(double v) {
  char b[32];
  if (v == 0) return "0";
  const double a = std::abs(v);
  if (a >= 1e5 || a < 1e-2) std::snprintf(b, sizeof b, "%.3g", v);
  else std::snprintf(b, sizeof b, "%g", std::round(v * 1e6) / 1e6);
  return b;
}

}  // namespace

std::string xml_escape(const std::string& s) {
  std::string out;
  for (char c : s) {
    if (c == '<') out += "&lt;";
    else if (c == '>') out += "&gt;";
    else if (c == '&') out += "&amp;";
    else out += c;
  }
  return out;
}

bool is_round_off(const std::vector<double>& values, double group_scale) {
  double largest = 0;
  for (double v : values) largest = std::max(largest, std::abs(v));
  return largest <= 1e-6 * group_scale;
}

double active_span_s(const std::vector<Series>& series) {
  double span = 0, last = 0;
  for (const auto& s : series) {
    if (s.x.empty() || s.y.empty()) continue;
    span = std::max(span, s.x.back());
    double excursion = 0;
    for (double y : s.y) excursion = std::max(excursion, std::abs(y - s.y.front()));
    for (std::size_t i = std::min(s.x.size(), s.y.size()); i-- > 0;) {
      if (std::abs(s.y[i] - s.y.front()) > 0.02 * excursion) {
        last = std::max(last, s.x[i]);
        break;
      }
    }
  }
  if (!(last > 0)) return span;
  const auto t = nice_ticks(0, 1.25 * last, 6);
  return std::min(span, t.back());
}

std::vector<double> nice_ticks(double lo, double hi, int count) {
  if (!(hi > lo)) {
    const double d = std::max(std::abs(lo) * 0.1, 1.0);
    lo -= d;
    hi += d;
  }
  const double raw = (hi - lo) / std::max(count, 1);
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  double step = mag;
  for (double m : {1.0, 2.0, 5.0, 10.0}) {
    step = m * mag;
    if (step >= raw) break;
  }
  std::vector<double> t;
  const double first = std::floor(lo / step) * step, last = std::ceil(hi / step) * step;
  for (int i = 0; first + i * step <= last + 1e-9 * step; ++i) {
    const double v = first + i * step;
    t.push_back(std::abs(v) < 1e-9 * step ? 0 : v);
  }
  return t;
}

std::string svg_line_plot(const std::string& title, const std::string& x_label, const std::string& y_label,
                          const std::vector<Series>& series, int width, int height, double x_max) {
  double x0 = std::numeric_limits<double>::infinity(), x1 = -x0, y0 = x0, y1 = -x0;
  auto shown = [&](double x, double y) { return std::isfinite(x) && std::isfinite(y) && x <= x_max; };
  for (const auto& s : series) {
    for (std::size_t i = 0; i < std::min(s.x.size(), s.y.size()); ++i) {
      if (!shown(s.x[i], s.y[i])) continue;
      x0 = std::min(x0, s.x[i]);
      x1 = std::max(x1, s.x[i]);
      y0 = std::min(y0, s.y[i]);
      y1 = std::max(y1, s.y[i]);
    }
  }
  if (!std::isfinite(x0)) x0 = 0, x1 = 1, y0 = 0, y1 = 1;
  const auto xt = nice_ticks(x0, x1, 6), yt = nice_ticks(y0, y1, 6);
  const double ax0 = xt.front(), ax1 = xt.back(), ay0 = yt.front(), ay1 = yt.back();
  const double left = 80, right = 20 + 150, top = 36, bottom = 52;
  const double pw = width - left - right, ph = height - top - bottom;
  auto px = [&](double x) { return left + (x - ax0) / (ax1 - ax0) * pw; };
  auto py = [&](double y) { return top + (ay1 - y) / (ay1 - ay0) * ph; };
  std::ostringstream o;
  o << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << width << "\" height=\"" << height
    << "\" font-family=\"sans-serif\" font-size=\"12\">\n<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
  o << "<text x=\"" << width / 2 << "\" y=\"20\" text-anchor=\"middle\" font-size=\"14\">" << xml_escape(title) << "</text>\n";
  for (double t : xt) {
    o << "<line x1=\"" << px(t) << "\" y1=\"" << top << "\" x2=\"" << px(t) << "\" y2=\"" << top + ph
      << "\" stroke=\"#ddd\"/><text x=\"" << px(t) << "\" y=\"" << top + ph + 16 << "\" text-anchor=\"middle\">"
      << tick_label(t) << "</text>\n";
  }
  for (double t : yt) {
    o << "<line x1=\"" << left << "\" y1=\"" << py(t) << "\" x2=\"" << left + pw << "\" y2=\"" << py(t)
      << "\" stroke=\"" << (t == 0 ? "#888" : "#ddd") << "\"/><text x=\"" << left - 6 << "\" y=\"" << py(t) + 4
      << "\" text-anchor=\"end\">" << tick_label(t) << "</text>\n";
  }
  o << "<rect x=\"" << left << "\" y=\"" << top << "\" width=\"" << pw << "\" height=\"" << ph
    << "\" fill=\"none\" stroke=\"black\"/>\n";
  o << "<text x=\"" << left + pw / 2 << "\" y=\"" << height - 12 << "\" text-anchor=\"middle\">" << xml_escape(x_label)
    << "</text>\n<text transform=\"translate(16," << top + ph / 2 << ") rotate(-90)\" text-anchor=\"middle\">"
    << xml_escape(y_label) << "</text>\n";
  for (std::size_t k = 0; k < series.size(); ++k) {
    const auto& s = series[k];
    const char* color = kColors[k % (sizeof kColors / sizeof *kColors)];
    if (s.line) {
      o << "<polyline fill=\"none\" stroke=\"" << color << "\" stroke-width=\"1.6\""
        << (s.dashed ? " stroke-dasharray=\"6,4\"" : "") << " points=\"";
      for (std::size_t i = 0; i < std::min(s.x.size(), s.y.size()); ++i) {
        if (shown(s.x[i], s.y[i])) o << px(s.x[i]) << "," << py(s.y[i]) << " ";
      }
      o << "\"/>\n";
    }
    if (s.markers || !s.line) {
      for (std::size_t i = 0; i < std::min(s.x.size(), s.y.size()); ++i) {
        if (!shown(s.x[i], s.y[i])) continue;
        o << "<circle cx=\"" << px(s.x[i]) << "\" cy=\"" << py(s.y[i]) << "\" r=\"3\" fill=\"" << color << "\"/>\n";
      }
    }
    const double ly = top + 14 + 18.0 * static_cast<double>(k);
    o << "<line x1=\"" << left + pw + 10 << "\" y1=\"" << ly << "\" x2=\"" << left + pw + 34 << "\" y2=\"" << ly
      << "\" stroke=\"" << color << "\" stroke-width=\"2\"" << (s.dashed ? " stroke-dasharray=\"6,4\"" : "")
      << "/><text x=\"" << left + pw + 40 << "\" y=\"" << ly + 4 << "\">" << xml_escape(s.name) << "</text>\n";
  }
  o << "</svg>\n";
  return o.str();
}

Series convex_hull(const std::string& name, const std::vector<double>& x, const std::vector<double>& y) {
  // Andrew's monotone chain.
  std::vector<std::pair<double, double>> p;
  for (std::size_t i = 0; i < std::min(x.size(), y.size()); ++i) {
    if (std::isfinite(x[i]) && std::isfinite(y[i])) p.emplace_back(x[i], y[i]);
  }
  std::sort(p.begin(), p.end());
  p.erase(std::unique(p.begin(), p.end()), p.end());
  Series hull{name, {}, {}, true};
  if (p.size() < 3) {
    for (const auto& [a, b] : p) hull.x.push_back(a), hull.y.push_back(b);
    return hull;
  }
  auto cross = [](const std::pair<double, double>& o, const std::pair<double, double>& a,
                  const std::pair<double, double>& b) {
    return (a.first - o.first) * (b.second - o.second) - (a.second - o.second) * (b.first - o.first);
  };
  std::vector<std::pair<double, double>> h(2 * p.size());
  std::size_t k = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    while (k >= 2 && cross(h[k - 2], h[k - 1], p[i]) <= 0) --k;
    h[k++] = p[i];
  }
  for (std::size_t i = p.size() - 1, t = k + 1; i-- > 0;) {
    while (k >= t && cross(h[k - 2], h[k - 1], p[i]) <= 0) --k;
    h[k++] = p[i];
  }
  h.resize(k);  // closed: the last point is the first
  for (const auto& [a, b] : h) hull.x.push_back(a), hull.y.push_back(b);
  return hull;
}

std::string svg_layout(const std::string& title, const std::vector<double>& stations,
                       const std::vector<double>& half_height, const std::vector<LayoutRow>& rows) {
  const int width = 760, row_h = 150, top = 36;
  const int height = top + row_h * static_cast<int>(std::max<std::size_t>(rows.size(), 1)) + 30;
  const double length = stations.empty() ? 1.0 : stations.back();
  double hmax = 0;
  for (double h : half_height) hmax = std::max(hmax, h);
  if (hmax <= 0) hmax = 1;
  const double left = 110, pw = width - left - 30;
  auto px = [&](double x) { return left + x / length * pw; };
  std::ostringstream o;
  o << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << width << "\" height=\"" << height
    << "\" font-family=\"sans-serif\" font-size=\"12\">\n<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
  o << "<text x=\"" << width / 2 << "\" y=\"20\" text-anchor=\"middle\" font-size=\"14\">" << xml_escape(title) << "</text>\n";
  for (std::size_t r = 0; r < rows.size(); ++r) {
    const double mid = top + row_h * (static_cast<double>(r) + 0.5);
    const double scale = 0.38 * row_h / hmax;
    o << "<text x=\"8\" y=\"" << mid + 4 << "\">" << xml_escape(rows[r].name) << "</text>\n<polygon fill=\"#eef\" "
      << "stroke=\"#446\" points=\"";
    for (std::size_t i = 0; i < stations.size(); ++i) o << px(stations[i]) << "," << mid - scale * half_height[i] << " ";
    for (std::size_t i = stations.size(); i-- > 0;) o << px(stations[i]) << "," << mid + scale * half_height[i] << " ";
    o << "\"/>\n";
    const auto& b = rows[r].boundaries_m;
    // Length labels on two staggered lines below the outline, each placed
    // on the first line where it clears the label before it (10 px font:
    // about 6 px a character), or left out (sections.csv has them all).
    double line_end[2] = {-1e9, -1e9};
    for (std::size_t i = 0; i < b.size(); ++i) {
      o << "<line x1=\"" << px(b[i]) << "\" y1=\"" << mid - 0.45 * row_h << "\" x2=\"" << px(b[i]) << "\" y2=\""
        << mid + 0.45 * row_h << "\" stroke=\"#c00\" stroke-width=\"1.5\"/>\n";
      if (i + 1 >= b.size()) continue;
      char t[32];
      std::snprintf(t, sizeof t, "%.2f m", b[i + 1] - b[i]);
      const double centre = 0.5 * (px(b[i]) + px(b[i + 1])), half = 3.0 * static_cast<double>(std::strlen(t));
      for (int line = 0; line < 2; ++line) {
        if (centre - half < line_end[line] + 3) continue;
        line_end[line] = centre + half;
        o << "<text x=\"" << centre << "\" y=\"" << mid + 0.45 * row_h - 2 - 12 * line
          << "\" text-anchor=\"middle\" font-size=\"10\">" << t << "</text>\n";
        break;
      }
    }
  }
  o << "<text x=\"" << left + pw / 2 << "\" y=\"" << height - 8
    << "\" text-anchor=\"middle\">station along the aft fuselage [m] (red: frames at section boundaries)</text>\n</svg>\n";
  return o.str();
}

}  // namespace flexmdo::orchestrator
