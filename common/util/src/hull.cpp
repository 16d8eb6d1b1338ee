#include "flexmdo/util/hull.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <stdexcept>

namespace flexmdo {

namespace {
double cross(const Eigen::Vector2d& o, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  return (a.x() - o.x()) * (b.y() - o.y()) - (a.y() - o.y()) * (b.x() - o.x());
}

double segment_distance(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& q) {
  const Eigen::Vector2d ab = b - a;
  const double length2 = ab.squaredNorm();
  const double t = length2 > 0 ? std::clamp((q - a).dot(ab) / length2, 0.0, 1.0) : 0.0;
  return (a + t * ab - q).norm();
}
}  // namespace

std::vector<std::size_t> convex_hull(const std::vector<Eigen::Vector2d>& points, double keep_tolerance) {
  for (const auto& p : points) {
    if (!p.allFinite()) throw std::invalid_argument("convex_hull: a point is not finite");
  }
  std::vector<std::size_t> order(points.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  auto less = [&](std::size_t a, std::size_t b) {
    return points[a].x() < points[b].x() || (points[a].x() == points[b].x() && points[a].y() < points[b].y());
  };
  std::stable_sort(order.begin(), order.end(), less);
  order.erase(std::unique(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return points[a] == points[b]; }),
              order.end());
  if (order.size() <= 2) return order;
  double scale = 0;
  for (const auto& p : points) scale = std::max(scale, p.cwiseAbs().maxCoeff());
  const double tolerance = keep_tolerance * scale * scale;
  std::vector<std::size_t> hull;
  auto chain = [&](auto begin, auto end) {
    const std::size_t base = hull.size();
    for (auto it = begin; it != end; ++it) {
      while (hull.size() >= base + 2 && cross(points[hull[hull.size() - 2]], points[hull.back()], points[*it]) <= -tolerance) {
        hull.pop_back();
      }
      hull.push_back(*it);
    }
    hull.pop_back();  // the next chain starts there
  };
  chain(order.begin(), order.end());    // lower, left to right
  chain(order.rbegin(), order.rend());  // upper, right to left
  return hull;
}

double distance_to_convex(const std::vector<Eigen::Vector2d>& c, const Eigen::Vector2d& q) {
  if (c.empty()) throw std::invalid_argument("distance_to_convex: no corners");
  if (c.size() == 1) return (q - c[0]).norm();
  if (c.size() == 2) return segment_distance(c[0], c[1], q);
  bool inside = true;
  double distance = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < c.size(); ++i) {
    const auto& a = c[i];
    const auto& b = c[(i + 1) % c.size()];
    if (cross(a, b, q) < 0) inside = false;
    distance = std::min(distance, segment_distance(a, b, q));
  }
  return inside ? 0.0 : distance;
}

}  // namespace flexmdo
