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
inline double capsule_volume(const Capsule& c) {
  const double pi = 3.14159265358979323846;
  const double r = c.radius;
  return pi * r * r * (c.b - c.a).norm() + 4.0 / 3.0 * pi * r * r * r;
}

/// @brief Largest excess of a ball of the set beyond the capsule: max_i (dist(points[i], [a, b]) +
/// radii[i] - radius), metres. <= 0 iff the capsule encloses every ball.
/// @param[in] c    the capsule.
/// @param[in] set  the balls, same frame (not validated).
/// @return the excess, metres; -infinity for an empty set.
inline double capsule_excess(const Capsule& c, const PointSet& set) {
  double worst = -std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < set.points.size(); ++i) {
    const double d = point_segment_distance(set.points[i], c.a, c.b).distance;
    worst = std::max(worst, d + set.radii[i] - c.radius);
  }
  return worst;
}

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

inline PrincipalFrame principal_frame(const PointSet& set) {
  PrincipalFrame f;
  const double n = static_cast<double>(set.size());
  for (const Vec3& p : set.points) f.centroid += p / n;
  Mat3 cov = Mat3::Zero();
  for (const Vec3& p : set.points) cov += (p - f.centroid) * (p - f.centroid).transpose() / n;
  const Eigen::SelfAdjointEigenSolver<Mat3> es(cov);
  for (Index k = 0; k < 3; ++k) {
    Vec3 axis = es.eigenvectors().col(2 - k);  // eigenvalues ascending
    Index big = 0;
    axis.cwiseAbs().maxCoeff(&big);
    if (axis(big) < 0.0) axis = -axis;
    f.axes.col(k) = axis;
    f.variances(k) = std::max(0.0, es.eigenvalues()(2 - k));
  }
  for (std::size_t i = 0; i < set.size(); ++i) {
    f.size = std::max(f.size, (set.points[i] - f.centroid).norm() + set.radii[i]);
  }
  return f;
}

