#pragma once
// Convex hulls of points in a plane, and the distance of a point from one:
// the panel sizer's governing load cases (docs/panel.md) and the section
// sizer's envelope of load distributions (docs/section.md).
#include <Eigen/Core>

#include <cstddef>
#include <vector>

namespace flexmdo {

/// The corners of the convex hull of `points` (Andrew's monotone chain), as
/// indices into it, counter-clockwise from the leftmost (lowest) point; one
/// of repeated points. keep_tolerance = 0 gives the strict hull (no point on
/// an edge); keep_tolerance > 0 keeps every point less than keep_tolerance
/// x scale^2 inside an edge by the cross product (scale: the largest
/// coordinate), so that roundoff never drops a corner, and then lists a
/// point of a straight chain more than once. 1 or 2 corners when every
/// point is one, or on one line.
std::vector<std::size_t> convex_hull(const std::vector<Eigen::Vector2d>& points, double keep_tolerance = 0);

/// The distance of q from the convex polygon with these corners
/// (counter-clockwise, as convex_hull gives them with keep_tolerance = 0):
/// 0 inside or on it; a polygon of 1 corner is a point, of 2 a segment.
double distance_to_convex(const std::vector<Eigen::Vector2d>& corners, const Eigen::Vector2d& q);

}  // namespace flexmdo
