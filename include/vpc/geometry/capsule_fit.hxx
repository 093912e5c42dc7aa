/// @file
/// @brief The definitions of <vpc/geometry/capsule_fit.hpp>, which includes this file unless
/// VPC_COMPILED is defined (vpc/core/compiled.hpp).
#pragma once

#include <vpc/geometry/capsule_fit.hpp>

namespace vpc {

VPC_INLINE double capsule_volume(const Capsule& c) {
  const double pi = kPi;
  const double r = c.radius;
  return pi * r * r * (c.b - c.a).norm() + 4.0 / 3.0 * pi * r * r * r;
}

VPC_INLINE double capsule_excess(const Capsule& c, const PointSet& set) {
  double worst = -std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < set.points.size(); ++i) {
    const double d = point_segment_distance(set.points[i], c.a, c.b).distance;
    worst = std::max(worst, d + set.radii[i] - c.radius);
  }
  return worst;
}

}  // namespace vpc

namespace vpc::detail {

VPC_INLINE PrincipalFrame principal_frame(const PointSet& set) {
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

VPC_INLINE CapsuleCandidate line_capsule(const PointSet& set, const Vec3& c, const Vec3& u) {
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
  const double pi = kPi;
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

VPC_INLINE Capsule fit_capsule_validated(const PointSet& set,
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

VPC_INLINE void check_fit_options(const char* where, const CapsuleFitOptions& o) {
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

}  // namespace vpc::detail

namespace vpc {

VPC_INLINE Capsule fit_capsule(const PointSet& set, const CapsuleFitOptions& options) {
  validate_point_set("fit_capsule", set);
  detail::check_fit_options("fit_capsule", options);
  return detail::fit_capsule_validated(set, options, 3);
}

VPC_INLINE std::vector<Capsule> fit_capsules(const PointSet& set,
                                             int max_capsules,
                                             const CapsuleFitOptions& options) {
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