/// The smallest-volume capsule whose axis lies on the line c + s u (u unit), see the file
/// comment: a scan of the radius on [r_min, r_sphere] (denser near r_min, where the segment
/// shortens fastest) and a golden-section refinement around the best sample.
inline CapsuleCandidate line_capsule(const PointSet& set, const Vec3& c, const Vec3& u) {
  const std::size_t n = set.size();
  // Per ball: projection t, squared distance h^2 to the line, radius (contiguous for the passes).
  std::vector<std::array<double, 3>> balls(n);
  double r_min = 0.0, t_lo = std::numeric_limits<double>::infinity(), t_hi = -t_lo;
  for (std::size_t i = 0; i < n; ++i) {
    const Vec3 d = set.points[i] - c;
    const double t = d.dot(u);
    const double h2 = (d - t * u).squaredNorm();
    balls[i] = {t, h2, set.radii[i]};
    r_min = std::max(r_min, std::sqrt(h2) + set.radii[i]);
    t_lo = std::min(t_lo, t);
    t_hi = std::max(t_hi, t);
  }
  // Ends of the shortest segment for radius r: s0 = min(t + w), s1 = max(t - w).
  const auto ends = [&](double r, double* s0, double* s1) {
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    for (const auto& b : balls) {
      const double room = r - b[2];
      const double w = std::sqrt(std::max(0.0, room * room - b[1]));
      lo = std::min(lo, b[0] + w);
      hi = std::max(hi, b[0] - w);
    }
    *s0 = lo;
    *s1 = hi;
  };
  const double pi = 3.14159265358979323846;
  const auto volume = [&](double r) {
    double s0 = 0.0, s1 = 0.0;
    ends(r, &s0, &s1);
    return pi * r * r * std::max(0.0, s1 - s0) + 4.0 / 3.0 * pi * r * r * r;
  };
  // r_sphere: the sphere at the middle of the projections encloses every ball.
  const Vec3 mid = c + 0.5 * (t_lo + t_hi) * u;
  double r_sphere = r_min;
  for (std::size_t i = 0; i < n; ++i) {
    r_sphere = std::max(r_sphere, (set.points[i] - mid).norm() + set.radii[i]);
  }
  double best_r = r_min, best_v = volume(r_min);
  constexpr int kSamples = 16;
  int best_k = 0;
  for (int k = 1; k <= kSamples; ++k) {
    const double x = static_cast<double>(k) / kSamples;
    const double r = r_min + (r_sphere - r_min) * x * x;
    const double v = volume(r);
    if (v < best_v) {
      best_v = v;
      best_r = r;
      best_k = k;
    }
  }
  const auto sample = [&](int k) {
    const double x = static_cast<double>(std::clamp(k, 0, kSamples)) / kSamples;
    return r_min + (r_sphere - r_min) * x * x;
  };
  double lo = sample(best_k - 1), hi = sample(best_k + 1);
  const double g = 0.5 * (std::sqrt(5.0) - 1.0);
  double x1 = hi - g * (hi - lo), x2 = lo + g * (hi - lo);
  double v1 = volume(x1), v2 = volume(x2);
  for (int it = 0; it < 24; ++it) {
    if (v1 <= v2) {
      hi = x2;
      x2 = x1;
      v2 = v1;
      x1 = hi - g * (hi - lo);
      v1 = volume(x1);
    } else {
      lo = x1;
      x1 = x2;
      v1 = v2;
      x2 = lo + g * (hi - lo);
      v2 = volume(x2);
    }
  }
  if (v1 < best_v) {
    best_v = v1;
    best_r = x1;
  }
  if (v2 < best_v) {
    best_v = v2;
    best_r = x2;
  }
  CapsuleCandidate out;
  double s0 = 0.0, s1 = 0.0;
  ends(best_r, &s0, &s1);
  if (s1 < s0) s0 = s1 = 0.5 * (s0 + s1);
  out.capsule.a = c + s0 * u;
  out.capsule.b = c + s1 * u;
  out.capsule.radius = best_r;
  out.volume = best_v;
  return out;
}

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
inline Capsule fit_capsule_validated(const PointSet& set,
                                     const CapsuleFitOptions& options,
                                     int starts) {
  const PrincipalFrame frame = principal_frame(set);
  CapsuleCandidate best = line_capsule(set, frame.centroid, frame.axes.col(0));
  const double scale = frame.size;
  for (int k = 0; k < starts && scale > 0.0; ++k) {
    // A minor axis is a start only when the set is not clearly elongated along the main one.
    if (k > 0 && !(frame.variances(k) >= kMinorStartVariance * frame.variances(0))) break;
    const Vec3 u0 = frame.axes.col(k), f1 = frame.axes.col((k + 1) % 3),
               f2 = frame.axes.col((k + 2) % 3);
    const auto line = [&](const std::array<double, 4>& x, Vec3* c, Vec3* u) {
      *u = (u0 + x[0] * f1 + x[1] * f2).normalized();
      *c = frame.centroid + scale * (x[2] * f1 + x[3] * f2);
    };
    const auto objective = [&](const std::array<double, 4>& x) {
      Vec3 c, u;
      line(x, &c, &u);
      return line_capsule(set, c, u).volume;
    };
    std::array<double, 4> x{0, 0, 0, 0};
    std::array<double, 4> step{0.2, 0.2, 0.05, 0.05};
    double fx = objective(x);
    for (int restart = 0; restart < 4; ++restart) {
      double f_new = fx;
      const std::array<double, 4> x_new =
          nelder_mead4(objective, x, step, options.max_evaluations, options.tolerance, &f_new);
      const bool improved = f_new < fx * (1.0 - options.tolerance);
      if (f_new < fx) {
        x = x_new;
        fx = f_new;
      }
      if (!improved && restart > 0) break;
      for (double& s : step) s *= 0.5;
    }
    Vec3 c, u;
    line(x, &c, &u);
    const CapsuleCandidate candidate = line_capsule(set, c, u);
    if (candidate.volume < best.volume) best = candidate;
  }
  // Enclosure by construction: the radius is the largest exact distance plus ball radius.
  Capsule out = best.capsule;
  out.radius = 0.0;
  for (std::size_t i = 0; i < set.size(); ++i) {
    const double d = point_segment_distance(set.points[i], out.a, out.b).distance;
    out.radius = std::max(out.radius, d + set.radii[i]);
  }
  return out;
}

inline void check_fit_options(const char* where, const CapsuleFitOptions& o) {
  VPC_CHECK(
      o.max_evaluations >= 10, where,
      "options.max_evaluations = " + std::to_string(o.max_evaluations) + "; expected at least 10");
  VPC_CHECK(std::isfinite(o.tolerance) && o.tolerance > 0.0, where,
            "options.tolerance = " + to_text(o.tolerance) + "; expected a finite value > 0");
  VPC_CHECK(o.split_gain > 0.0 && o.split_gain < 1.0, where,
            "options.split_gain = " + to_text(o.split_gain) + "; expected a fraction in (0, 1)");
  VPC_CHECK(o.split_cuts >= 1, where,
            "options.split_cuts = " + std::to_string(o.split_cuts) + "; expected at least 1");
}

}  // namespace detail

