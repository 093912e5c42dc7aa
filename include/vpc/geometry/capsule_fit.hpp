/// @file
/// @brief Capsules fitted to ENCLOSE a link's collision shapes (given as a PointSet, see
/// shape_points.hpp): the controller's default collision model, so that "capsule clearance >=
/// d_min" implies "true clearance >= d_min", with the closed-form segment distance of eq. (16).
///
/// fit_capsule() minimises the capsule's volume V = pi r^2 |ab| + 4/3 pi r^3 over all capsules
/// that enclose every ball of the set:
/// - For a fixed axis LINE (point c, unit direction u), every point projects to t_i along u at
///   distance h_i from the line. A segment [c + s0 u, c + s1 u] with radius r encloses ball i iff
///   r >= h_i + rho_i and s0 <= t_i + w_i, s1 >= t_i - w_i with w_i = sqrt((r - rho_i)^2 - h_i^2),
///   so the shortest segment for radius r is s0 = min(t_i + w_i), s1 = max(t_i - w_i) (a point
///   when s1 <= s0). The volume is then a function of r alone on [max(h_i + rho_i), r_sphere],
///   minimised by a scan and a golden-section refinement (detail::line_capsule()).
/// - The line (4 parameters: 2 tilts of the direction, 2 offsets of the point, about the
///   principal axes of the points) is optimised by Nelder–Mead with restarts, started from the
///   main principal axis (PCA) through the centroid, and also from each minor axis whose variance
///   is at least 10 % of the main one's (a set that is not clearly elongated); the smallest
///   volume wins.
/// - The result's radius is then recomputed as max_i (dist(p_i, [a, b]) + rho_i) with
///   point_segment_distance(), so every ball is enclosed by construction (capsule_excess() <= 0),
///   whatever the optimiser's accuracy. Every step is deterministic.
///
/// fit_capsules() splits the set where one capsule is loose (an L-shaped link), see there.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Eigenvalues>

#include <vpc/core/compiled.hpp>
#include <vpc/core/error.hpp>
#include <vpc/core/types.hpp>
#include <vpc/geometry/segment_distance.hpp>
#include <vpc/geometry/shape_points.hpp>

