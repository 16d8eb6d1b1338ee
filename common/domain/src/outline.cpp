#include "flexmdo/domain/outline.hpp"

#include "flexmdo/util/errors.hpp"

#include <algorithm>
#include <string>

namespace flexmdo::domain {

namespace {
double interpolate(const std::vector<double>& x, const std::vector<double>& y, double at) {
  if (at <= x.front()) return y.front();
  if (at >= x.back()) return y.back();
  const auto it = std::upper_bound(x.begin(), x.end(), at);
  const std::size_t i = static_cast<std::size_t>(it - x.begin());
  const double t = (at - x[i - 1]) / (x[i] - x[i - 1]);
  return (1 - t) * y[i - 1] + t * y[i];
}
}  // namespace

void validate(const FuselageOutline& o) {
  const std::string who = "sections.outline";
  require_positive(who, "length_m", o.length_m);
  require_in_range(who, "panel_count", o.panel_count, 3, 400);
  const std::size_t n = o.profile_station_m.size();
  if (n < 1 || o.half_width_m.size() != n || o.half_height_m.size() != n) {
    throw InvalidInput(who + ": station_m, half_width_m and half_height_m must be lists of the same length (>= 1); got " +
                       std::to_string(n) + ", " + std::to_string(o.half_width_m.size()) + ", " +
                       std::to_string(o.half_height_m.size()));
  }
  for (std::size_t i = 0; i < n; ++i) {
    const std::string at = "[" + std::to_string(i) + "]";
    require_finite(who, "station_m" + at, o.profile_station_m[i]);
    // 1 mm to 50 m: a fuselage's half axes (the widest transport's are under 4 m).
    require_in_range(who, "half_width_m" + at, o.half_width_m[i], 1e-3, 50.0);
    require_in_range(who, "half_height_m" + at, o.half_height_m[i], 1e-3, 50.0);
    if (i > 0 && !(o.profile_station_m[i] > o.profile_station_m[i - 1])) {
      throw InvalidInput(who + ": station_m must increase; station_m" + at + " = " + format_value(o.profile_station_m[i]) +
                         " follows " + format_value(o.profile_station_m[i - 1]));
    }
  }
  if (o.profile_station_m.front() > 1e-9 || o.profile_station_m.back() < o.length_m - 1e-9) {
    throw InvalidInput(who + ": station_m spans [" + format_value(o.profile_station_m.front()) + ", " +
                       format_value(o.profile_station_m.back()) + "] m but must cover the aft fuselage [0, " +
                       format_value(o.length_m) + "] m");
  }
}

std::pair<double, double> half_axes_at(const FuselageOutline& o, double x) {
  return {interpolate(o.profile_station_m, o.half_width_m, x), interpolate(o.profile_station_m, o.half_height_m, x)};
}

std::vector<PanelGeometry> panels_at(const FuselageOutline& o, double x, const std::vector<double>& k) {
  if (static_cast<int>(k.size()) != o.panel_count) {
    throw InvalidInput("section: " + std::to_string(k.size()) + " panel stiffnesses for " +
                       std::to_string(o.panel_count) + " panels");
  }
  const auto [a, b] = half_axes_at(o, x);
  auto panels = elliptic_polygon(o.panel_count, a, b, 1.0);
  for (std::size_t i = 0; i < panels.size(); ++i) panels[i].axial_stiffness_N_per_m = k[i];
  return panels;
}

}  // namespace flexmdo::domain