/// @brief A tight capsule enclosing every ball of `set` (see the file comment for the method).
/// @param[in] set      the balls, one frame (e.g. link_points() in the body frame).
/// @param[in] options  optimiser options.
/// @return the capsule, same frame; capsule_excess(result, set) <= 0. A single point or equal
///         points give a sphere (a == b); collinear points of radius 0 a segment of radius 0.
/// @throws vpc::InvalidArgument if the set is empty, its sizes differ, a coordinate or radius is
///         not finite, a radius is negative (validate_point_set()), or an option is out of range.
inline Capsule fit_capsule(const PointSet& set, const CapsuleFitOptions& options = {}) {
  validate_point_set("fit_capsule", set);
  detail::check_fit_options("fit_capsule", options);
  return detail::fit_capsule_validated(set, options, 3);
}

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
inline std::vector<Capsule> fit_capsules(const PointSet& set,
                                         int max_capsules,
                                         const CapsuleFitOptions& options = {}) {
  constexpr const char* kWhere = "fit_capsules";
  validate_point_set(kWhere, set);
  detail::check_fit_options(kWhere, options);
  VPC_CHECK(max_capsules >= 1, kWhere,
            "max_capsules = " + std::to_string(max_capsules) + "; expected at least 1");
  struct Part {
    PointSet set;
    Capsule capsule;
    double volume = 0.0;
    bool searched = false;  // best split below is up to date
    double gain = 0.0;      // volume reduction of the best split (0: none)
    PointSet left, right;
    Capsule left_capsule, right_capsule;
  };
  const auto search_split = [&](Part& part) {
    part.searched = true;
    part.gain = 0.0;
    if (part.set.size() < 2) return;
    const detail::PrincipalFrame frame = detail::principal_frame(part.set);
    double best_score = std::numeric_limits<double>::infinity();
    PointSet best_left, best_right;
    for (Index k = 0; k < 3; ++k) {
      const Vec3 axis = frame.axes.col(k);
      // Each piece goes whole to the side of the mean projection of its points.
      std::map<int, std::pair<double, int>> mean;  // piece -> (sum of projections, count)
      double lo = std::numeric_limits<double>::infinity(), hi = -lo;
      for (std::size_t i = 0; i < part.set.size(); ++i) {
        const double t = part.set.points[i].dot(axis);
        auto& m = mean[part.set.piece(i)];
        m.first += t;
        m.second += 1;
      }
      for (const auto& [piece, m] : mean) {
        lo = std::min(lo, m.first / m.second);
        hi = std::max(hi, m.first / m.second);
      }
      for (int cut = 1; cut <= options.split_cuts; ++cut) {
        const double threshold = lo + (hi - lo) * cut / (options.split_cuts + 1);
        PointSet left, right;
        for (std::size_t i = 0; i < part.set.size(); ++i) {
          const auto& m = mean[part.set.piece(i)];
          (m.first / m.second <= threshold ? left : right)
              .add_to_piece(part.set.points[i], part.set.radii[i], part.set.piece(i));
        }
        if (left.empty() || right.empty()) continue;
        const double score = capsule_volume(detail::fit_capsule_validated(left, options, 0)) +
                             capsule_volume(detail::fit_capsule_validated(right, options, 0));
        if (score < best_score) {
          best_score = score;
          best_left = std::move(left);
          best_right = std::move(right);
        }
      }
    }
    if (best_left.empty()) return;
    part.left_capsule = detail::fit_capsule_validated(best_left, options, 3);
    part.right_capsule = detail::fit_capsule_validated(best_right, options, 3);
    part.gain =
        part.volume - capsule_volume(part.left_capsule) - capsule_volume(part.right_capsule);
    part.left = std::move(best_left);
    part.right = std::move(best_right);
  };
  std::vector<Part> parts(1);
  parts[0].set = set;
  parts[0].capsule = detail::fit_capsule_validated(set, options, 3);
  parts[0].volume = capsule_volume(parts[0].capsule);
  while (static_cast<int>(parts.size()) < max_capsules) {
    double total = 0.0;
    std::size_t best = 0;
    for (std::size_t i = 0; i < parts.size(); ++i) {
      if (!parts[i].searched) search_split(parts[i]);
      total += parts[i].volume;
      if (parts[i].gain > parts[best].gain) best = i;
    }
    if (!(parts[best].gain >= options.split_gain * total)) break;
    Part left, right;
    left.set = std::move(parts[best].left);
    left.capsule = parts[best].left_capsule;
    left.volume = capsule_volume(left.capsule);
    right.set = std::move(parts[best].right);
    right.capsule = parts[best].right_capsule;
    right.volume = capsule_volume(right.capsule);
    parts[best] = std::move(left);
    parts.insert(parts.begin() + static_cast<std::ptrdiff_t>(best) + 1, std::move(right));
  }
  std::vector<Capsule> out;
  for (const Part& p : parts) out.push_back(p.capsule);
  return out;
}

}  // namespace vpc