namespace vpc {

/// @brief A capsule: the points within `radius` of the segment [a, b].
///
/// Invariant: a, b finite; radius finite and >= 0. a == b is a sphere, radius 0 a bare segment.
struct Capsule {
  Vec3 a = Vec3::Zero();  ///< first end of the axis, metres (the frame of the point set).
  Vec3 b = Vec3::Zero();  ///< second end of the axis, metres.
  double radius = 0.0;    ///< metres.
};

/// Volume of a capsule, pi r^2 |ab| + 4/3 pi r^3, cubic metres.
VPC_INLINE double capsule_volume(const Capsule& c);

/// @brief Largest excess of a ball of the set beyond the capsule: max_i (dist(points[i], [a, b]) +
/// radii[i] - radius), metres. <= 0 iff the capsule encloses every ball.
/// @param[in] c    the capsule.
/// @param[in] set  the balls, same frame (not validated).
/// @return the excess, metres; -infinity for an empty set.
VPC_INLINE double capsule_excess(const Capsule& c, const PointSet& set);

/// Options of fit_capsule() and fit_capsules().
struct CapsuleFitOptions {
  /// Nelder–Mead evaluations per start (each evaluation is one O(points) line fit, ~80 passes).
  int max_evaluations = 600;
  /// Relative volume change below which Nelder–Mead stops and a restart is not kept (> 0).
  double tolerance = 1e-7;
  /// fit_capsules(): a split is kept only if it reduces the total volume of the link's capsules
  /// by at least this fraction (in (0, 1)).
  double split_gain = 0.25;
  /// fit_capsules(): cut positions tried along each principal axis of a part (>= 1).
  int split_cuts = 15;
};

namespace detail {

/// A capsule with its volume.
struct CapsuleCandidate {
  Capsule capsule;
  double volume = std::numeric_limits<double>::infinity();
};

/// Centroid of the points, principal axes (columns, by decreasing variance, each signed so that
/// its largest component is positive: deterministic) and the set's radius about the centroid.
struct PrincipalFrame {
  Vec3 centroid = Vec3::Zero();
  Mat3 axes = Mat3::Identity();
  Vec3 variances = Vec3::Zero();  ///< along each axis, decreasing.
  double size = 0.0;
};

VPC_INLINE PrincipalFrame principal_frame(const PointSet& set);

/// The smallest-volume capsule whose axis lies on the line c + s u (u unit), see the file
/// comment: a scan of the radius on [r_min, r_sphere] (denser near r_min, where the segment
/// shortens fastest) and a golden-section refinement around the best sample.
VPC_INLINE CapsuleCandidate line_capsule(const PointSet& set, const Vec3& c, const Vec3& u);

/// Nelder–Mead minimisation of f over R^4 from x0 with initial steps `step` (standard
/// coefficients 1, 2, 1/2, 1/2), at most max_evals evaluations; stops when the simplex's values
/// agree to tol (relative). Deterministic.
template <typename F>
std::array<double, 4> nelder_mead4(F&& f,
                                   const std::array<double, 4>& x0,
                                   const std::array<double, 4>& step,
                                   int max_evals,
                                   double tol,
                                   double* f_best) {
  using Point = std::array<double, 4>;
  std::array<Point, 5> x;
  std::array<double, 5> fx;
  for (std::size_t i = 0; i < 5; ++i) {
    x[i] = x0;
    if (i > 0) x[i][i - 1] += step[i - 1];
    fx[i] = f(x[i]);
  }
  int evals = 5;
  const auto combine = [](const Point& a, const Point& b, double t) {  // a + t (b - a)
    Point p;
    for (std::size_t k = 0; k < 4; ++k) p[k] = a[k] + t * (b[k] - a[k]);
    return p;
  };
  while (evals < max_evals) {
    std::array<std::size_t, 5> order{0, 1, 2, 3, 4};
    std::stable_sort(order.begin(), order.end(),
                     [&](std::size_t a, std::size_t b) { return fx[a] < fx[b]; });
    const std::size_t lo = order[0], hi = order[4], second = order[3];
    if (!(fx[hi] - fx[lo] > tol * std::abs(fx[lo]))) break;
    Point centroid{0, 0, 0, 0};
    for (std::size_t i = 0; i < 5; ++i) {
      if (i == hi) continue;
      for (std::size_t k = 0; k < 4; ++k) centroid[k] += x[i][k] / 4.0;
    }
    const Point xr = combine(centroid, x[hi], -1.0);
    const double fr = f(xr);
    ++evals;
    if (fr < fx[lo]) {
      const Point xe = combine(centroid, x[hi], -2.0);
      const double fe = f(xe);
      ++evals;
      if (fe < fr) {
        x[hi] = xe;
        fx[hi] = fe;
      } else {
        x[hi] = xr;
        fx[hi] = fr;
      }
    } else if (fr < fx[second]) {
      x[hi] = xr;
      fx[hi] = fr;
    } else {
      const bool outside = fr < fx[hi];
      const Point xc = combine(centroid, outside ? xr : x[hi], 0.5);
      const double fc = f(xc);
      ++evals;
      if (fc < (outside ? fr : fx[hi])) {
        x[hi] = xc;
        fx[hi] = fc;
      } else {  // shrink towards the best
        for (std::size_t i = 0; i < 5; ++i) {
          if (i == lo) continue;
          x[i] = combine(x[lo], x[i], 0.5);
          fx[i] = f(x[i]);
          ++evals;
        }
      }
    }
  }
  std::size_t best = 0;
  for (std::size_t i = 1; i < 5; ++i) {
    if (fx[i] < fx[best]) best = i;
  }
  *f_best = fx[best];
  return x[best];
}

/// A minor principal axis is a start of the line search only if its variance is at least this
/// fraction of the main axis' (elongated sets, the usual links, take one start).
constexpr double kMinorStartVariance = 0.1;

/// The enclosing capsule of a validated set: the smallest-volume line capsule over the lines
/// found by Nelder–Mead from up to `starts` principal axes (0: the main axis without search, a
/// quick fit), with the radius recomputed from the exact point–segment distances.
VPC_INLINE Capsule fit_capsule_validated(const PointSet& set,
                                         const CapsuleFitOptions& options,
                                         int starts);

VPC_INLINE void check_fit_options(const char* where, const CapsuleFitOptions& o);

}  // namespace detail

/// @brief A tight capsule enclosing every ball of `set` (see the file comment for the method).
/// @param[in] set      the balls, one frame (e.g. link_points() in the body frame).
/// @param[in] options  optimiser options.
/// @return the capsule, same frame; capsule_excess(result, set) <= 0. A single point or equal
///         points give a sphere (a == b); collinear points of radius 0 a segment of radius 0.
/// @throws vpc::InvalidArgument if the set is empty, its sizes differ, a coordinate or radius is
///         not finite, a radius is negative (validate_point_set()), or an option is out of range.
VPC_INLINE Capsule fit_capsule(const PointSet& set, const CapsuleFitOptions& options = {});

/// @brief Up to max_capsules capsules whose union encloses every ball of `set`, for links that
/// one capsule fits loosely (a tube with a joint housing at an offset).
///
/// Greedy binary splitting. Each part (a subset of the balls; a ball belongs to one part) has
/// its own enclosing capsule, so the union encloses every ball; a piece of the set
/// (PointSet::pieces: the points of one shape) is never split, so that the union also encloses
/// every shape, not only its vertices. A part's best split is searched along each of its three
/// principal axes at options.split_cuts evenly spaced cuts of its pieces' mean projections, each
/// side scored by a quick fit (the capsule on its principal axis), and the best cut fitted fully.
/// The split with the largest volume reduction over all parts is kept only if it reduces the TOTAL
/// volume of the link's capsules by at least options.split_gain (25 %): each extra capsule adds a
/// member to each of its rows in the controller, so it must buy a large part of the enclosed
/// volume; splitting stops at the first split that does not.
/// @param[in] set           the balls, one frame.
/// @param[in] max_capsules  largest number of capsules (>= 1; 1 gives {fit_capsule(set)}).
/// @param[in] options       optimiser and splitting options.
/// @return the capsules (at least one), same frame.
/// @throws vpc::InvalidArgument as fit_capsule(), or if max_capsules < 1.
VPC_INLINE std::vector<Capsule> fit_capsules(const PointSet& set,
                                             int max_capsules,
                                             const CapsuleFitOptions& options = {});

}  // namespace vpc

#ifndef VPC_COMPILED
#include <vpc/geometry/capsule_fit.hxx>
#endif
